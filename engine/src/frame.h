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

#include <gz/image.h>

#include <deque>
#include <vector>

#include <tbb/task_arena.h>

namespace gz {

class Frame {
  public:
    void resize(int width, int height);
    int width() const { return width_; }
    int height() const { return height_; }
    bool empty() const { return width_ == 0; }

    // Registers a draw state (its lights are copied) for the triangles about to be added.
    uint32_t addState(const DrawStateK& state, const std::vector<LightK>& lights);
    std::vector<TriSetup>& pending() { return tris_; }
    // Bins the pending triangles from `first` on.
    void bin(size_t first);
    // Renders every pending triangle; returns the fragments written.
    uint64_t render(const Kernels& kernels, tbb::task_arena& arena);

    // Fills the chosen planes (call after render()). The fill is deferred to the next render,
    // which does it tile by tile in parallel, right before the tile's triangles.
    void clear(bool color, bool depth, const float rgba[4], float depthValue);
    Image resolve();
    std::vector<float> resolveDepth();

  private:
    struct PendingClear {
        bool color = false, depth = false;
        float rgba[4] = {0, 0, 0, 0};
        float depth_ = 0;
    };
    void clearTile(size_t tile);
    void applyPendingClear(); // at once, on this thread (for resolving without a render)

    StampData& stampAt(int x, int y, int& lane);
    const StampData& stampAt(int x, int y, int& lane) const;

    int width_ = 0, height_ = 0, tilesX_ = 0, tilesY_ = 0;
    std::vector<StampData> stamps_;           // tile-major, then stamp rows
    std::vector<std::vector<uint32_t>> bins_; // per tile: indices into tris_
    std::vector<TriSetup> tris_;
    std::vector<DrawStateK> states_;
    std::deque<std::vector<LightK>> lights_; // stable storage behind states_[i].shade.lights
    PendingClear pendingClear_;
};

} // namespace gz
