// uninitialized.h — an allocator whose containers default-initialize their elements: growing a
// std::vector of plain records or planes writes nothing until the code that fills them does.
// Its memory is aligned to a cache line, so a vector of floats holds whole aligned vectors of
// the widest lanes (AVX-512's 64 bytes) from its first element on.
#pragma once

#include <cstddef>
#include <memory>
#include <new>
#include <utility>

namespace gz {

template <class T> struct Uninitialized {
    using value_type = T;
    static constexpr std::align_val_t kAlign{alignof(T) > 64 ? alignof(T) : 64};
    template <class U> struct rebind { using other = Uninitialized<U>; };
    Uninitialized() = default;
    template <class U> Uninitialized(const Uninitialized<U>&) {}
    T* allocate(size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), kAlign)); }
    void deallocate(T* p, size_t) { ::operator delete(p, kAlign); }
    template <class U> void construct(U* p) { ::new (static_cast<void*>(p)) U; }
    template <class U, class... Args> void construct(U* p, Args&&... args) {
        ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
    template <class U> bool operator==(const Uninitialized<U>&) const { return true; }
};

} // namespace gz
