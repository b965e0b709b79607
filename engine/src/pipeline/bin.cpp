#include "pipeline/bin.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace gz {

using limits::kTileOrder;

void Bins::resize(int tilesX, int tilesY) {
    release(); // empties every bin; their capacity stays for the next frame's lists
    tilesX_ = tilesX;
    bins_.resize(size_t(tilesX) * size_t(tilesY));
}

void Bins::release() {
    for (auto& b : bins_) b.clear();
    constexpr size_t kSpareRecords = 2 * size_t(limits::kMaxPendingTriangles);
    for (auto& p : parts_) {
        if (spareRecords_ + p.capacity() > kSpareRecords) continue; // freed with parts_
        p.clear(kVaryings);
        spareRecords_ += p.capacity();
        spare_.push_back(std::move(p));
    }
    parts_.clear();
    pending_ = 0;
    states_.clear();
    lights_.clear();
}

uint32_t Bins::addState(const DrawStateK& state, const std::vector<LightK>& lights) {
    lights_.push_back(lights);
    DrawStateK s = state;
    s.shade.lights = lights_.back().data();
    s.shade.lightCount = int(lights_.back().size());
    states_.push_back(s);
    return uint32_t(states_.size() - 1);
}

void Bins::binPart(TriList& part, PartBins& bins) const {
    part.link();
    // A counting sort by tile: count each tile's entries, then place them in order. Most
    // triangles lie in one tile: the counting pass notes it (`single`), so the placing pass
    // reads no record for them.
    const size_t tiles = bins_.size();
    bins.start.assign(tiles + 1, 0);
    bins.single.resize(part.size());
    constexpr uint32_t kSeveral = ~uint32_t(0);
    const auto forTiles = [&](const TriSetup& t, auto&& f) {
        for (int ty = t.minY >> kTileOrder; ty <= t.maxY >> kTileOrder; ++ty)
            for (int tx = t.minX >> kTileOrder; tx <= t.maxX >> kTileOrder; ++tx)
                f(size_t(ty) * tilesX_ + tx);
    };
    for (size_t i = 0; i < part.size(); ++i) {
        const TriSetup& t = part[i];
        const int tx = t.minX >> kTileOrder, ty = t.minY >> kTileOrder;
        if (tx == t.maxX >> kTileOrder && ty == t.maxY >> kTileOrder) {
            const size_t tile = size_t(ty) * tilesX_ + tx;
            bins.single[i] = uint32_t(tile);
            ++bins.start[tile + 1];
        } else {
            bins.single[i] = kSeveral;
            forTiles(t, [&](size_t tile) { ++bins.start[tile + 1]; });
        }
    }
    for (size_t tile = 0; tile < tiles; ++tile) bins.start[tile + 1] += bins.start[tile];
    bins.index.resize(bins.start[tiles]);
    bins.next.assign(bins.start.begin(), bins.start.end() - 1);
    uint32_t* const next = bins.next.data();
    for (size_t i = 0; i < part.size(); ++i) {
        if (const uint32_t tile = bins.single[i]; tile != kSeveral)
            bins.index[next[tile]++] = uint32_t(i);
        else
            forTiles(part[i], [&](size_t t) { bins.index[next[t]++] = uint32_t(i); });
    }
}

// The parts' entries of one tile after its own, sized once (growing by one entry at a time
// was 3% of a frame of small triangles' instructions).
void Bins::appendTile(size_t tile, const TriList* parts, const PartBins* bins, size_t count) {
    std::vector<const TriSetup*>& list = bins_[tile];
    size_t size = list.size();
    for (size_t p = 0; p < count; ++p) size += bins[p].start[tile + 1] - bins[p].start[tile];
    if (size == list.size()) return;
    size_t at = list.size();
    list.resize(size);
    for (size_t p = 0; p < count; ++p) {
        const TriSetup* const records = parts[p].begin();
        for (uint32_t k = bins[p].start[tile]; k < bins[p].start[tile + 1]; ++k)
            list[at++] = records + bins[p].index[k];
    }
}

void Bins::append(TriList* parts, const PartBins* bins, size_t count, tbb::task_arena& arena) {
    try {
        parts_.reserve(parts_.size() + count); // so the moves below cannot throw
        arena.execute([&] {
            tbb::parallel_for(tbb::blocked_range<size_t>(0, bins_.size(), 8),
                              [&](const tbb::blocked_range<size_t>& range) {
                                  for (size_t tile = range.begin(); tile != range.end(); ++tile)
                                      appendTile(tile, parts, bins, count);
                              });
        });
    } catch (...) {
        release(); // no bin may address the caller's parts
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

} // namespace gz
