// Whole frames of the bench scenes (bench/scenes/*.scene) through the scene runner, with no
// image I/O: this binary does not link OpenImageIO, so it also runs under
// `valgrind --tool=callgrind` (bench/README.md), whose instruction counts do not move with the
// machine's load the way times do.
#include <gz/gz.h>

#include "script/script.h"
#include "io/tris.h"

#include <benchmark/benchmark.h>

#include <string>

namespace {

// One script run renders the scene's frame 1 + repeat times; the reported time is the median
// rendering (the runner's own figure, as `gzrender --stats` prints it), so mesh loading stays
// out of it.
void frame(benchmark::State& state, const char* scene, gz::Backend backend) {
    const gz::script::Script script =
        gz::script::load(std::string(GZ_BENCH_SCENES) + "/" + scene + ".scene");
    gz::Options o;
    o.backend = backend;
    o.threads = int(state.range(0));
    gz::script::Host host;
    host.loadMesh = [](const std::string& path, const glm::vec4&) { return gz::loadTris(path); };
    host.save = [](const gz::Image&, const std::string&) {};
    gz::script::SaveReport report;
    host.onSave = [&](const gz::script::SaveReport& r) { report = r; };
    gz::script::RunOptions options;
    options.repeat = 4;
    for (auto _ : state) {
        gz::Gz gz(o); // a script starts from a new context (its addLight calls add up)
        gz::script::run(script, gz, options, host);
        state.SetIterationTime(report.msMedian / 1e3);
    }
    state.counters["fragments"] = double(report.fragments);
    state.counters["lit"] = double(report.lit);
}

} // namespace

// clang-format off
BENCHMARK_CAPTURE(frame, sphere_8k, "sphere_8k", gz::Backend::Simd)->Arg(1)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(frame, sphere_500k, "sphere_500k", gz::Backend::Simd)->Arg(1)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(frame, teapot_gouraud, "teapot_gouraud", gz::Backend::Simd)->Arg(1)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(frame, teapot_phong, "teapot_phong", gz::Backend::Simd)->Arg(1)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(frame, overdraw_4x, "overdraw_4x", gz::Backend::Simd)->Arg(1)->UseManualTime()->Unit(benchmark::kMillisecond);
// clang-format on
