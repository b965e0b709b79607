// The kernels for AVX-512F: 16 lanes, and their scalar twin, which takes the same 14-bit
// reciprocal estimates. The only source built with -mavx512f. Setup runs in eight double lanes
// (setup.inl in WideD8) for the wide kernels, in one for the scalar twin: the same bits.
#define GZ_ISA avx512
#define GZ_ISA_FMA 1
#define GZ_ISA_AVX512 1
#include "pipeline/kernels_isa.inl"

namespace gz::avx512 {
const Kernels& wideKernels() { return kernelTable<Wide16, WideD8>(); }
const Kernels& scalarKernels() { return kernelTable<Scalar, ScalarD>(); }
} // namespace gz::avx512
