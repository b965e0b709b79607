// simd/cpu.h — what the running CPU can execute, and the floating-point mode of a thread.
#pragma once

namespace gz::simd {

// True when the CPU and OS run AVX2 and FMA code. Asks the CPU directly
// (__builtin_cpu_supports): xsimd 8.1's run-time detection misreads AVX on some CPUs.
bool cpuHasAvx2Fma();
// True when the CPU and OS run AVX-512F code (libgcc checks that the OS saves the ZMM state).
bool cpuHasAvx512();

// Sets flush-to-zero and denormals-are-zero for the calling thread while alive and restores the
// previous mode after. Every rendering thread runs under one: denormals would slow the lighting
// math several times over, and both backends must see the same arithmetic.
class FlushDenormals {
  public:
    FlushDenormals();
    ~FlushDenormals();
    FlushDenormals(const FlushDenormals&) = delete;
    FlushDenormals& operator=(const FlushDenormals&) = delete;

  private:
    unsigned saved_;
};

} // namespace gz::simd
