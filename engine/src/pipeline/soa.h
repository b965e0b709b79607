// soa.h — structure-of-arrays storage: N float planes, 64-byte aligned, padded to whole vectors
// of the widest lanes (limits::kMaxLanes).
#pragma once

#include "pipeline/limits.h"

#include <array>
#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>

namespace gz {

template <int N> class SoaPlanes {
  public:
    // Room for `count` entries per plane (padded to a multiple of kMaxLanes, the padding zeroed).
    void resize(size_t count) {
        constexpr size_t kLanes = limits::kMaxLanes;
        size_t padded = (count + kLanes - 1) / kLanes * kLanes;
        count_ = count;
        padded_ = padded;
        if (padded > capacity_) {
            size_t bytes = padded * sizeof(float);
            for (auto& p : planes_) {
                p.reset(static_cast<float*>(std::aligned_alloc(64, bytes)));
                if (!p) throw std::bad_alloc();
            }
            capacity_ = padded;
        }
        for (auto& p : planes_)
            for (size_t i = count; i < padded; ++i) p[i] = 0.f;
    }
    float* plane(int i) { return planes_[i].get(); }
    const float* plane(int i) const { return planes_[i].get(); }
    size_t count() const { return count_; }
    size_t padded() const { return padded_; }

  private:
    struct Free {
        void operator()(float* p) const { std::free(p); }
    };
    std::array<std::unique_ptr<float[], Free>, N> planes_;
    size_t count_ = 0, padded_ = 0, capacity_ = 0;
};

} // namespace gz
