#include "pipeline/frame.h"

#include "simd/cpu.h"

#include <algorithm>
#include <atomic>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace gz {

using limits::kPixelsPerTile;
using limits::kTileSize;

void Frame::resize(int width, int height, PixelFormat format) {
    if (width == width_ && height == height_ && format == format_)
        return; // keep the buffers (the caller clears)
    width_ = width;
    height_ = height;
    format_ = format;
    tilesX_ = (width + kTileSize - 1) / kTileSize;
    tilesY_ = (height + kTileSize - 1) / kTileSize;
    const size_t tiles = size_t(tilesX_) * size_t(tilesY_);
    // A new frame is all zeros, lazily: no plane is written until a triangle lands.
    depth_.resize(tiles * kPixelsPerTile);
    color_.resize(tiles * colorFloatsPerTile());
    lazy_.assign(tiles, kLazyColor | kLazyDepth);
    std::fill(std::begin(clearRgba_), std::end(clearRgba_), 0.f);
    clearDepth_ = 0.f;
}

FragmentCounts Frame::render(const Kernels& kernels, Bins& bins, tbb::task_arena& arena) {
    std::atomic<uint64_t> written{0}, lit{0};
    if (bins.pending() != 0) {
        arena.execute([&] {
            tbb::parallel_for(
                tbb::blocked_range<size_t>(0, tiles(), 1),
                [&](const tbb::blocked_range<size_t>& range) {
                    simd::FlushDenormals ftz;
                    FragmentCounts local{};
                    for (size_t tile = range.begin(); tile != range.end(); ++tile) {
                        const auto& tris = bins.tile(tile);
                        if (tris.empty()) continue;
                        TileJob job{depth_.data() + tile * kPixelsPerTile,
                                    color_.data() + tile * colorFloatsPerTile(),
                                    colorFormat(),
                                    int(tile % tilesX_) * kTileSize,
                                    int(tile / tilesX_) * kTileSize,
                                    width_,
                                    height_,
                                    tris.data(),
                                    tris.size(),
                                    bins.states(),
                                    lazy_[tile],
                                    {clearRgba_[0], clearRgba_[1], clearRgba_[2], clearRgba_[3]},
                                    clearDepth_,
                                    false};
                        // The next tile with triangles, a few ahead at most (raster.h).
                        for (size_t next = tile + 1; next < tiles() && next <= tile + 4; ++next)
                            if (!bins.tile(next).empty()) {
                                job.nextDepth = depth_.data() + next * kPixelsPerTile;
                                job.nextColor = color_.data() + next * colorFloatsPerTile();
                                break;
                            }
                        const FragmentCounts counts = kernels.renderTile(job);
                        local.written += counts.written;
                        local.lit += counts.lit;
                        lazy_[tile] = 0;
                    }
                    written += local.written;
                    lit += local.lit;
                });
        });
    }
    bins.release();
    return {written, lit, 0};
}

void Frame::clear(bool color, bool depth, const float rgba[4], float depthValue) {
    const uint8_t planes = (color ? kLazyColor : 0) | (depth ? kLazyDepth : 0);
    if (color) std::copy(rgba, rgba + 4, clearRgba_);
    if (depth) clearDepth_ = depthValue;
    for (uint8_t& l : lazy_) l |= planes;
}

// Tile by tile in parallel (row by row of the image across the tiles took 1.6 times as long on
// one thread): each tile's rows land in the image at its own place.
void Frame::resolveInto(const Kernels& kernels, tbb::task_arena& arena, bool depth,
                        unsigned char* out) const {
    const ColorFormat format = colorFormat();
    const float* planes = depth ? depth_.data() : color_.data();
    const size_t floatsPerTile = depth ? size_t(kPixelsPerTile) : colorFloatsPerTile();
    // Per pixel: a float of depth, or 4 bytes / 4 floats of color.
    const size_t bytes = depth                          ? sizeof(float)
                         : format == ColorFormat::Rgba8 ? 4
                                                        : 4 * sizeof(float);
    const size_t stride = size_t(width_) * bytes;
    arena.execute([&] {
        tbb::parallel_for(size_t(0), tiles(), [&](size_t tile) {
            const int tx = int(tile % tilesX_) * kTileSize, ty = int(tile / tilesX_) * kTileSize;
            ResolveJob job{};
            job.planes = planes + tile * floatsPerTile;
            job.format = format;
            job.depth = depth;
            job.lazy = lazy(tile, depth ? kLazyDepth : kLazyColor);
            if (depth)
                job.clear[0] = clearDepth_;
            else
                std::copy(std::begin(clearRgba_), std::end(clearRgba_), job.clear);
            job.columns = std::min(kTileSize, width_ - tx);
            job.rows = std::min(kTileSize, height_ - ty);
            job.out = out + size_t(ty) * stride + size_t(tx) * bytes;
            job.stride = stride;
            kernels.resolve(job);
        });
    });
}

Image Frame::resolve(const Kernels& kernels, tbb::task_arena& arena) const {
    Image img(width_, height_, format_);
    resolveInto(kernels, arena, false,
                format_ == PixelFormat::Rgba8 ? img.pixel8(0, 0)
                                              : reinterpret_cast<unsigned char*>(img.pixel(0, 0)));
    return img;
}

std::vector<float> Frame::resolveDepth(const Kernels& kernels, tbb::task_arena& arena) const {
    std::vector<float> d(size_t(width_) * size_t(height_));
    resolveInto(kernels, arena, true, reinterpret_cast<unsigned char*>(d.data()));
    return d;
}

} // namespace gz
