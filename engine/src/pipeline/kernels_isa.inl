// kernels_isa.inl — the body of every kernels_<isa>.cpp: the lane vocabulary, the kernel
// templates and their two instantiations, all inside namespace gz::GZ_ISA.
#include "pipeline/kernels.h"
#include "simd/lanes.h"

namespace gz::GZ_ISA {

// In dependency order (each block apart so that include sorting keeps it).
#include "pipeline/shade.inl"

#include "pipeline/vertex.inl"

#include "pipeline/raster.inl"

#if GZ_ISA_FMA
#include "pipeline/setup.inl"
#endif

// Lighting: who lights Phong fragments (raster.inl), and then the embedding API's kernel too.
template <class L, SetupDone (*Setup)(const SetupJob&), class Lighting = OwnLighting<L>>
const Kernels& kernelTable() {
    static const Kernels table{&vertexKernel<L>, &renderTileKernel<L, Lighting>, &Lighting::shade,
                               Setup};
    return table;
}

// Setup in lanes under AVX2 for the wide kernels; the scalar twin (and the baseline) use
// setup.cpp's scalar code, which computes the same bits.
#if GZ_ISA_FMA
const Kernels& wideKernels() { return kernelTable<Wide, &setupKernel>(); }
#else
const Kernels& wideKernels() { return kernelTable<Wide, nullptr>(); }
#endif
const Kernels& scalarKernels() { return kernelTable<Scalar, nullptr>(); }

} // namespace gz::GZ_ISA
