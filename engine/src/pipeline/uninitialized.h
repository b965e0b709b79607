// uninitialized.h — an allocator whose containers default-initialize their elements: growing a
// std::vector of plain records or planes writes nothing until the code that fills them does.
#pragma once

#include <memory>
#include <new>
#include <utility>

namespace gz {

template <class T> struct Uninitialized : std::allocator<T> {
    template <class U> struct rebind { using other = Uninitialized<U>; };
    Uninitialized() = default;
    template <class U> Uninitialized(const Uninitialized<U>&) {}
    template <class U> void construct(U* p) { ::new (static_cast<void*>(p)) U; }
    template <class U, class... Args> void construct(U* p, Args&&... args) {
        ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
};

} // namespace gz
