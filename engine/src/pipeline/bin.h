// bin.h — binning: set-up triangles into the screen tiles their bounds touch.
//
// Consumes: parts of TriSetup records (each part set up, and binned, by one thread) and the draw
// states they name. Produces: per 64x64 tile the addresses of its triangles in submission order,
// pending until the frame renders them (Frame::render), which then releases them.
#pragma once

#include "pipeline/kernels.h"
#include "pipeline/setup.h"

#include <deque>
#include <vector>

#include <tbb/task_arena.h>

namespace gz {

class Bins {
  public:
    // Per tile, the entries one part adds: built by binPart on the part's thread.
    struct PartBins {
        std::vector<uint32_t> start; // per tile, where its entries begin in `index` (and the end)
        std::vector<uint32_t> index; // triangles of the part, by tile, in order
        // binPart's scratch: per triangle its one tile (or none: several), per tile the next
        // entry to place.
        std::vector<uint32_t> single, next;
    };

    Bins() = default;
    // Bins address their parts: moving keeps the parts' elements in place, copying cannot.
    Bins(const Bins&) = delete;
    Bins& operator=(const Bins&) = delete;

    // A frame of tilesX x tilesY tiles; drops whatever is pending.
    void resize(int tilesX, int tilesY);

    // Registers a draw state (its lights are copied) for the triangles about to be added.
    uint32_t addState(const DrawStateK& state, const std::vector<LightK>& lights);
    // Triangles set up and not yet rendered.
    size_t pending() const { return pending_; }

    // A counting sort of the part's triangles by tile (any thread); links the part's records
    // to their varyings first (TriList::link: the part is complete).
    void binPart(TriList& part, PartBins& bins) const;
    // Takes the parts over (moved, not copied: each parts[p] is left empty, with the capacity of
    // a part rendered before) and merges their bins tile by tile, in parallel, in part order.
    void append(TriList* parts, const PartBins* bins, size_t count, tbb::task_arena& arena);

    size_t tiles() const { return bins_.size(); }
    const std::vector<const TriSetup*>& tile(size_t t) const { return bins_[t]; }
    const DrawStateK* states() const { return states_.data(); }

    // Drops the pending triangles, their bins and states (after rendering them). Rendered parts
    // are kept for reuse up to twice the pending limit's records.
    void release();

  private:
    void appendTile(size_t tile, const TriList* parts, const PartBins* bins, size_t count);

    int tilesX_ = 0;
    // The pending triangles: the setup parts, and per tile the addresses of its triangles in
    // them, in submission order. Rendered parts wait in spare_ for reuse.
    std::vector<TriList> parts_, spare_;
    size_t pending_ = 0, spareRecords_ = 0; // triangles in parts_, capacity in spare_
    std::vector<std::vector<const TriSetup*>> bins_;
    std::vector<DrawStateK> states_;
    std::deque<std::vector<LightK>> lights_; // stable storage behind states_[i].shade.lights
};

} // namespace gz
