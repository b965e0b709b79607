// gz/backend.h — which kernels shade.
#pragma once

namespace gz {

// The 8-lane SIMD kernels or their 1-lane scalar twin. Both give bit-identical results (the same
// operations in the same order at both widths).
enum class Backend { Simd, Scalar };

// The instruction-set level the kernels were built for; Auto picks the best this CPU runs:
// Avx512 (AVX-512F, 16 lanes), Avx2 (AVX2 + FMA, 8 lanes) or Baseline (SSE2, 4 lanes, any
// x86-64). Avx2x16 is the 16-lane algorithm built from two AVX2 halves, for running and
// testing it on CPUs without AVX-512 (slower than Avx2; Auto never picks it). Results are
// bit-identical across backends and thread counts for one ISA level; the AVX2 kernels use
// fused multiply-add, so they may differ from the baseline ones in the last bit, and the
// AVX-512 level starts its reciprocals from AVX-512's 14-bit estimates, so it may differ from
// Avx2 and Avx2x16 (AVX2's 12-bit estimates) in the last bits.
enum class Isa { Auto, Avx2, Baseline, Avx512, Avx2x16 };

const char* backendName(Backend b); // "simd" / "scalar"
const char* isaName(Isa isa);       // "auto" / "avx2" / "baseline" / "avx512" / "avx2x16"
// Whether this CPU (and OS) runs the kernels of `isa` (Auto: always).
bool isaSupported(Isa isa);

} // namespace gz
