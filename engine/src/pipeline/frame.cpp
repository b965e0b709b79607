#include "pipeline/frame.h"

#include "simd/cpu.h"

#include <algorithm>
#include <atomic>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace gz {

using limits::kStampH;
using limits::kStampsPerTile;
using limits::kStampsPerTileRow;
using limits::kStampW;
using limits::kTileOrder;
using limits::kTileSize;

void Frame::resize(int width, int height, PixelFormat format) {
    // The same frame: keep the buffers (the caller clears).
    if (width == width_ && height == height_ && format == format_) return;
    format_ = format;
    width_ = width;
    height_ = height;
    tilesX_ = (width + kTileSize - 1) / kTileSize;
    tilesY_ = (height + kTileSize - 1) / kTileSize;
    // A new frame is all zeros, lazily: no plane is written until a triangle lands.
    stamps_.resize(size_t(tilesX_) * tilesY_ * kStampsPerTile);
    lazy_.assign(size_t(tilesX_) * tilesY_, kLazyColor | kLazyDepth);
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
                        TileJob job{stamps_.data() + tile * kStampsPerTile,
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

// Calls f(x, y, stamp, columns, rows, lazy) for every stamp of the frame, tile by tile in
// parallel: (x, y) is its top-left pixel, columns x rows of its pixels (at most kStampW x kStampH)
// lie inside the frame, and the pixel (x + i, y + j) is lane kStampLane.lane[j][i] of its planes.
// (Row by row of the image across the tiles, the image took 1.6 times as long on one thread.)
template <class F> void Frame::forEachStamp(tbb::task_arena& arena, LazyPlane plane, F&& f) const {
    arena.execute([&] {
        tbb::parallel_for(size_t(0), tiles(), [&](size_t tile) {
            const int tx = int(tile % tilesX_) * kTileSize, ty = int(tile / tilesX_) * kTileSize;
            const int w = std::min(kTileSize, width_ - tx), h = std::min(kTileSize, height_ - ty);
            const bool lazyTile = lazy(tile, plane);
            const StampData* stamps = stamps_.data() + tile * kStampsPerTile;
            for (int ly = 0; ly < h; ly += kStampH)
                for (int lx = 0; lx < w; lx += kStampW)
                    f(tx + lx, ty + ly, stamps[ly / kStampH * kStampsPerTileRow + lx / kStampW],
                      std::min(kStampW, w - lx), std::min(kStampH, h - ly), lazyTile);
        });
    });
}

Image Frame::resolve(tbb::task_arena& arena) const {
    Image img(width_, height_, format_);
    if (empty()) return img;
    // Writes the frame through `base` (pixel (0, 0) of the image: floats or bytes), each value
    // converted by `convert`.
    const auto resolveInto = [&](auto* base, auto convert) {
        using T = std::remove_pointer_t<decltype(base)>;
        T clear[4];
        for (int c = 0; c < 4; ++c) clear[c] = convert(clearRgba_[c]);
        forEachStamp(arena, kLazyColor,
                     [&](int x, int y, const StampData& s, int columns, int rows, bool lazyTile) {
                         const auto put = [&](int i, int j) {
                             T* p = base + (size_t(y + j) * width_ + size_t(x + i)) * 4;
                             if (lazyTile) {
                                 for (int c = 0; c < 4; ++c) p[c] = clear[c];
                                 return;
                             }
                             const int lane = limits::kStampLane.lane[j][i];
                             p[0] = convert(s.r[lane]);
                             p[1] = convert(s.g[lane]);
                             p[2] = convert(s.b[lane]);
                             p[3] = convert(s.a[lane]);
                         };
                         if (columns == kStampW && rows == kStampH) { // constant lanes, unrolled
                             for (int j = 0; j < kStampH; ++j)
                                 for (int i = 0; i < kStampW; ++i) put(i, j);
                             return;
                         }
                         for (int j = 0; j < rows; ++j)
                             for (int i = 0; i < columns; ++i) put(i, j);
                     });
    };
    // For now the frame stores floats in either format; an RGBA8 frame is converted as its
    // image is made, value by value, the way toRgba8() converts an RGBA32F image.
    if (format_ == PixelFormat::Rgba8)
        resolveInto(img.pixel8(0, 0), [](float v) { return toUnorm8(v); });
    else
        resolveInto(img.pixel(0, 0), [](float v) { return v; });
    return img;
}

std::vector<float> Frame::resolveDepth(tbb::task_arena& arena) const {
    std::vector<float> d(size_t(width_) * height_);
    forEachStamp(arena, kLazyDepth,
                 [&](int x, int y, const StampData& s, int columns, int rows, bool lazyTile) {
                     const auto put = [&](int i, int j) {
                         d[size_t(y + j) * width_ + size_t(x + i)] =
                             lazyTile ? clearDepth_ : s.d[limits::kStampLane.lane[j][i]];
                     };
                     if (columns == kStampW && rows == kStampH) {
                         for (int j = 0; j < kStampH; ++j)
                             for (int i = 0; i < kStampW; ++i) put(i, j);
                         return;
                     }
                     for (int j = 0; j < rows; ++j)
                         for (int i = 0; i < columns; ++i) put(i, j);
                 });
    return d;
}

} // namespace gz
