// frame.h — the tiled framebuffer: renders the binned triangles tile by tile, and resolves.
//
// Consumes: the bins (bin.h: per tile its set-up triangles in submission order, and their draw
// states). Produces: the frame, resolved to a linear image on request. The frame is stored as
// 64x64 tiles, each one's depth (floats) and color (in the frame's format, raster.h
// ColorFormat) contiguous and pair-major, so a tile's pass touches two 16 KiB blocks (RGBA8)
// and one pair of either plane is one aligned vector of 16 (two of 8, ...). Rendering runs the
// tiles in parallel, each one's triangles in order, so the result does not depend on the
// thread count.
#pragma once

#include "pipeline/bin.h"
#include "pipeline/kernels.h"
#include "pipeline/uninitialized.h"

#include <gz/image.h>

#include <vector>

#include <tbb/task_arena.h>

namespace gz {

class Frame {
  public:
    // A new size or format makes every plane 0 (lazily: nothing is written); the same size and
    // format keep the planes as they are. Bins for the frame: resize(tilesX(), tilesY()).
    void resize(int width, int height, PixelFormat format);
    int width() const { return width_; }
    int height() const { return height_; }
    int tilesX() const { return tilesX_; }
    int tilesY() const { return tilesY_; }
    PixelFormat format() const { return format_; } // of the image resolve() makes
    bool empty() const { return width_ == 0; }

    // Renders every triangle pending in `bins` (binned for this frame's tiles), then releases
    // them.
    FragmentCounts render(const Kernels& kernels, Bins& bins, tbb::task_arena& arena);

    // Fills the chosen planes (call after render()). Lazily: a tile's planes hold the clear
    // values without being written until a triangle lands in the tile (the tile kernel then
    // fills them, in the parallel render pass, right before the tile's triangles); tiles no
    // triangle touches are never written, and resolve reads the clear values for them.
    void clear(bool color, bool depth, const float rgba[4], float depthValue);
    // The frame as a linear image in format(), and its depth (row-major, row 0 at the top),
    // tile by tile in parallel, each tile by the kernels' resolve. An RGBA8 frame holds
    // toUnorm8 of each value the RGBA32F frame would hold.
    Image resolve(const Kernels& kernels, tbb::task_arena& arena) const;
    std::vector<float> resolveDepth(const Kernels& kernels, tbb::task_arena& arena) const;

  private:
    // Runs kernels.resolve on every tile's plane (depth, or color in the frame's format) into
    // the linear image at `out`.
    void resolveInto(const Kernels& kernels, tbb::task_arena& arena, bool depth,
                     unsigned char* out) const;
    bool lazy(size_t tile, LazyPlane plane) const { return (lazy_[tile] & plane) != 0; }
    size_t tiles() const { return lazy_.size(); }
    size_t colorFloatsPerTile() const {
        return limits::kPairsPerTile * colorFloatsPerPair(colorFormat());
    }
    // format_, as the kernels name it.
    ColorFormat colorFormat() const {
        return format_ == PixelFormat::Rgba8 ? ColorFormat::Rgba8 : ColorFormat::Rgba32F;
    }

    int width_ = 0, height_ = 0, tilesX_ = 0, tilesY_ = 0;
    PixelFormat format_ = PixelFormat::Rgba8;
    // Default-initialized: resizing writes nothing (a new frame's tiles hold their clear values
    // lazily, so no plane is read before it is written). Tile-major, then pair-major.
    std::vector<float, Uninitialized<float>> depth_, color_;
    std::vector<uint8_t> lazy_; // per tile: LazyPlane bits of planes that hold the clear values
    float clearRgba_[4] = {0, 0, 0, 0}, clearDepth_ = 0;
};

} // namespace gz
