// frame.h — the tiled framebuffer, the bins, and the deferred rendering of pending triangles.
//
// Consumes: TriSetup records and their draw states. Produces: the frame, resolved to a linear
// image on request. The frame is stored as 64x64 tiles of 4x2 stamps (kernels.h StampData), so
// a tile's depth and colors are contiguous and one stamp plane is one aligned vector.
// Triangles are binned into every tile their bounds touch, in submission order; rendering runs
// the tiles in parallel, each one's triangles in order, so the result does not depend on the
// thread count.
#pragma once

#include "kernels.h"
#include "setup.h"
#include "uninitialized.h"

#include <gz/image.h>

#include <deque>
#include <memory>
#include <utility>
#include <vector>

#include <tbb/task_arena.h>

namespace gz {

class Frame {
  public:
    Frame() = default;
    // Copies the planes and the clear values. Snapshots copy a frame after rendering it; one
    // with pending triangles cannot be copied (its bins address its own parts): std::logic_error.
    Frame(const Frame& other) { *this = other; }
    Frame& operator=(const Frame& other);
    // Moved vectors keep their elements, so the bins stay valid; the source is left empty.
    Frame(Frame&& other) noexcept { *this = std::move(other); }
    Frame& operator=(Frame&& other) noexcept;

    // Drops pending triangles. A new size makes every plane 0 (lazily: nothing is written); the
    // same size keeps the planes as they are.
    void resize(int width, int height);
    int width() const { return width_; }
    int height() const { return height_; }
    bool empty() const { return width_ == 0; }

    // Registers a draw state (its lights are copied) for the triangles about to be added.
    uint32_t addState(const DrawStateK& state, const std::vector<LightK>& lights);
    size_t pending() const { return pending_; }

    // Triangles set up in parallel parts, added in part order. Each part is binned by the
    // thread that set it up (binPart, into its PartBins); append then takes the parts over
    // (moved, not copied: each parts[p] is left empty, with the capacity of a part rendered
    // before) and merges their bins tile by tile in parallel.
    struct PartBins {
        std::vector<uint32_t> start; // per tile, where its entries begin in `index` (and the end)
        std::vector<uint32_t> index; // triangles of the part, by tile, in order
    };
    void binPart(const TriList& part, PartBins& bins) const;
    void append(TriList* parts, const PartBins* bins, size_t count, tbb::task_arena& arena);
    // Renders every pending triangle.
    FragmentCounts render(const Kernels& kernels, tbb::task_arena& arena);

    // Fills the chosen planes (call after render()). Lazily: a tile's planes hold the clear
    // values without being written until a triangle lands in the tile (the tile kernel then
    // fills them, in the parallel render pass, right before the tile's triangles); tiles no
    // triangle touches are never written, and resolve reads the clear values for them.
    void clear(bool color, bool depth, const float rgba[4], float depthValue);
    // The frame as a linear image, and its depth (row-major, row 0 at the top), converted tile
    // by tile in parallel.
    Image resolve(tbb::task_arena& arena) const;
    std::vector<float> resolveDepth(tbb::task_arena& arena) const;

  private:
    template <class F> void forEachStamp(tbb::task_arena& arena, LazyPlane plane, F&& f) const;
    void releasePending(); // drops the pending triangles, their bins and states
    bool lazy(size_t tile, LazyPlane plane) const { return (lazy_[tile] & plane) != 0; }

    int width_ = 0, height_ = 0, tilesX_ = 0, tilesY_ = 0;
    // Default-initialized: resizing writes nothing (a new frame's tiles hold their clear values
    // lazily, so no stamp is read before it is written).
    std::vector<StampData, Uninitialized<StampData>> stamps_; // tile-major, then stamp rows
    // The pending triangles: the setup parts, and per tile the addresses of its triangles in
    // them, in submission order. Rendered parts wait in spare_ for reuse.
    std::vector<TriList> parts_, spare_;
    size_t pending_ = 0, spareRecords_ = 0; // triangles in parts_, capacity in spare_
    std::vector<std::vector<const TriSetup*>> bins_;
    std::vector<DrawStateK> states_;
    std::deque<std::vector<LightK>> lights_; // stable storage behind states_[i].shade.lights
    std::vector<uint8_t> lazy_; // per tile: LazyPlane bits of planes that hold the clear values
    float clearRgba_[4] = {0, 0, 0, 0}, clearDepth_ = 0;
};

} // namespace gz
