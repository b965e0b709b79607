// math_test.cpp — the kernels' bounded-error math (shade.inl) against double precision, to the
// bounds their comments state, at every ISA level this CPU runs: through the probes of
// math_probe.h, shade.inl built once more per level with that level's flags (FMA under AVX2,
// AVX-512's 14-bit estimates), tested on one lane: the wide lanes compute the same bits
// (kernel_test.cpp checks that at every ISA). shade.inl is also built here at the baseline,
// inside its own namespace (gz::mathtest), for ShadeParams and the lane permutations.
#define GZ_ISA mathtest
#define GZ_ISA_FMA 0
#include "math_probe.h"
#include "pipeline/kernels.h"
#include "simd/cpu.h"
#include "simd/lanes.h"

namespace gz::mathtest {
#include "pipeline/shade.inl"
} // namespace gz::mathtest

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <limits>
#include <ostream>
#include <random>
#include <string>
#include <vector>

namespace gz::mathprobe {
inline void PrintTo(const Probe& p, std::ostream* os) { *os << p.name; }
} // namespace gz::mathprobe

namespace gz::mathtest {
namespace {

// Floats spread over [lo, hi]: every 2^k-th float, so each binade is sampled evenly.
std::vector<float> sweep(float lo, float hi, uint32_t step) {
    std::vector<float> v;
    for (uint32_t b = std::bit_cast<uint32_t>(lo); b <= std::bit_cast<uint32_t>(hi); b += step)
        v.push_back(std::bit_cast<float>(b));
    return v;
}

// The bounds tests run at every ISA level this CPU runs, through the probes (math_probe.h).
class KernelMathAtIsa : public testing::TestWithParam<mathprobe::Probe> {};

// The largest error seen over a sweep, printed so the margins to the stated bounds show.
TEST_P(KernelMathAtIsa, Log2WithinItsBound) {
    const mathprobe::Probe& p = GetParam();
    // Series truncation (4.4e-8) and t's error (the reciprocal's 2^-22 relative, times
    // |t p| < 0.5): 2e-7 absolute; plus the rounding of the result and of the exponent sum.
    double worst = 0;
    for (const float x : sweep(std::numeric_limits<float>::min(), 1e30f, 997)) {
        const double want = std::log2(double(x)), got = p.log2Positive(x);
        const double err = std::abs(got - want) - 0x1p-23 * std::abs(want);
        ASSERT_LE(err, 2e-7) << "x = " << x;
        worst = std::max(worst, err);
    }
    std::printf("%s log2: worst error %.3g (bound 2e-7 + 2^-23 |log2 x|)\n", p.name, worst);
}

TEST_P(KernelMathAtIsa, Exp2WithinItsBound) {
    const mathprobe::Probe& p = GetParam();
    // The series' 1e-8 relative, plus the rounding of its terms and of the product.
    double worst = 0;
    for (int i = 0; i <= 1 << 20; ++i) {
        const float y = -126.f * float(i) / float(1 << 20);
        const double want = std::exp2(double(y)), got = p.exp2NonPositive(y);
        ASSERT_LE(std::abs(got - want), 2e-7 * want) << "y = " << y;
        worst = std::max(worst, std::abs(got - want) / want);
    }
    std::printf("%s exp2: worst relative error %.3g (bound 2e-7)\n", p.name, worst);
}

TEST_P(KernelMathAtIsa, PowWithinItsBound) {
    const mathprobe::Probe& p = GetParam();
    // x^s = 2^(s log2 x): exp2's 2e-7 relative (3e-7 allowed), plus ln2 times the absolute error of
    // y = s log2 x (s times log2's, and y's own rounding to float): 3e-7 + ln2 (2e-7 s + 2^-22
    // |y|). Results below FLT_MIN clamp to it.
    for (const float s : {0.5f, 1.f, 3.f, 12.f, 50.f, 128.f, 1000.f}) {
        double worst = 0;
        for (const float x : sweep(1e-30f, 1.f, 4099)) {
            const double want = std::pow(double(x), double(s));
            const double got = p.powNonNegative(x, s, 0.f);
            if (want < double(std::numeric_limits<float>::min())) {
                ASSERT_LE(got, double(std::numeric_limits<float>::min()) * (1 + 1e-6));
                continue;
            }
            const double y = std::abs(double(s) * std::log2(double(x)));
            const double bound = 3e-7 + 0.6931472 * (2e-7 * s + 0x1p-22 * y);
            ASSERT_LE(std::abs(got - want), bound * want) << "x = " << x << ", s = " << s;
            worst = std::max(worst, std::abs(got - want) / want / bound);
        }
        std::printf("%s pow s=%g: worst error %.2f of the bound\n", p.name, double(s), worst);
        EXPECT_EQ(p.powNonNegative(0.f, s, 0.f), 0.f);
    }
    EXPECT_EQ(p.powNonNegative(0.f, 0.f, 1.f), 1.f); // 0^0 = 1, as std::pow
    EXPECT_EQ(p.powNonNegative(1.f, 12.f, 0.f), 1.f);
}

// x^n by repeated squaring, for the whole exponents ShadeParams::integerPower takes: relative
// error below (n - 1) 2^-24 and never above 1, from the specular cut 2^(-25/n) up to 1.
TEST_P(KernelMathAtIsa, IntegerPowerWithinItsBound) {
    const mathprobe::Probe& p = GetParam();
    for (const uint32_t n : {1u, 2u, 3u, 5u, 12u, 64u, 127u, 128u, 1000u, 65535u, 65536u}) {
        const float cut = float(std::exp2(-25.0 / double(n)));
        const double bound = double(n - 1) * 0x1p-24 * (1 + double(n) * 0x1p-24);
        double worst = 0;
        for (const float x : sweep(cut, 1.f, n > 1000 ? 7 : 257)) {
            const double want = std::pow(double(x), double(n));
            const float got = p.powInteger(x, n);
            ASSERT_LE(got, 1.f) << "x = " << x << ", n = " << n;
            ASSERT_LE(std::abs(double(got) - want), bound * want) << "x = " << x << ", n = " << n;
            if (n > 1) worst = std::max(worst, std::abs(double(got) - want) / want / bound);
        }
        EXPECT_EQ(p.powInteger(1.f, n), 1.f);
        EXPECT_EQ(p.powInteger(0.3f, 0), 1.f);
        if (n == 1) {
            EXPECT_EQ(p.powInteger(0.3f, n), 0.3f);
        }
        std::printf("%s x^%u: worst error %.2f of the bound\n", p.name, n, worst);
    }
}

// What ShadeParams derives once per draw.
TEST(KernelMath, ShadeParamsDerivedOnce) {
    const LightK positive{0, 1, 0, 0.3f, 0.3f, 0.3f, 0.6f, 0, 0.6f};
    LightK negative = positive;
    negative.ksG = -0.1f;
    const LightK both[2] = {positive, negative};
    LightK bright = positive, edge = positive, nan = positive;
    bright.kdB = 1.f;
    edge.ksR = kUnclampedTermMax;
    nan.kdG = NAN;
    const LightK unclamped[2] = {positive, edge};
    EXPECT_EQ(ShadeParams(both, 1, 0.1f, 3.f).termClamp, TermClamp::None);
    EXPECT_EQ(ShadeParams(unclamped, 2, 0.1f, 3.f).termClamp, TermClamp::None);
    EXPECT_EQ(ShadeParams(&bright, 1, 0.1f, 3.f).termClamp, TermClamp::Upper);
    EXPECT_EQ(ShadeParams(both, 2, 0.1f, 3.f).termClamp, TermClamp::Both);
    EXPECT_EQ(ShadeParams(&nan, 1, 0.1f, 3.f).termClamp, TermClamp::Both);
    LightK infinite = positive;
    infinite.ksR = INFINITY;
    EXPECT_EQ(ShadeParams(&infinite, 1, 0.1f, 3.f).termClamp, TermClamp::Both);
    EXPECT_EQ(ShadeParams(nullptr, 0, 0.1f, 3.f).termClamp, TermClamp::None);
    EXPECT_EQ(ShadeParams(both, 1, 0.1f, 0.f).specularCut, INFINITY); // x^0 = 0^0 = 1
    for (const float s : {0.f, 0.5f, 2.5f, 12.25f, 65537.f, 1e9f, INFINITY, NAN})
        EXPECT_EQ(ShadeParams(both, 1, 0.1f, s).integerPower, 0u) << s;
    for (const uint32_t n : {1u, 3u, 12u, 128u, 65536u})
        EXPECT_EQ(ShadeParams(both, 1, 0.1f, float(n)).integerPower, n);
    for (const float s : {0.5f, 1.f, 12.f, 128.f})
        EXPECT_EQ(ShadeParams(both, 1, 0.1f, s).specularCut, float(std::exp2(-25.0 / s))) << s;
}

// The lighting drops x^s below 2^-25 (ShadeParams::specularCut) and nothing larger. One light
// straight ahead, N = (0,0,1) as given (lightPhong does not normalize), orthographic: N.L = L.z
// and R.V = R.z = L.z exactly, so the red output is min(kS I x^s, 1) with x = L.z.
TEST_P(KernelMathAtIsa, SpecularDropsOnlyNegligibleTerms) {
    const mathprobe::Probe& p = GetParam();
    for (const float s : {0.f, 1.f, 2.5f, 3.f, 12.f, 12.5f, 128.f}) {
        int dropped = 0;
        for (const float x : sweep(1e-6f, 1.f, 8191)) {
            const LightK light{0, std::sqrt(1 - x * x), x, 0, 0, 0, 1, 1, 1};
            const ShadeParams sp(&light, 1, 0.f, s);
            float r = 1, g = 1, b = 1;
            const float n[3] = {0, 0, 1}, v[3] = {0, 0, 1};
            float rgb[3] = {r, g, b};
            p.lightPhong(sp, false, n, v, rgb);
            r = rgb[0];
            const double want = std::pow(double(x), double(s));
            const double y = std::abs(double(s) * std::log2(double(x)));
            const double bound = 3e-7 + 0.6931472 * (2e-7 * s + 0x1p-22 * y);
            if (want >= 0x1p-25) {
                ASSERT_LE(std::abs(r - want), bound * want) << "x = " << x << ", s = " << s;
            } else {
                ASSERT_LE(r, 0x1p-25 * (1 + bound)) << "x = " << x << ", s = " << s;
                dropped += r == 0.f;
            }
        }
        if (s >= 3.f) {
            EXPECT_GT(dropped, 0) << "s = " << s << ": the cut never acted";
        }
    }
}

// TermClamp::None drops the clamps of the lit terms when every kD*I and kS*I is at most
// kUnclampedTermMax, on the grounds that then no term reaches 1. Tested where the terms are
// largest: N.L = 1 for the diffuse term, R.V = 1 for the specular one, with N = L and V = R
// (and neighbours of both) as unnormalized vectors of every magnitude passed through
// normalize3, as the fragment stage does, under flush-to-zero as it runs (normals near 1e-19
// lose their squared components and come out longer than 1); one light, kA = 0, so the red
// output is the one term.
TEST_P(KernelMathAtIsa, UnclampedTermsStayBelowOne) {
    const mathprobe::Probe& p = GetParam();
    ::gz::simd::FlushDenormals ftz;
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(-1.f, 1.f), jitter(-1e-4f, 1e-4f);
    std::uniform_real_distribution<float> exponent(-21.f, 18.f);
    const float k = kUnclampedTermMax;
    float largest[2] = {0, 0};
    for (int i = 0; i < 200000; ++i) {
        float lx = u(rng), ly = u(rng), lz = u(rng);
        p.normalize3(lx, ly, lz);
        if (!(lz * lz + ly * ly + lx * lx > 0.5f)) continue;
        // N along L, scaled by 10^e and jittered: normalize3 sees every magnitude.
        const float scale = std::pow(10.f, exponent(rng));
        float nx = (lx + jitter(rng)) * scale, ny = (ly + jitter(rng)) * scale,
              nz = (lz + jitter(rng)) * scale;
        p.normalize3(nx, ny, nz);
        // V = R = 2(N.L)N - L, jittered and normalized.
        const float ndl = nz * lz + (ny * ly + nx * lx);
        float vx = 2 * ndl * nx - lx + jitter(rng), vy = 2 * ndl * ny - ly + jitter(rng),
              vz = 2 * ndl * nz - lz + jitter(rng);
        p.normalize3(vx, vy, vz);
        for (const float s : {0.f, 1.f, 3.f, 128.f}) {
            for (int term = 0; term < 2; ++term) {
                const LightK light{lx, ly, lz, term == 0 ? k : 0.f, 0, 0, term == 1 ? k : 0.f,
                                   0,  0};
                const ShadeParams sp(&light, 1, 0.f, s);
                ASSERT_EQ(sp.termClamp, TermClamp::None);
                float r = 1, g = 1, b = 1;
                const float n[3] = {nx, ny, nz}, v[3] = {vx, vy, vz};
                float rgb[3] = {r, g, b};
                p.lightPhong(sp, true, n, v, rgb);
                r = rgb[0];
                ASSERT_LT(r, 1.f) << "term " << term << ", s = " << s << ", N = (" << nx << ", "
                                  << ny << ", " << nz << ")";
                largest[term] = std::max(largest[term], r);
            }
        }
    }
    // The sweep reached the terms' largest values, so the test above was a test.
    EXPECT_GT(largest[0], k * (1 - 1e-6f));
    EXPECT_GT(largest[1], k * (1 - 1e-6f));
    std::printf("%s largest diffuse term %.9g, specular %.9g (k = %.9g)\n", p.name, largest[0],
                largest[1], k);
}

// 1/a and 1/sqrt(a) from the hardware's estimate (12-bit under SSE and AVX2, 14-bit under
// AVX-512) and one Newton step: relative error below 2^-22, over every binade of normal floats.
TEST_P(KernelMathAtIsa, ReciprocalsWithinTheirBound) {
    const mathprobe::Probe& p = GetParam();
    double worst[2] = {0, 0};
    for (const float a : sweep(std::numeric_limits<float>::min() * 4, 1e37f, 1021)) {
        const double r = std::abs(double(p.reciprocal(a)) * double(a) - 1);
        const double q = std::abs(double(p.reciprocalSqrt(a)) * std::sqrt(double(a)) - 1);
        ASSERT_LT(r, 0x1p-22) << "1/" << a;
        ASSERT_LT(q, 0x1p-22) << "1/sqrt(" << a << ")";
        worst[0] = std::max(worst[0], r), worst[1] = std::max(worst[1], q);
    }
    std::printf("%s reciprocal: worst %.3g, reciprocal sqrt: worst %.3g (bound 2^-22 = %.3g)\n",
                p.name, worst[0], worst[1], 0x1p-22);
}

// The lanes' horizontal minimum (simd/lanes.h hmin, by halving) is the least lane's value,
// wherever that lane is: random depths-like values, infinities, equal lanes, and signed zeros
// (either zero may come back; they compare equal).
TEST_P(KernelMathAtIsa, HorizontalMinimumIsTheLeastLane) {
    const mathprobe::Probe& p = GetParam();
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> value(-1000.f, 1000.f);
    const auto check = [](float (*hmin)(const float*), int lanes, std::mt19937& r,
                          std::uniform_real_distribution<float>& dist) {
        alignas(64) float v[16];
        for (int trial = 0; trial < 2000; ++trial) {
            for (int j = 0; j < lanes; ++j) v[j] = dist(r);
            if (trial % 5 == 1) v[trial % lanes] = -INFINITY;
            if (trial % 5 == 2)
                for (int j = 0; j < lanes; ++j) v[j] = INFINITY;
            if (trial % 5 == 3) { // the zeros are the least lanes
                for (int j = 0; j < lanes; ++j) v[j] = 1.f + float(j);
                v[trial % lanes] = -0.f, v[(trial + 1) % lanes] = 0.f;
            }
            if (trial % 5 == 4)
                for (int j = 0; j < lanes; ++j) v[j] = float(j % 3);
            const float expected = *std::min_element(v, v + lanes);
            ASSERT_EQ(hmin(v), expected) << "trial " << trial;
        }
        // The least value in each lane in turn.
        for (int at = 0; at < lanes; ++at) {
            for (int j = 0; j < lanes; ++j) v[j] = float(100 + j);
            v[at] = -5.f;
            ASSERT_EQ(hmin(v), -5.f) << "lane " << at;
        }
    };
    ASSERT_GE(p.hminLanes, 4);
    check(p.hmin, p.hminLanes, rng, value);
    if (p.hminTwice) check(p.hminTwice, p.twiceLanes, rng, value);
}

std::vector<mathprobe::Probe> probesThisCpuRuns() {
    std::vector<mathprobe::Probe> v{mathprobe::baselineProbe()};
    if (isaSupported(Isa::Avx2)) v.push_back(mathprobe::avx2Probe());
    if (isaSupported(Isa::Avx512)) v.push_back(mathprobe::avx512Probe());
    return v;
}

INSTANTIATE_TEST_SUITE_P(EveryIsa, KernelMathAtIsa, testing::ValuesIn(probesThisCpuRuns()),
                         [](const testing::TestParamInfo<mathprobe::Probe>& info) {
                             return std::string(info.param.name);
                         });

// The double lane of setup at the baseline (simd/lanes.h ScalarD, here built for SSE2 alone, as
// the baseline kernels are): floor, built from rint without a floor instruction, and rint give
// std::floor's and std::nearbyint's bits (ties to even, the sign of -0 kept) below 2^51; select
// picks a's bits or b's.
TEST(DoubleLanes, BaselineFloorRintAndSelectAreExact) {
    std::vector<double> values = {0.0,    -0.0,   0.5,     -0.5,         1.5,
                                  -1.5,   2.5,    -2.5,    1.0,          -1.0,
                                  0.25,   -0.75,  1e-300,  -1e-300,      255.5,
                                  -127.0, 0x1p50, -0x1p50, 0x1p51 - 0.5, -(0x1p51 - 0.5)};
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int i = 0; i < 20000; ++i) {
        const double scale = std::ldexp(1.0, int(rng() % 51));
        values.push_back(u(rng) * scale);
        values.push_back(std::round(u(rng) * scale) + 0.5 * double(rng() % 2)); // ties
    }
    const auto bits = [](double v) { return std::bit_cast<uint64_t>(v); };
    for (const double v : values) {
        EXPECT_EQ(bits(ScalarD::floor(v)), bits(std::floor(v))) << v;
        EXPECT_EQ(bits(ScalarD::rint(v)), bits(std::nearbyint(v) == 0 ? 0.0 : std::nearbyint(v)))
            << v; // rint gives +0 for -0 and for values rounding to zero (lanes.h)
        EXPECT_EQ(bits(ScalarD::select(true, v, -v)), bits(v));
        EXPECT_EQ(bits(ScalarD::select(false, v, -v)), bits(-v));
    }
    EXPECT_TRUE(std::isnan(ScalarD::floor(std::numeric_limits<double>::quiet_NaN())));
}

// The lane permutations the fragment queue packs and unpacks with (simd/lanes.h): for every mask
// of 8 lanes, compress lists the set lanes in ascending order and expand is its inverse.
TEST(LanePermutations, CompressAndExpandAreInverseForEveryMask) {
    const auto byte = [](uint64_t bytes, int j) { return int((bytes >> (8 * j)) & 0xff); };
    for (unsigned bits = 0; bits < 256; ++bits) {
        const uint64_t compress = kPermTable.compress[bits], expand = kPermTable.expand[bits];
        int rank = 0;
        for (int lane = 0; lane < 8; ++lane) {
            if (!(bits & (1u << lane))) {
                EXPECT_EQ(byte(expand, lane), 0) << bits;
                continue;
            }
            EXPECT_EQ(byte(compress, rank), lane) << bits;
            EXPECT_EQ(byte(expand, lane), rank) << bits;
            ++rank;
        }
        for (int j = rank; j < 8; ++j) EXPECT_EQ(byte(compress, j), 0) << bits;
    }
    // At this build's width (the SSE2 baseline: 4 lanes, through memory): a round trip.
    alignas(16) float in[Wide::size], out[Wide::size];
    for (int j = 0; j < Wide::size; ++j) in[j] = float(10 + j);
    for (unsigned bits = 0; bits < (1u << Wide::size); ++bits) {
        const Wide::F v = Wide::load(in);
        const Wide::F packed = Wide::permute(v, Wide::compressing(bits));
        Wide::store(out, packed);
        for (int j = 0, rank = 0; j < Wide::size; ++j)
            if (bits & (1u << j)) {
                EXPECT_EQ(out[rank++], in[j]) << bits;
            }
        Wide::store(out, Wide::select(Wide::fromBits(bits),
                                      Wide::permute(packed, Wide::expanding(bits)), Wide::F(0.f)));
        for (int j = 0; j < Wide::size; ++j)
            EXPECT_EQ(out[j], (bits & (1u << j)) ? in[j] : 0.f) << bits << " lane " << j;
    }
}

} // namespace
} // namespace gz::mathtest
