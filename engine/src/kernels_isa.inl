// kernels_isa.inl — the body of every kernels_<isa>.cpp: the lane vocabulary, the kernel
// templates and their two instantiations, all inside namespace gz::GZ_ISA.
#include "kernels.h"
#include "simd/lanes.h"

namespace gz::GZ_ISA {

// In dependency order (each block apart so that include sorting keeps it).
#include "shade.inl"

#include "vertex.inl"

#include "raster.inl"

template <class L> const Kernels& kernelTable() {
    static const Kernels table{&vertexKernel<L>, &renderTileKernel<L>, &shadeKernel<L>};
    return table;
}

const Kernels& wideKernels() { return kernelTable<Wide>(); }
const Kernels& scalarKernels() { return kernelTable<Scalar>(); }

} // namespace gz::GZ_ISA
