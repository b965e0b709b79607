#include "simd/cpu.h"

#include <xmmintrin.h>

namespace gz::simd {

bool cpuHasAvx2Fma() {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
}

bool cpuHasAvx512() {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx512f");
}

// MXCSR bits: 15 = flush to zero, 6 = denormals are zero.
constexpr unsigned kFtzDaz = (1u << 15) | (1u << 6);

FlushDenormals::FlushDenormals() : saved_(_mm_getcsr()) { _mm_setcsr(saved_ | kFtzDaz); }
FlushDenormals::~FlushDenormals() { _mm_setcsr(saved_); }

} // namespace gz::simd
