// The baseline kernels: SSE2 (every x86-64), 4 lanes, no FMA; and their scalar twin. Both set
// up triangles one at a time (setup.inl in ScalarD).
#define GZ_ISA sse2
#define GZ_ISA_FMA 0
#include "pipeline/kernels_isa.inl"

namespace gz::sse2 {
const Kernels& wideKernels() { return kernelTable<Wide, ScalarD>(); }
const Kernels& scalarKernels() { return kernelTable<Scalar, ScalarD>(); }
} // namespace gz::sse2
