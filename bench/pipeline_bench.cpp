// The vertex stage alone, and setup + raster by triangle size, scalar twin vs wide lanes; the
// frame read back as an image.
#include <gz/gz.h>

#include "pipeline/kernels.h"
#include "pipeline/soa.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

namespace {

// The vertex stage on 64k vertices (object space -> clip, eye normals, optional Gouraud light).
void vertexStage(benchmark::State& state, gz::Backend backend, bool gouraud) {
    constexpr size_t n = 1 << 16;
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(-1.f, 1.f);
    gz::SoaPlanes<gz::kVertexIn> in;
    gz::SoaPlanes<gz::kVertexOut> out;
    in.resize(n);
    out.resize(n);
    gz::VertexJob job{};
    for (int p = 0; p < gz::kVertexIn; ++p) {
        for (size_t i = 0; i < n; ++i) in.plane(p)[i] = u(rng);
        job.in[p] = in.plane(p);
    }
    for (int p = 0; p < gz::kVertexOut; ++p) job.out[p] = out.plane(p);
    job.count = in.padded();
    for (int i = 0; i < 16; ++i) job.mvp[i] = job.mv[i] = (i % 5 == 0) ? 1.f : 0.1f * u(rng);
    for (int i = 0; i < 9; ++i) job.nrm[i] = (i % 4 == 0) ? 1.f : 0.1f * u(rng);
    gz::LightK lights[3] = {{0, 1, 0, 0.3f, 0.03f, 0.03f, 0.6f, 0.06f, 0.06f},
                            {1, 0, 0, 0.03f, 0.3f, 0.03f, 0.06f, 0.6f, 0.06f},
                            {0, 0, 1, 0.03f, 0.03f, 0.3f, 0.06f, 0.06f, 0.6f}};
    const gz::ShadeParams sp{lights, 3, 0.1f, 3.f};
    job.gouraud = gouraud ? &sp : nullptr;
    job.perspective = true;
    const gz::Kernels& k = gz::kernelsFor(gz::Isa::Auto, backend);
    for (auto _ : state) {
        k.vertexStage(job);
        benchmark::ClobberMemory();
    }
    state.counters["vertices/s"] =
        benchmark::Counter(double(n) * state.iterations(), benchmark::Counter::kIsRate);
}

// Right triangles of about `area` pixels scattered over a 1920x1080 frame, colors only (no
// lighting): setup, binning and raster dominate. One thread.
void setupRaster(benchmark::State& state, gz::Backend backend) {
    const double area = double(state.range(0));
    const int W = 1920, H = 1080;
    const int count = int(std::clamp(4e6 / area, 16.0, 200000.0));
    const double leg = std::sqrt(2 * area);
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> ux(0, W - leg), uy(0, H - leg);
    gz::Mesh mesh;
    for (int t = 0; t < count; ++t) {
        const double x = leg >= W ? 0 : ux(rng), y = leg >= H ? 0 : uy(rng);
        const double px[3] = {x, x + leg, x}, py[3] = {y, y, y + leg};
        for (int k = 0; k < 3; ++k) // orthographic(0, W, 0, H): object = pixel coordinates
            mesh.addVertex(float(px[k]), float(H - py[k]), 0, 0, 0, 1, 1, 0.5f, 0.25f, 1);
    }
    gz::Options o;
    o.backend = backend;
    o.threads = 1;
    gz::Gz gz(o);
    gz.initFrameSize(W, H);
    gz.orthographic(0, W, 0, H, -1, 1);
    gz.enable(gz::GZ_DEPTH_TEST);
    gz.drawMesh(mesh); // warm-up: the buffers grow to size outside the timed loop
    gz.finish();
    gz.resetStats();
    for (auto _ : state) {
        gz.clear(gz::GZ_DEPTH_BUFFER);
        gz.drawMesh(mesh);
        gz.finish();
    }
    const gz::FrameStats s = gz.stats();
    state.counters["triangles/s"] =
        benchmark::Counter(double(count) * state.iterations(), benchmark::Counter::kIsRate);
    state.counters["fragments/s"] =
        benchmark::Counter(double(s.fragments), benchmark::Counter::kIsRate);
}

// A 1920x1080 frame, every tile drawn (two triangles cover it), read back by toImage() (the
// tiled planes to a linear RGBA image in the frame's format: RGBA8, the default, or RGBA32F)
// and depthImage(): pixels/s, on 1 thread and on all.
void readBack(benchmark::State& state, bool depth, gz::PixelFormat format) {
    const int W = 1920, H = 1080;
    gz::Options o;
    o.threads = int(state.range(0));
    gz::Gz gz(o);
    gz.initFrameSize(W, H, format);
    gz.orthographic(0, W, 0, H, -1, 1);
    gz::Mesh quad;
    const float x[6] = {0, W, W, 0, W, 0}, y[6] = {0, 0, H, 0, H, H};
    for (int k = 0; k < 6; ++k) quad.addVertex(x[k], y[k], 0, 0, 0, 1, x[k] / W, y[k] / H, 0.5f, 1);
    gz.drawMesh(quad);
    gz.finish();
    for (auto _ : state) {
        if (depth)
            benchmark::DoNotOptimize(gz.depthImage());
        else
            benchmark::DoNotOptimize(gz.toImage());
    }
    state.counters["pixels/s"] =
        benchmark::Counter(double(W) * H * double(state.iterations()), benchmark::Counter::kIsRate);
}

} // namespace

// clang-format off
BENCHMARK_CAPTURE(readBack, image, false, gz::PixelFormat::Rgba8)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(readBack, image_rgba32f, false, gz::PixelFormat::Rgba32F)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(readBack, depth, true, gz::PixelFormat::Rgba8)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);
// clang-format on
BENCHMARK_CAPTURE(vertexStage, scalar, gz::Backend::Scalar, false);
BENCHMARK_CAPTURE(vertexStage, simd, gz::Backend::Simd, false);
BENCHMARK_CAPTURE(vertexStage, scalar_gouraud3, gz::Backend::Scalar, true);
BENCHMARK_CAPTURE(vertexStage, simd_gouraud3, gz::Backend::Simd, true);
BENCHMARK_CAPTURE(setupRaster, scalar, gz::Backend::Scalar)->Arg(1)->Arg(16)->Arg(256)->Arg(65000);
BENCHMARK_CAPTURE(setupRaster, simd, gz::Backend::Simd)->Arg(1)->Arg(16)->Arg(256)->Arg(65000);
