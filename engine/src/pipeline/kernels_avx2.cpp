// The kernels for AVX2 + FMA: 8 lanes, 16 from two 8-lane halves (the avx2x16 level), and the
// scalar twin, all built with the same flags. The only source built with -mavx2 -mfma alone.
// Setup runs in four double lanes (setup.inl) for the wide kernels, in one for the scalar twin:
// the same source, the same bits.
#define GZ_ISA avx2
#define GZ_ISA_FMA 1
#include "pipeline/kernels_isa.inl"

namespace gz::avx2 {
const Kernels& wideKernels() { return kernelTable<Wide, WideD>(); }
const Kernels& twiceKernels() { return kernelTable<Twice<Wide>, WideD>(); }
const Kernels& scalarKernels() { return kernelTable<Scalar, ScalarD>(); }
} // namespace gz::avx2
