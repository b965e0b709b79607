// Loading the seed's triangle format: parseTris on an in-memory file of 200k triangles written
// the way gz_mesh_gen writes them (%.7g), in parallel chunks (the default) and as one chunk
// (one thread), in bytes/s.
#include "io/tris.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <string>

namespace {

const std::string& sampleFile() {
    static const std::string text = [] {
        constexpr int kTriangles = 200000;
        std::mt19937 rng(3);
        std::uniform_real_distribution<float> u(-1.f, 1.f);
        std::string out = std::to_string(kTriangles) + "\n";
        char line[256];
        for (int v = 0; v < 3 * kTriangles; ++v) {
            const float x = u(rng), y = u(rng), z = u(rng), l = std::sqrt(x * x + y * y + z * z);
            std::snprintf(line, sizeof line, "%.7g %.7g %.7g %.7g %.7g %.7g 0.8 0.75 0.7 1\n", x, y,
                          z, x / l, y / l, z / l);
            out += line;
        }
        return out;
    }();
    return text;
}

void parse(benchmark::State& state) {
    const std::string& text = sampleFile();
    gz::TrisParse how;
    how.chunkBytes = state.range(0) == 0 ? SIZE_MAX : size_t(state.range(0));
    for (auto _ : state) {
        gz::Mesh mesh = gz::parseTris(text, "bench.tris", how);
        benchmark::DoNotOptimize(mesh.x.data());
    }
    state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(text.size()));
}

} // namespace

// Arg: chunk bytes (0: the whole file as one chunk, one thread).
BENCHMARK(parse)
    ->ArgName("chunk")
    ->Arg(0)
    ->Arg(1 << 20)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
