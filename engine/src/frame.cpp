#include "frame.h"

#include "simd/cpu.h"

#include <algorithm>
#include <atomic>
#include <stdexcept>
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

Frame& Frame::operator=(const Frame& other) {
    if (other.pending_ != 0 || pending_ != 0)
        throw std::logic_error("gz::Frame: copying a frame with pending triangles");
    width_ = other.width_;
    height_ = other.height_;
    tilesX_ = other.tilesX_;
    tilesY_ = other.tilesY_;
    stamps_ = other.stamps_;
    bins_.resize(other.bins_.size());
    lazy_ = other.lazy_;
    std::copy(std::begin(other.clearRgba_), std::end(other.clearRgba_), clearRgba_);
    clearDepth_ = other.clearDepth_;
    states_.clear();
    lights_.clear();
    return *this;
}

Frame& Frame::operator=(Frame&& other) noexcept {
    if (this == &other) return *this;
    width_ = std::exchange(other.width_, 0);
    height_ = std::exchange(other.height_, 0);
    tilesX_ = std::exchange(other.tilesX_, 0);
    tilesY_ = std::exchange(other.tilesY_, 0);
    stamps_ = std::move(other.stamps_);
    parts_ = std::move(other.parts_);
    spare_ = std::move(other.spare_);
    pending_ = std::exchange(other.pending_, 0);
    spareRecords_ = std::exchange(other.spareRecords_, 0);
    bins_ = std::move(other.bins_);
    states_ = std::move(other.states_);
    lights_ = std::move(other.lights_);
    lazy_ = std::move(other.lazy_);
    std::copy(std::begin(other.clearRgba_), std::end(other.clearRgba_), clearRgba_);
    clearDepth_ = other.clearDepth_;
    other.stamps_.clear(), other.parts_.clear(), other.spare_.clear(), other.bins_.clear();
    other.states_.clear(), other.lights_.clear(), other.lazy_.clear();
    return *this;
}

// Rendered parts are kept for reuse up to twice the pending limit's records (a frame's worth of
// parts); the rest are freed, so many small draws cannot each keep a large part alive.
void Frame::releasePending() {
    for (auto& b : bins_) b.clear();
    constexpr size_t kSpareRecords = 2 * size_t(limits::kMaxPendingTriangles);
    for (auto& p : parts_) {
        if (spareRecords_ + p.capacity() > kSpareRecords) continue; // freed with parts_
        p.clear();
        spareRecords_ += p.capacity();
        spare_.push_back(std::move(p));
    }
    parts_.clear();
    pending_ = 0;
    states_.clear();
    lights_.clear();
}

void Frame::resize(int width, int height) {
    releasePending();
    if (width == width_ && height == height_) return; // keep the buffers (the caller clears)
    width_ = width;
    height_ = height;
    tilesX_ = (width + kTileSize - 1) / kTileSize;
    tilesY_ = (height + kTileSize - 1) / kTileSize;
    // A new frame is all zeros, lazily: no plane is written until a triangle lands.
    stamps_.resize(size_t(tilesX_) * tilesY_ * kStampsPerTile);
    bins_.assign(size_t(tilesX_) * tilesY_, {});
    lazy_.assign(bins_.size(), kLazyColor | kLazyDepth);
    std::fill(std::begin(clearRgba_), std::end(clearRgba_), 0.f);
    clearDepth_ = 0.f;
}

uint32_t Frame::addState(const DrawStateK& state, const std::vector<LightK>& lights) {
    lights_.push_back(lights);
    DrawStateK s = state;
    s.shade.lights = lights_.back().data();
    s.shade.lightCount = int(lights_.back().size());
    states_.push_back(s);
    return uint32_t(states_.size() - 1);
}

void Frame::binPart(const TriList& part, PartBins& bins) const {
    // A counting sort by tile: count each tile's entries, then place them in order.
    const size_t tiles = bins_.size();
    bins.start.assign(tiles + 1, 0);
    const auto forTiles = [&](const TriSetup& t, auto&& f) {
        for (int ty = t.minY >> kTileOrder; ty <= t.maxY >> kTileOrder; ++ty)
            for (int tx = t.minX >> kTileOrder; tx <= t.maxX >> kTileOrder; ++tx)
                f(size_t(ty) * tilesX_ + tx);
    };
    for (const TriSetup& t : part) forTiles(t, [&](size_t tile) { ++bins.start[tile + 1]; });
    for (size_t tile = 0; tile < tiles; ++tile) bins.start[tile + 1] += bins.start[tile];
    bins.index.resize(bins.start[tiles]);
    std::vector<uint32_t> next(bins.start.begin(), bins.start.end() - 1);
    for (size_t i = 0; i < part.size(); ++i)
        forTiles(part[i], [&](size_t tile) { bins.index[next[tile]++] = uint32_t(i); });
}

void Frame::append(TriList* parts, const PartBins* bins, size_t count, tbb::task_arena& arena) {
    try {
        parts_.reserve(parts_.size() + count); // so the moves below cannot throw
        arena.execute([&] {
            tbb::parallel_for(tbb::blocked_range<size_t>(0, bins_.size(), 8),
                              [&](const tbb::blocked_range<size_t>& range) {
                                  for (size_t tile = range.begin(); tile != range.end(); ++tile)
                                      for (size_t p = 0; p < count; ++p)
                                          for (uint32_t k = bins[p].start[tile];
                                               k < bins[p].start[tile + 1]; ++k)
                                              bins_[tile].push_back(&parts[p][bins[p].index[k]]);
                              });
        });
    } catch (...) {
        releasePending(); // no bin may address the caller's parts
        throw;
    }
    // Moving a vector keeps its elements where they are, so the addresses stay valid. Empty
    // parts (every triangle culled) stay with the caller.
    for (size_t p = 0; p < count; ++p) {
        if (parts[p].empty()) continue;
        pending_ += parts[p].size();
        parts_.push_back(std::move(parts[p]));
        parts[p] = {};
        if (!spare_.empty()) {
            parts[p] = std::move(spare_.back());
            spare_.pop_back();
            spareRecords_ -= parts[p].capacity();
        }
    }
}

FragmentCounts Frame::render(const Kernels& kernels, tbb::task_arena& arena) {
    std::atomic<uint64_t> written{0}, lit{0};
    if (pending_ != 0) {
        arena.execute([&] {
            tbb::parallel_for(
                tbb::blocked_range<size_t>(0, bins_.size(), 1),
                [&](const tbb::blocked_range<size_t>& range) {
                    simd::FlushDenormals ftz;
                    FragmentCounts local{};
                    for (size_t tile = range.begin(); tile != range.end(); ++tile) {
                        const auto& tris = bins_[tile];
                        if (tris.empty()) continue;
                        TileJob job{stamps_.data() + tile * kStampsPerTile,
                                    int(tile % tilesX_) * kTileSize,
                                    int(tile / tilesX_) * kTileSize,
                                    width_,
                                    height_,
                                    tris.data(),
                                    tris.size(),
                                    states_.data(),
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
    releasePending();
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
        tbb::parallel_for(size_t(0), bins_.size(), [&](size_t tile) {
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
    Image img(width_, height_);
    forEachStamp(arena, kLazyColor,
                 [&](int x, int y, const StampData& s, int columns, int rows, bool lazyTile) {
                     const auto put = [&](int i, int j) {
                         float* p = img.pixel(x + i, y + j);
                         if (lazyTile) {
                             for (int c = 0; c < 4; ++c) p[c] = clearRgba_[c];
                             return;
                         }
                         const int lane = limits::kStampLane.lane[j][i];
                         p[0] = s.r[lane];
                         p[1] = s.g[lane];
                         p[2] = s.b[lane];
                         p[3] = s.a[lane];
                     };
                     if (columns == kStampW && rows == kStampH) { // constant lanes, unrolled
                         for (int j = 0; j < kStampH; ++j)
                             for (int i = 0; i < kStampW; ++i) put(i, j);
                         return;
                     }
                     for (int j = 0; j < rows; ++j)
                         for (int i = 0; i < columns; ++i) put(i, j);
                 });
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
