// The embedding API (gz/shade.h): shade fragments held in SoA arrays.
#include <gz/mesh.h>
#include <gz/shade.h>

#include "reference/reference.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace {

struct Soa {
    std::vector<float> nx, ny, nz, r, g, b, px, py, pz;
    explicit Soa(size_t n, uint32_t seed) {
        std::mt19937 rng(seed);
        std::uniform_real_distribution<float> u(-1.f, 1.f), c(0.f, 1.f);
        for (auto* v : {&nx, &ny, &nz, &r, &g, &b, &px, &py, &pz}) v->resize(n);
        for (size_t i = 0; i < n; ++i) {
            nx[i] = u(rng), ny[i] = u(rng), nz[i] = u(rng);
            r[i] = c(rng), g[i] = c(rng), b[i] = c(rng);
            px[i] = u(rng), py[i] = u(rng), pz[i] = -2 - c(rng);
        }
    }
    gz::FragmentsIn in(size_t offset, size_t count) const {
        return {nx.data() + offset, ny.data() + offset,
                nz.data() + offset, r.data() + offset,
                g.data() + offset,  b.data() + offset,
                px.data() + offset, py.data() + offset,
                pz.data() + offset, count};
    }
};

const gz::Light kLights[] = {
    {{0, -1, 0}, {1, 0.1f, 0.1f}}, {{-1, 0, 0}, {0.1f, 1, 0.1f}}, {{0, 0, -1}, {0.1f, 0.1f, 1}}};
const gz::Material kMaterial{0.1f, 0.3f, 0.6f, 3};

std::vector<float> shade(const gz::FragmentsIn& in, gz::Projection p, gz::Backend b) {
    std::vector<float> out(3 * in.count);
    gz::shadeFragments(in, kLights, kMaterial, p,
                       {out.data(), out.data() + in.count, out.data() + 2 * in.count}, b);
    return out;
}

TEST(Embed, SimdEqualsScalarForAnyCountAndAlignment) {
    const Soa f(1100, 1);
    for (auto p : {gz::Projection::Orthographic, gz::Projection::Perspective})
        for (size_t offset : {0, 1, 3})
            for (size_t count : {0, 1, 7, 8, 9, 15, 1000}) {
                const auto wide = shade(f.in(offset, count), p, gz::Backend::Simd);
                const auto one = shade(f.in(offset, count), p, gz::Backend::Scalar);
                ASSERT_EQ(wide.size(), one.size());
                // memcmp of null (empty) pointers is undefined even for 0 bytes.
                EXPECT_TRUE(wide.empty() ||
                            std::memcmp(wide.data(), one.data(), wide.size() * sizeof(float)) == 0)
                    << "offset " << offset << " count " << count;
            }
}

TEST(Embed, MatchesTheReferenceEquation) {
    const Soa f(500, 2);
    std::vector<gzref::Light> lightsEye;
    for (const gz::Light& l : kLights) {
        const double len = std::sqrt(double(l.direction[0]) * l.direction[0] +
                                     double(l.direction[1]) * l.direction[1] +
                                     double(l.direction[2]) * l.direction[2]);
        lightsEye.push_back({{-l.direction[0] / len, -l.direction[1] / len, -l.direction[2] / len},
                             {l.color[0], l.color[1], l.color[2]}});
    }
    const gzref::Material m{kMaterial.kA, kMaterial.kD, kMaterial.kS, kMaterial.s};
    for (auto p : {gz::Projection::Orthographic, gz::Projection::Perspective}) {
        const auto out = shade(f.in(0, 500), p, gz::Backend::Simd);
        for (size_t i = 0; i < 500; ++i) {
            std::array<double, 3> v{0, 0, 1};
            if (p == gz::Projection::Perspective) {
                const double len = std::sqrt(double(f.px[i]) * f.px[i] + double(f.py[i]) * f.py[i] +
                                             double(f.pz[i]) * f.pz[i]);
                v = {-f.px[i] / len, -f.py[i] / len, -f.pz[i] / len};
            }
            const auto ref = gzref::shade({f.nx[i], f.ny[i], f.nz[i]}, v, {f.r[i], f.g[i], f.b[i]},
                                          lightsEye, m);
            for (int c = 0; c < 3; ++c) ASSERT_NEAR(out[c * 500 + i], ref[c], 2e-5) << i;
        }
    }
}

// A hand-computed fragment: N = (0,1,0) facing the first light (L = (0,1,0)), viewer along +z.
// Light 1: N.L = 1, R = 2N - L = (0,1,0), R.V = 0 -> 0^3 = 0: ambient 0.1*c + diffuse 0.3*I1.
// Lights 2 and 3 (L = (1,0,0) and (0,0,1)): N.L = 0, no diffuse, no highlight (N.L > 0 fails).
TEST(Embed, HandComputedFragment) {
    const float nx = 0, ny = 1, nz = 0, r = 0.5f, g = 0.25f, b = 1;
    float outR, outG, outB;
    gz::shadeFragments({&nx, &ny, &nz, &r, &g, &b, nullptr, nullptr, nullptr, 1}, kLights,
                       kMaterial, gz::Projection::Orthographic, {&outR, &outG, &outB});
    EXPECT_NEAR(outR, 0.1f * 0.5f + 0.3f * 1.f, 1e-6);
    EXPECT_NEAR(outG, 0.1f * 0.25f + 0.3f * 0.1f, 1e-6);
    EXPECT_NEAR(outB, 0.1f * 1.f + 0.3f * 0.1f, 1e-6);
}

TEST(Embed, OutputMayAliasInput) {
    Soa f(64, 3);
    const auto expected = shade(f.in(0, 64), gz::Projection::Perspective, gz::Backend::Simd);
    gz::shadeFragments(f.in(0, 64), kLights, kMaterial, gz::Projection::Perspective,
                       {f.r.data(), f.g.data(), f.b.data()});
    EXPECT_EQ(0, std::memcmp(f.r.data(), expected.data(), 64 * sizeof(float)));
    EXPECT_EQ(0, std::memcmp(f.g.data(), expected.data() + 64, 64 * sizeof(float)));
    EXPECT_EQ(0, std::memcmp(f.b.data(), expected.data() + 128, 64 * sizeof(float)));
}

// Shading at an explicit ISA level: simd and scalar agree bit for bit at each level the CPU
// runs, each is within the reference's tolerance, Auto is the best level, and the level is the
// one asked for (the baseline's separate multiply and add round differently from FMA somewhere
// in 1000 fragments).
TEST(Embed, ExplicitIsaLevels) {
    const Soa f(1000, 5);
    const auto shadeAt = [&](gz::Isa isa, gz::Backend b) {
        std::vector<float> out(3000);
        gz::shadeFragments(f.in(0, 1000), kLights, kMaterial, gz::Projection::Perspective,
                           {out.data(), out.data() + 1000, out.data() + 2000}, b, isa);
        return out;
    };
    std::vector<std::pair<gz::Isa, std::vector<float>>> levels;
    for (const gz::Isa isa : {gz::Isa::Baseline, gz::Isa::Avx2, gz::Isa::Avx512}) {
        if (!gz::isaSupported(isa)) {
            try {
                shadeAt(isa, gz::Backend::Simd);
                ADD_FAILURE() << gz::isaName(isa) << ": no error on a CPU without it";
            } catch (const gz::Error& e) {
                EXPECT_NE(std::string(e.what()).find("this CPU cannot run the"), std::string::npos)
                    << e.what();
            }
            continue;
        }
        const auto wide = shadeAt(isa, gz::Backend::Simd);
        const auto one = shadeAt(isa, gz::Backend::Scalar);
        EXPECT_EQ(0, std::memcmp(wide.data(), one.data(), wide.size() * sizeof(float)))
            << gz::isaName(isa);
        levels.emplace_back(isa, wide);
    }
    const auto best = shadeAt(gz::Isa::Auto, gz::Backend::Simd);
    EXPECT_EQ(0,
              std::memcmp(best.data(), levels.back().second.data(), best.size() * sizeof(float)));
    if (levels.size() > 1) {
        EXPECT_NE(0, std::memcmp(levels[0].second.data(), levels[1].second.data(),
                                 best.size() * sizeof(float)))
            << "the baseline and " << gz::isaName(levels[1].first) << " shaded alike";
    }
}

// Every null array is an error (positions only under perspective), and so are a NaN or
// infinite material coefficient and a NaN or infinite light direction; a NaN light color is not
// (its terms clamp to 0: the light adds nothing, as if it were not there, up to the rounding of
// the clamped sums the NaN selects).
TEST(Embed, NullArraysAndNonFiniteArguments) {
    const Soa f(8, 6);
    std::vector<float> out(24);
    const gz::ColorsOut o{out.data(), out.data() + 8, out.data() + 16};
    const auto expectError = [&](const gz::FragmentsIn& in, std::span<const gz::Light> lights,
                                 const gz::Material& m, const gz::ColorsOut& co,
                                 const std::string& what) {
        try {
            gz::shadeFragments(in, lights, m, gz::Projection::Perspective, co);
            ADD_FAILURE() << "no error: " << what;
        } catch (const gz::Error& e) {
            EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
        }
    };
    const float* gz::FragmentsIn::*inputs[] = {
        &gz::FragmentsIn::nx, &gz::FragmentsIn::ny, &gz::FragmentsIn::nz,
        &gz::FragmentsIn::r,  &gz::FragmentsIn::g,  &gz::FragmentsIn::b,
        &gz::FragmentsIn::px, &gz::FragmentsIn::py, &gz::FragmentsIn::pz};
    for (const auto member : inputs) {
        gz::FragmentsIn in = f.in(0, 8);
        in.*member = nullptr;
        expectError(in, kLights, kMaterial, o, "shadeFragments: null array");
    }
    for (float* gz::ColorsOut::*member :
         {&gz::ColorsOut::r, &gz::ColorsOut::g, &gz::ColorsOut::b}) {
        gz::ColorsOut co = o;
        co.*member = nullptr;
        expectError(f.in(0, 8), kLights, kMaterial, co, "shadeFragments: null array");
    }
    for (const float bad : {NAN, INFINITY, -1.f})
        for (int k = 0; k < 4; ++k) {
            gz::Material m = kMaterial;
            (k == 0 ? m.kA : k == 1 ? m.kD : k == 2 ? m.kS : m.s) = bad;
            expectError(f.in(0, 8), kLights, m, o, "material coefficients must be finite and >= 0");
        }
    for (const float bad : {NAN, INFINITY}) {
        gz::Light l = kLights[0];
        l.direction[1] = bad;
        expectError(f.in(0, 8), {&l, 1}, kMaterial, o,
                    "light directions must be finite and non-zero");
    }
    const std::vector<float> two = [&] {
        const gz::Light lights[] = {kLights[0], kLights[2]};
        std::vector<float> v(24);
        gz::shadeFragments(f.in(0, 8), lights, kMaterial, gz::Projection::Perspective,
                           {v.data(), v.data() + 8, v.data() + 16});
        return v;
    }();
    for (const gz::Backend b : {gz::Backend::Simd, gz::Backend::Scalar}) {
        gz::Light lights[] = {kLights[0], kLights[1], kLights[2]};
        lights[1].color[0] = lights[1].color[1] = lights[1].color[2] = NAN;
        gz::shadeFragments(f.in(0, 8), lights, kMaterial, gz::Projection::Perspective, o, b);
        for (size_t i = 0; i < out.size(); ++i) // (with the NaN the terms are clamped: the
            ASSERT_NEAR(out[i], two[i], 1e-6) << gz::backendName(b) << " " << i; // other rounding)
    }
}

TEST(Embed, BadArgumentsThrow) {
    const Soa f(8, 4);
    std::vector<float> out(24);
    const gz::ColorsOut o{out.data(), out.data() + 8, out.data() + 16};
    gz::FragmentsIn noPositions = f.in(0, 8);
    noPositions.px = nullptr;
    EXPECT_THROW(
        gz::shadeFragments(noPositions, kLights, kMaterial, gz::Projection::Perspective, o),
        gz::Error);
    EXPECT_NO_THROW(
        gz::shadeFragments(noPositions, kLights, kMaterial, gz::Projection::Orthographic, o));
    const gz::Light zero[] = {{{0, 0, 0}, {1, 1, 1}}};
    EXPECT_THROW(gz::shadeFragments(f.in(0, 8), zero, kMaterial, gz::Projection::Orthographic, o),
                 gz::Error);
    EXPECT_THROW(
        gz::shadeFragments(f.in(0, 8), kLights, {0.1f, -1, 0, 1}, gz::Projection::Orthographic, o),
        gz::Error);
}

} // namespace
