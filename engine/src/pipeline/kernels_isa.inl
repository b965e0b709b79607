// kernels_isa.inl — the body of every kernels_<isa>.cpp: the lane vocabulary and the kernel
// templates, all inside namespace gz::GZ_ISA; the file that includes it instantiates its tables.
#include "pipeline/kernels.h"
#include "simd/lanes.h"

#include <cstddef>

namespace gz::GZ_ISA {

// In dependency order (each block apart so that include sorting keeps it).
#include "pipeline/shade.inl"

#include "pipeline/vertex.inl"

#include "pipeline/color.inl"

#include "pipeline/raster.inl"

#include "pipeline/fragment.inl"

#include "pipeline/tile.inl"

#include "pipeline/resolve.inl"

#if GZ_ISA_FMA
#include "pipeline/setup.inl"
#endif

// One level's kernels at the lane type L, with setup's fast path where it has one.
template <class L, SetupDone (*Setup)(const SetupJob&)> const Kernels& kernelTable() {
    static const Kernels table{&vertexKernel<L>, &renderTileKernel<L>, &shadeKernel<L>, Setup,
                               &resolveKernel<L>};
    return table;
}

} // namespace gz::GZ_ISA
