// draw.h — the draw driver: runs one draw's stages, vertex stage -> setup -> binning.
//
// Consumes: a mesh in object space, its transforms, and the draw's state and lights (the
// facade's, turned into the kernels' terms). Produces: the draw's set-up triangles (or points),
// binned in submission order and pending in the Bins until the frame renders them. Blocks of
// vertices and of triangles run in parallel on the arena; their results are appended in order,
// so nothing depends on the thread count.
#pragma once

#include "pipeline/bin.h"
#include "pipeline/kernels.h"
#include "pipeline/soa.h"

#include <gz/mesh.h>

#include <functional>
#include <vector>

#include <tbb/task_arena.h>

namespace gz {

struct DrawJob {
    const Mesh* mesh;
    float mvp[16], mv[16], nrm[9]; // column-major; nrm = inverse transpose of mat3(mv)
    DrawStateK state;              // state.shade.lights is set from `lights`
    std::vector<LightK> lights;    // eye space
    bool lightVertices;            // Gouraud lighting in the vertex stage (and for points)
};

class DrawDriver {
  public:
    DrawDriver(const Kernels& kernels, tbb::task_arena& arena, int threads);

    // Runs the job's stages into `bins` for a frame of width x height. A bounded number of
    // triangles is pending at a time: whenever 2^17 (limits::kMaxPendingTriangles) are, after
    // a block of that many of the draw, `flush` renders them.
    void draw(const DrawJob& job, int width, int height, Bins& bins,
              const std::function<void()>& flush);

  private:
    void vertexRange(const VertexJob& job, size_t n, SoaPlanes<kVertexIn>& tail) const;
    void runVertexStage(const VertexJob& job, size_t n);
    void runSetup(Primitive primitive, const float* const* vo, const uint32_t* indices,
                  const VertexJob* unindexed, size_t first, size_t count, const SetupTarget& target,
                  Bins& bins);

    const Kernels& kernels_;
    tbb::task_arena& arena_;
    // Buffers kept between draws: the vertex stage's output for an indexed mesh, setup blocks,
    // and per thread of the arena a block of an unindexed mesh's vertex stage output and the
    // zero-padded copy of a last partial vector (kMaxLanes) of input.
    SoaPlanes<kVertexOut> vout_;
    std::vector<TriList> setupParts_;
    std::vector<Bins::PartBins> setupBins_;
    struct ThreadBuffers {
        SoaPlanes<kVertexOut> vout;
        SoaPlanes<kVertexIn> tail;
    };
    std::vector<ThreadBuffers> perThread_;
    // The calling thread's slot in the arena. Safe while a task using it makes no TBB call of
    // its own (the vertex stage, setup and binning make none), so no other task can run on the
    // thread in the middle of it.
    ThreadBuffers& thisThread();
};

} // namespace gz
