// Whole frames of the bench scenes (bench/scenes/*.scene) through the scene runner, with no
// image I/O: this binary does not link OpenImageIO, so it also runs under
// `valgrind --tool=callgrind` (bench/README.md), whose instruction counts do not move with the
// machine's load the way times do.
#include <gz/gz.h>
#include <gz/shade.h>

#include "io/tris.h"
#include "script/script.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

namespace {

// The scene's report after one run of its script (1 + repeat renderings) on `o`.
gz::script::SaveReport render(const gz::script::Script& script, const gz::Options& o, int repeat) {
    gz::script::Host host;
    host.loadMesh = [](const std::string& path, const glm::vec4&) { return gz::loadTris(path); };
    host.save = [](const gz::Image&, const std::string&) {};
    gz::script::SaveReport report;
    host.onSave = [&](const gz::script::SaveReport& r) { report = r; };
    gz::script::RunOptions options;
    options.repeat = repeat;
    gz::Gz gz(o); // a script starts from a new context (its addLight calls add up)
    gz::script::run(script, gz, options, host);
    return report;
}

gz::script::Script loadScene(const char* scene) {
    return gz::script::load(std::string(GZ_BENCH_SCENES) + "/" + scene + ".scene");
}

// One script run renders the scene's frame 1 + repeat times; the reported time is the median
// rendering (the runner's own figure, as `gzrender --stats` prints it), so mesh loading stays
// out of it.
void frame(benchmark::State& state, const char* scene, gz::Backend backend) {
    const gz::script::Script script = loadScene(scene);
    gz::Options o;
    o.backend = backend;
    o.threads = int(state.range(0));
    gz::script::SaveReport report;
    for (auto _ : state) {
        report = render(script, o, 4);
        state.SetIterationTime(report.msMedian / 1e3);
    }
    state.counters["fragments"] = double(report.fragments);
    state.counters["lit"] = double(report.lit);
}

// Whole frames, the simd backend against its scalar twin (one thread, at the ISA level `isa`),
// the two rendered in turns in every iteration: counters "simd_ms" and "scalar_ms" (each one's
// median rendering, averaged over the iterations) and "ratio".
void simdVsScalar(benchmark::State& state, const char* scene, gz::Isa isa) {
    if (!gz::isaSupported(isa)) {
        state.SkipWithError("this CPU does not run the ISA level");
        return;
    }
    const gz::script::Script script = loadScene(scene);
    double ms[2] = {0, 0}; // scalar, simd
    for (auto _ : state)
        for (int b = 0; b < 2; ++b) {
            gz::Options o;
            o.backend = b == 0 ? gz::Backend::Scalar : gz::Backend::Simd;
            o.isa = isa;
            o.threads = 1;
            ms[b] += render(script, o, 2).msMedian;
        }
    const double n = double(state.iterations());
    state.counters["scalar_ms"] = ms[0] / n;
    state.counters["simd_ms"] = ms[1] / n;
    state.counters["ratio"] = ms[0] / ms[1];
}

// A Phong frame against its lighting alone: the frame (one thread, simd, at the level `isa`) and
// gz::shadeFragments on as many fragments as the frame lit (its `lit`: each visible pixel once),
// with the scene's lights and material (read from its script), timed in
// turns. The fragments for shadeFragments are the front of a sphere, 1024 at a time (L1-resident,
// neighbouring lanes with neighbouring normals, as in shade_bench.cpp): the kernel at its own
// speed, which is what the frame's lighting would cost if nothing else did. Counters "frame_ms",
// "shade_ms" and "ratio" (frame / shade).
void phongFrameVsShade(benchmark::State& state, const char* scene, gz::Isa isa) {
    if (!gz::isaSupported(isa)) {
        state.SkipWithError("this CPU does not run the ISA level");
        return;
    }
    const gz::script::Script script = loadScene(scene);
    constexpr size_t n = 1024;
    std::vector<float> in[9], out[3];
    for (auto& v : in) v.resize(n);
    for (auto& v : out) v.resize(n);
    for (size_t i = 0; i < n; ++i) { // a 32x32 grid over the disc's bounding square
        const float x = (float(i % 32) + 0.5f) / 16 - 1, y = (float(i / 32) + 0.5f) / 16 - 1;
        const float z = std::sqrt(std::max(0.f, 1 - x * x - y * y));
        in[0][i] = x, in[1][i] = y, in[2][i] = z;
        in[3][i] = 1.f, in[4][i] = 1.f, in[5][i] = 1.f;
        in[6][i] = x, in[7][i] = y, in[8][i] = z - 2.3f;
    }
    // The scene's lights and material, as its script sets them (addLight dx dy dz r g b;
    // material kA kD kS s).
    std::vector<gz::Light> lights;
    gz::Material material{};
    for (const gz::script::Command& c : script.commands) {
        const float* a = c.args;
        if (c.op == gz::script::Op::AddLight)
            lights.push_back({{a[0], a[1], a[2]}, {a[3], a[4], a[5]}});
        else if (c.op == gz::script::Op::Material)
            material = {a[0], a[1], a[2], a[3]};
    }
    const gz::FragmentsIn fin{in[0].data(), in[1].data(), in[2].data(), in[3].data(), in[4].data(),
                              in[5].data(), in[6].data(), in[7].data(), in[8].data(), n};
    const gz::ColorsOut fout{out[0].data(), out[1].data(), out[2].data()};
    gz::Options o;
    o.isa = isa;
    o.threads = 1;
    double frameMs = 0, shadeMs = 0;
    uint64_t lit = 0;
    using Clock = std::chrono::steady_clock;
    for (auto _ : state) {
        const gz::script::SaveReport report = render(script, o, 4);
        frameMs += report.msMedian;
        lit = report.lit;
        // The same count, in calls of n; the median of five such runs.
        std::array<double, 5> runs{};
        for (double& run : runs) {
            const auto start = Clock::now();
            for (uint64_t done = 0; done < lit; done += n) {
                gz::shadeFragments(fin, lights, material, gz::Projection::Perspective, fout,
                                   gz::Backend::Simd, isa);
                benchmark::DoNotOptimize(out[0].data());
                benchmark::ClobberMemory();
            }
            run = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
        }
        std::nth_element(runs.begin(), runs.begin() + 2, runs.end());
        shadeMs += runs[2];
    }
    state.counters["frame_ms"] = frameMs / double(state.iterations());
    state.counters["shade_ms"] = shadeMs / double(state.iterations());
    state.counters["lit"] = double(lit);
    state.counters["ratio"] = frameMs / shadeMs;
}

} // namespace

// clang-format off
BENCHMARK_CAPTURE(frame, sphere_8k, "sphere_8k", gz::Backend::Simd)->Arg(1)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(frame, sphere_500k, "sphere_500k", gz::Backend::Simd)->Arg(1)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(frame, teapot_gouraud, "teapot_gouraud", gz::Backend::Simd)->Arg(1)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(frame, teapot_phong, "teapot_phong", gz::Backend::Simd)->Arg(1)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(frame, overdraw_4x, "overdraw_4x", gz::Backend::Simd)->Arg(1)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(simdVsScalar, avx512_sphere_8k, "sphere_8k", gz::Isa::Avx512)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(simdVsScalar, avx512_sphere_500k, "sphere_500k", gz::Isa::Avx512)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(simdVsScalar, avx512_teapot_gouraud, "teapot_gouraud", gz::Isa::Avx512)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(simdVsScalar, avx512_teapot_phong, "teapot_phong", gz::Isa::Avx512)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(simdVsScalar, avx512_overdraw_4x, "overdraw_4x", gz::Isa::Avx512)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(simdVsScalar, avx2_sphere_8k, "sphere_8k", gz::Isa::Avx2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(simdVsScalar, avx2_sphere_500k, "sphere_500k", gz::Isa::Avx2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(simdVsScalar, avx2_teapot_gouraud, "teapot_gouraud", gz::Isa::Avx2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(simdVsScalar, avx2_teapot_phong, "teapot_phong", gz::Isa::Avx2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(simdVsScalar, avx2_overdraw_4x, "overdraw_4x", gz::Isa::Avx2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(phongFrameVsShade, avx512_sphere_8k, "sphere_8k", gz::Isa::Avx512)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(phongFrameVsShade, avx512_teapot_phong, "teapot_phong", gz::Isa::Avx512)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(phongFrameVsShade, avx2_sphere_8k, "sphere_8k", gz::Isa::Avx2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(phongFrameVsShade, avx2_teapot_phong, "teapot_phong", gz::Isa::Avx2)->Unit(benchmark::kMillisecond);
// clang-format on
