// The shading kernel alone, on L1-resident fragments: scalar twin vs wide lanes, by light count,
// for the AVX2 (8 lanes) and AVX-512 (16 lanes) levels.
#include <gz/shade.h>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <vector>

namespace {

// Random fragments: every lane's normal independent (the worst case: no step can skip a light).
// Sphere fragments: the front of a unit sphere 5 units away, in scan order, so neighbouring
// lanes have neighbouring normals as in a rendered stamp.
// s = 3 takes the multiply path of x^s (a whole exponent), s = 2.5 the exp2(s log2 x) one.
// The ISA level's scalar twin and its wide lanes (8 under avx2, 16 under avx512), timed in
// turns within every iteration, so both see the same speed of this machine (whose cores change
// speed by about 30% from one second to the next): counters "scalar" and "wide" in fragments/s,
// and their ratio.
void shade(benchmark::State& state, gz::Isa isa, gz::Projection projection, bool sphere, float s) {
    if (!gz::isaSupported(isa)) {
        state.SkipWithError("this CPU does not run the ISA level");
        return;
    }
    const int lights = int(state.range(0));
    constexpr size_t n = 1024; // 1024 fragments * 12 arrays * 4 B = 48 KiB: L1/L2 resident
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-1.f, 1.f), c(0.f, 1.f);
    std::vector<float> in[9], out[3];
    for (auto& v : in) v.resize(n);
    for (auto& v : out) v.resize(n);
    for (size_t i = 0; i < n; ++i) {
        if (sphere) { // a 32x32 grid over the disc's bounding square, inside points only
            const float x = (float(i % 32) + 0.5f) / 16 - 1, y = (float(i / 32) + 0.5f) / 16 - 1;
            const float z = std::sqrt(std::max(0.f, 1 - x * x - y * y));
            in[0][i] = x, in[1][i] = y, in[2][i] = z;
            in[6][i] = x, in[7][i] = y, in[8][i] = z - 5.f;
        } else {
            for (int k = 0; k < 3; ++k) in[k][i] = u(rng);
            in[6][i] = u(rng), in[7][i] = u(rng), in[8][i] = -5.f + u(rng);
        }
        for (int k = 3; k < 6; ++k) in[k][i] = c(rng);
    }
    std::vector<gz::Light> ls;
    for (int i = 0; i < lights; ++i)
        ls.push_back({{std::cos(float(i)), -1.f, std::sin(float(i))}, {0.9f, 0.8f, 0.7f}});
    const gz::FragmentsIn fin{in[0].data(), in[1].data(), in[2].data(), in[3].data(), in[4].data(),
                              in[5].data(), in[6].data(), in[7].data(), in[8].data(), n};
    const gz::ColorsOut fout{out[0].data(), out[1].data(), out[2].data()};
    using Clock = std::chrono::steady_clock;
    double seconds[2] = {0, 0}; // scalar, wide
    constexpr int kCalls = 4;   // per backend and iteration
    for (auto _ : state) {
        for (int b = 0; b < 2; ++b) {
            const gz::Backend backend = b == 0 ? gz::Backend::Scalar : gz::Backend::Simd;
            const auto start = Clock::now();
            for (int call = 0; call < kCalls; ++call) {
                gz::shadeFragments(fin, ls, {0.1f, 0.3f, 0.6f, s}, projection, fout, backend, isa);
                benchmark::DoNotOptimize(out[0].data());
                benchmark::ClobberMemory();
            }
            seconds[b] += std::chrono::duration<double>(Clock::now() - start).count();
        }
    }
    const double fragments = double(n) * kCalls * double(state.iterations());
    state.counters["scalar"] = fragments / seconds[0];
    state.counters["wide"] = fragments / seconds[1];
    state.counters["ratio"] = seconds[0] / seconds[1];
}

} // namespace

// clang-format off
// shade/<isa>_<fragments>[_exp2]/<lights>
BENCHMARK_CAPTURE(shade, avx2_persp, gz::Isa::Avx2, gz::Projection::Perspective, false, 3.f)->Arg(1)->Arg(3)->Arg(8);
BENCHMARK_CAPTURE(shade, avx2_ortho, gz::Isa::Avx2, gz::Projection::Orthographic, false, 3.f)->Arg(3);
BENCHMARK_CAPTURE(shade, avx2_sphere, gz::Isa::Avx2, gz::Projection::Perspective, true, 3.f)->Arg(1)->Arg(3)->Arg(8);
BENCHMARK_CAPTURE(shade, avx2_persp_exp2, gz::Isa::Avx2, gz::Projection::Perspective, false, 2.5f)->Arg(1)->Arg(3)->Arg(8);
BENCHMARK_CAPTURE(shade, avx2_sphere_exp2, gz::Isa::Avx2, gz::Projection::Perspective, true, 2.5f)->Arg(3);
BENCHMARK_CAPTURE(shade, avx512_persp, gz::Isa::Avx512, gz::Projection::Perspective, false, 3.f)->Arg(1)->Arg(3)->Arg(8);
BENCHMARK_CAPTURE(shade, avx512_ortho, gz::Isa::Avx512, gz::Projection::Orthographic, false, 3.f)->Arg(3);
BENCHMARK_CAPTURE(shade, avx512_sphere, gz::Isa::Avx512, gz::Projection::Perspective, true, 3.f)->Arg(1)->Arg(3)->Arg(8);
BENCHMARK_CAPTURE(shade, avx512_persp_exp2, gz::Isa::Avx512, gz::Projection::Perspective, false, 2.5f)->Arg(1)->Arg(3)->Arg(8);
BENCHMARK_CAPTURE(shade, avx512_sphere_exp2, gz::Isa::Avx512, gz::Projection::Perspective, true, 2.5f)->Arg(3);
// clang-format on
