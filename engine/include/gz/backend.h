// gz/backend.h — which kernels shade.
#pragma once

namespace gz {

// The 8-lane SIMD kernels or their 1-lane scalar twin. Both give bit-identical results (the same
// operations in the same order at both widths).
enum class Backend { Simd, Scalar };

// The instruction-set level the kernels were built for; Auto picks the best this CPU runs:
// Avx512 (the AVX2 kernels, with Phong fragments lit 16 at a time by AVX-512F), Avx2 (AVX2 +
// FMA, 8 lanes) or Baseline (SSE2, 4 lanes, any x86-64). Results are bit-identical across
// backends and thread counts for one ISA level; the AVX2 kernels use fused multiply-add, so they
// may differ from the baseline ones in the last bit, and the AVX-512 level's lighting starts
// from AVX-512's 14-bit reciprocal estimates, so it may differ from AVX2's in the last bits.
enum class Isa { Auto, Avx2, Baseline, Avx512 };

const char* backendName(Backend b); // "simd" / "scalar"
const char* isaName(Isa isa);       // "auto" / "avx2" / "baseline" / "avx512"
// Whether this CPU (and OS) runs the kernels of `isa` (Auto: always).
bool isaSupported(Isa isa);

} // namespace gz
