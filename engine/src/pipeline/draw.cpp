#include "pipeline/draw.h"

#include "pipeline/setup.h"
#include "simd/cpu.h"

#include <algorithm>

#include <tbb/parallel_for.h>

namespace gz {

DrawDriver::DrawDriver(const Kernels& kernels, tbb::task_arena& arena, int threads)
    : kernels_(kernels), arena_(arena), perThread_(size_t(threads)) {}

DrawDriver::ThreadBuffers& DrawDriver::thisThread() {
    return perThread_[size_t(tbb::this_task_arena::current_thread_index())];
}

void DrawDriver::draw(const DrawJob& d, int width, int height, Bins& bins,
                      const std::function<void()>& flush) {
    const Mesh& mesh = *d.mesh;
    const size_t n = mesh.vertexCount();
    const bool points = mesh.primitive == Primitive::Points;
    const size_t primitives = points ? mesh.pointCount() : mesh.triangleCount();
    if (primitives == 0) return;
    DrawStateK ds = d.state;
    ds.shade.lights = d.lights.data();
    ds.shade.lightCount = int(d.lights.size());

    // Vertex stage: reads the mesh's arrays in place (unaligned), writes padded aligned SoA.
    VertexJob job{};
    const auto planes = mesh.attributes();
    for (int p = 0; p < kVertexIn; ++p) job.in[p] = planes[size_t(p)]->data();
    std::copy(std::begin(d.mvp), std::end(d.mvp), job.mvp);
    std::copy(std::begin(d.mv), std::end(d.mv), job.mv);
    std::copy(std::begin(d.nrm), std::end(d.nrm), job.nrm);
    job.gouraud = d.lightVertices ? &ds.shade : nullptr;
    job.perspective = ds.perspective;

    // An indexed mesh runs its vertex stage once, whole (a shared vertex is transformed and lit
    // once); consecutive triples run it per setup block, right before the block's setup reads
    // it from the core's cache, so memory stays near the mesh's own size however big it is.
    const uint32_t* indices = mesh.indices.empty() ? nullptr : mesh.indices.data();
    const float* vo[kVertexOut] = {};
    if (indices) {
        vout_.resize(n);
        for (int p = 0; p < kVertexOut; ++p) job.out[p] = vout_.plane(p), vo[p] = vout_.plane(p);
        runVertexStage(job, n);
    }
    SetupTarget target{width, height, bins.addState(ds, d.lights),
                       varyingsFor(ds.mode, ds.perspective)};
    for (size_t first = 0; first < primitives; first += limits::kMaxPendingTriangles) {
        const size_t count = std::min<size_t>(limits::kMaxPendingTriangles, primitives - first);
        runSetup(mesh.primitive, vo, indices, indices ? nullptr : &job, first, count, target, bins);
        if (bins.pending() >= size_t(limits::kMaxPendingTriangles)) {
            flush();
            target.state = bins.addState(ds, d.lights);
        }
    }
}

// The vertex stage over the job's n vertices on the calling thread (outputs padded to whole
// vectors of the widest lanes): whole vectors straight from the mesh, a last partial one
// through a zero-padded copy, so the kernel never runs a tail.
void DrawDriver::vertexRange(const VertexJob& job, size_t n, SoaPlanes<kVertexIn>& tail) const {
    simd::FlushDenormals ftz;
    constexpr size_t kLanes = limits::kMaxLanes;
    const size_t whole = n / kLanes * kLanes;
    if (whole > 0) {
        VertexJob j = job;
        j.count = whole;
        kernels_.vertexStage(j);
    }
    if (whole < n) {
        tail.resize(kLanes);
        VertexJob j = job;
        for (int p = 0; p < kVertexIn; ++p) {
            std::copy(job.in[p] + whole, job.in[p] + n, tail.plane(p));
            std::fill(tail.plane(p) + (n - whole), tail.plane(p) + kLanes, 0.f);
            j.in[p] = tail.plane(p);
        }
        for (int p = 0; p < kVertexOut; ++p) j.out[p] += whole;
        j.count = kLanes;
        kernels_.vertexStage(j);
    }
}

// Blocks of vertices in parallel.
void DrawDriver::runVertexStage(const VertexJob& job, size_t n) {
    constexpr size_t kBlock = 4096;
    const size_t blocks = (n + kBlock - 1) / kBlock;
    arena_.execute([&] {
        tbb::parallel_for(size_t(0), blocks, [&](size_t b) {
            VertexJob j = job;
            for (int p = 0; p < kVertexIn; ++p) j.in[p] += b * kBlock;
            for (int p = 0; p < kVertexOut; ++p) j.out[p] += b * kBlock;
            vertexRange(j, std::min(kBlock, n - b * kBlock), thisThread().tail);
        });
    });
}

// Primitives [first, first + count) set up in parallel blocks, appended and binned in order.
// Indexed: from the vertex stage's output `vo`. Unindexed: each block runs the vertex stage of
// `unindexed` on its own vertices first, into its thread's buffer.
void DrawDriver::runSetup(Primitive primitive, const float* const* vo, const uint32_t* indices,
                          const VertexJob* unindexed, size_t first, size_t count,
                          const SetupTarget& target, Bins& bins) {
    const size_t corners = primitive == Primitive::Points ? 1 : 3; // vertices per primitive
    const auto setup = [&](const float* const* planes, const uint32_t* idx, size_t begin, size_t n,
                           TriList& out) {
        if (primitive == Primitive::Points)
            setupPoints(planes, idx, begin, n, target, out);
        else
            setupTriangles(kernels_, planes, idx, begin, n, target, out);
    };
    constexpr size_t kBlock = 2048;
    const size_t blocks = (count + kBlock - 1) / kBlock;
    if (setupParts_.size() < blocks) setupParts_.resize(blocks), setupBins_.resize(blocks);
    arena_.execute([&] {
        tbb::parallel_for(size_t(0), blocks, [&](size_t b) {
            const size_t begin = first + b * kBlock;
            const size_t triangles = std::min(kBlock, first + count - begin);
            setupParts_[b].clear(target.varyings, triangles);
            if (unindexed) {
                ThreadBuffers& buffers = thisThread();
                VertexJob j = *unindexed;
                for (int p = 0; p < kVertexIn; ++p) j.in[p] += corners * begin;
                buffers.vout.resize(corners * triangles);
                const float* blockOut[kVertexOut];
                for (int p = 0; p < kVertexOut; ++p)
                    j.out[p] = buffers.vout.plane(p), blockOut[p] = buffers.vout.plane(p);
                vertexRange(j, corners * triangles, buffers.tail);
                setup(blockOut, nullptr, 0, triangles, setupParts_[b]);
            } else {
                setup(vo, indices, begin, triangles, setupParts_[b]);
            }
            bins.binPart(setupParts_[b], setupBins_[b]);
        });
    });
    bins.append(setupParts_.data(), setupBins_.data(), blocks, arena_);
}

} // namespace gz
