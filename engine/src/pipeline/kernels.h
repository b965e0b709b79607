// kernels.h — the table of kernels an ISA level runs, and which table this CPU gets.
//
// The kernels (vertex.inl, setup.inl, raster.inl, fragment.inl, shade.inl, resolve.inl) are
// templates over a lane type (simd/lanes.h); each kernels_<isa>.cpp instantiates them inside
// namespace gz::<isa> at that level's widths: avx512 at 16 lanes (Wide16) and 1 (Scalar, with
// AVX-512's estimates), avx2 at 8 (Wide), at 16 from two 8-lane halves (Twice<Wide>, the
// avx2x16 level) and 1, the baseline at 4 and 1. Each stage's records are in its own header;
// they are plain data shared by the ISA builds, so they carry no inline code used by the
// kernels (which could be merged between builds).
#pragma once

#include <gz/backend.h>

#include "pipeline/limits.h"
#include "pipeline/raster.h"
#include "pipeline/setup.h"
#include "pipeline/shade.h"
#include "pipeline/vertex.h"

namespace gz {

struct Kernels {
    void (*vertexStage)(const VertexJob&);
    FragmentCounts (*renderTile)(const TileJob&);
    void (*shade)(const ShadeJob&);
    SetupDone (*setup)(const SetupJob&); // setup.inl in the table's double lanes
    void (*resolve)(const ResolveJob&);
};

// The resolved ISA for a request (Auto: AVX-512, else AVX2+FMA, where the CPU has it, else the
// baseline).
Isa resolveIsa(Isa requested);
// The kernels of a resolved ISA at the backend's width. Throws gz::Error for an ISA the CPU
// does not run.
const Kernels& kernelsFor(Isa isa, Backend backend);

namespace avx2 {
const Kernels& wideKernels();
const Kernels& scalarKernels();
// 16 lanes from two 8-lane halves (Isa::Avx2x16).
const Kernels& twiceKernels();
} // namespace avx2
namespace sse2 {
const Kernels& wideKernels();
const Kernels& scalarKernels();
} // namespace sse2
namespace avx512 {
const Kernels& wideKernels();
const Kernels& scalarKernels();
} // namespace avx512

} // namespace gz
