// gz/backend.h — which kernels shade.
#pragma once

namespace gz {

// The 8-lane SIMD kernels or their 1-lane scalar twin. Both give bit-identical results (the same
// operations in the same order at both widths).
enum class Backend { Simd, Scalar };

// The instruction-set level the kernels were built for; Auto picks the best this CPU runs:
// Avx2 (AVX2 + FMA, 8 lanes) or Baseline (SSE2, 4 lanes, any x86-64). Results are bit-identical
// across backends and thread counts for one ISA level; the AVX2 kernels use fused multiply-add,
// so they may differ from the baseline ones in the last bit.
enum class Isa { Auto, Avx2, Baseline };

const char* backendName(Backend b); // "simd" / "scalar"
const char* isaName(Isa isa);       // "auto" / "avx2" / "baseline"

} // namespace gz
