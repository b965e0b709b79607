#include "frame.h"

#include "simd/cpu.h"

#include <algorithm>
#include <atomic>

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

void Frame::resize(int width, int height) {
    tris_.clear();
    states_.clear();
    lights_.clear();
    for (auto& b : bins_) b.clear();
    pendingClear_ = {};
    if (width == width_ && height == height_) return; // keep the buffers (the caller clears)
    width_ = width;
    height_ = height;
    tilesX_ = (width + kTileSize - 1) / kTileSize;
    tilesY_ = (height + kTileSize - 1) / kTileSize;
    stamps_.assign(size_t(tilesX_) * tilesY_ * kStampsPerTile, StampData{});
    bins_.assign(size_t(tilesX_) * tilesY_, {});
}

uint32_t Frame::addState(const DrawStateK& state, const std::vector<LightK>& lights) {
    lights_.push_back(lights);
    DrawStateK s = state;
    s.shade.lights = lights_.back().data();
    s.shade.lightCount = int(lights_.back().size());
    states_.push_back(s);
    return uint32_t(states_.size() - 1);
}

void Frame::bin(size_t first) {
    for (size_t i = first; i < tris_.size(); ++i) {
        const TriSetup& t = tris_[i];
        for (int ty = t.minY >> kTileOrder; ty <= t.maxY >> kTileOrder; ++ty)
            for (int tx = t.minX >> kTileOrder; tx <= t.maxX >> kTileOrder; ++tx)
                bins_[size_t(ty) * tilesX_ + tx].push_back(uint32_t(i));
    }
}

uint64_t Frame::render(const Kernels& kernels, tbb::task_arena& arena) {
    const bool clearing = pendingClear_.color || pendingClear_.depth;
    std::atomic<uint64_t> written{0};
    if (!tris_.empty() || clearing) {
        arena.execute([&] {
            tbb::parallel_for(tbb::blocked_range<size_t>(0, bins_.size(), 1),
                              [&](const tbb::blocked_range<size_t>& range) {
                                  simd::FlushDenormals ftz;
                                  uint64_t local = 0;
                                  for (size_t tile = range.begin(); tile != range.end(); ++tile) {
                                      if (clearing) clearTile(tile);
                                      const auto& ids = bins_[tile];
                                      if (ids.empty()) continue;
                                      TileJob job{stamps_.data() + tile * kStampsPerTile,
                                                  int(tile % tilesX_) * kTileSize,
                                                  int(tile / tilesX_) * kTileSize,
                                                  width_,
                                                  height_,
                                                  tris_.data(),
                                                  ids.data(),
                                                  ids.size(),
                                                  states_.data()};
                                      local += kernels.renderTile(job);
                                  }
                                  written += local;
                              });
        });
    }
    for (auto& b : bins_) b.clear();
    tris_.clear();
    states_.clear();
    lights_.clear();
    pendingClear_ = {};
    return written;
}

void Frame::clear(bool color, bool depth, const float rgba[4], float depthValue) {
    // render() has run, so a clear still pending has no triangles after it: merge the two.
    if (color) {
        pendingClear_.color = true;
        std::copy(rgba, rgba + 4, pendingClear_.rgba);
    }
    if (depth) {
        pendingClear_.depth = true;
        pendingClear_.depth_ = depthValue;
    }
}

void Frame::clearTile(size_t tile) {
    const PendingClear& c = pendingClear_;
    StampData* first = stamps_.data() + tile * kStampsPerTile;
    for (StampData* s = first; s != first + kStampsPerTile; ++s) {
        if (c.depth) std::fill(std::begin(s->d), std::end(s->d), c.depth_);
        if (c.color) {
            std::fill(std::begin(s->r), std::end(s->r), c.rgba[0]);
            std::fill(std::begin(s->g), std::end(s->g), c.rgba[1]);
            std::fill(std::begin(s->b), std::end(s->b), c.rgba[2]);
            std::fill(std::begin(s->a), std::end(s->a), c.rgba[3]);
        }
    }
}

void Frame::applyPendingClear() {
    if (!pendingClear_.color && !pendingClear_.depth) return;
    for (size_t tile = 0; tile < bins_.size(); ++tile) clearTile(tile);
    pendingClear_ = {};
}

// The stamp holding pixel (x, y) and the pixel's lane in it (simd/lanes.h kStampLaneX/Y).
const StampData& Frame::stampAt(int x, int y, int& lane) const {
    const size_t tile = size_t(y >> kTileOrder) * tilesX_ + (x >> kTileOrder);
    const int lx = x & (kTileSize - 1), ly = y & (kTileSize - 1);
    const int sx = lx % kStampW, sy = ly % kStampH;
    lane = (sx >> 1) * 4 + sy * 2 + (sx & 1);
    return stamps_[tile * kStampsPerTile + size_t(ly / kStampH) * kStampsPerTileRow + lx / kStampW];
}

StampData& Frame::stampAt(int x, int y, int& lane) {
    return const_cast<StampData&>(std::as_const(*this).stampAt(x, y, lane));
}

Image Frame::resolve() {
    applyPendingClear();
    Image img(width_, height_);
    for (int y = 0; y < height_; ++y)
        for (int x = 0; x < width_; ++x) {
            int lane;
            const StampData& s = stampAt(x, y, lane);
            float* p = img.pixel(x, y);
            p[0] = s.r[lane];
            p[1] = s.g[lane];
            p[2] = s.b[lane];
            p[3] = s.a[lane];
        }
    return img;
}

std::vector<float> Frame::resolveDepth() {
    applyPendingClear();
    std::vector<float> d(size_t(width_) * height_);
    for (int y = 0; y < height_; ++y)
        for (int x = 0; x < width_; ++x) {
            int lane;
            d[size_t(y) * width_ + x] = stampAt(x, y, lane).d[lane];
        }
    return d;
}

} // namespace gz
