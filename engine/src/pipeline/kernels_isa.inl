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

#include "pipeline/setup.inl"

// One level's kernels at the lane type L, with setup in the double lanes D.
template <class L, class D> const Kernels& kernelTable() {
    static const Kernels table{&vertexKernel<L>, &renderTileKernel<L>, &shadeKernel<L>,
                               &setupKernel<D>, &resolveKernel<L>};
    return table;
}

} // namespace gz::GZ_ISA
