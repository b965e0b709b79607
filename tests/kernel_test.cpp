// Lane-vs-scalar: every kernel, at every ISA level this CPU runs, must give the same bits at
// its wide width as its 1-lane scalar twin, over random and edge-case inputs.
#include <gz/image.h>

#include "pipeline/kernels.h"
#include "pipeline/setup.h"
#include "pipeline/soa.h"
#include "pipeline/uninitialized.h"
#include "reference/reference.h"
#include "setup_oracle.h"
#include "simd/cpu.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace gz {
namespace {

struct IsaKernels {
    const char* name;
    const Kernels* wide;
    const Kernels* scalar;
};

std::vector<IsaKernels> isaLevels() {
    std::vector<IsaKernels> v{{"baseline", &sse2::wideKernels(), &sse2::scalarKernels()}};
    if (simd::cpuHasAvx2Fma()) v.push_back({"avx2", &avx2::wideKernels(), &avx2::scalarKernels()});
    if (isaSupported(Isa::Avx512))
        v.push_back({"avx512", &avx512::wideKernels(), &avx512::scalarKernels()});
    // The 16-lane algorithm from two AVX2 halves, against the AVX2 scalar twin.
    if (simd::cpuHasAvx2Fma())
        v.push_back({"avx2x16", &avx2::twiceKernels(), &avx2::scalarKernels()});
    return v;
}

bool sameBits(const std::vector<float>& a, const std::vector<float>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

size_t firstDifference(const std::vector<float>& a, const std::vector<float>& b) {
    for (size_t i = 0; i < a.size(); ++i)
        if (std::memcmp(&a[i], &b[i], sizeof(float)) != 0) return i;
    return a.size();
}

// Fragments for the shading kernel: random, plus the edge cases the lighting must survive.
struct Fragments {
    std::vector<float> nx, ny, nz, px, py, pz, r, g, b;
    void push(float x, float y, float z, float ex, float ey, float ez, float cr, float cg,
              float cb) {
        nx.push_back(x), ny.push_back(y), nz.push_back(z);
        px.push_back(ex), py.push_back(ey), pz.push_back(ez);
        r.push_back(cr), g.push_back(cg), b.push_back(cb);
    }
    size_t size() const { return nx.size(); }
};

// `extremes` adds inputs the reference does not model, for the bit-identity test only: a normal
// so short that flush-to-zero drops its squared components (normalize3 leaves it longer than
// 1), and tiny negative colors, whose kA*c flushes to -0, next to lit fragments.
Fragments makeFragments(uint32_t seed, size_t randomCount, bool extremes = false) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.f, 1.f), c(0.f, 1.f);
    Fragments f;
    if (extremes) {
        f.push(1e-19f, 1e-19f, 1.1e-19f, 0, 0, -5, 0.5f, 0.5f, 0.5f);
        f.push(0, 1, 0, 0.1f, 0.2f, -3, 0.5f, 0.5f, 0.5f); // lit by the first light
        for (int i = 0; i < 3; ++i) // facing away from the first light, lit by others or not
            f.push(float(i - 1), -1, 0, 0, 0, -2, -1e-20f, -1e-20f, -1e-20f);
        f.push(0, 1, 0.1f, 0.1f, 0.2f, -3, -1e-20f, 0.5f, -1e-20f);
    }
    const float tiny = std::numeric_limits<float>::denorm_min();
    // Zero-length, denormal-length, huge, tiny, back-facing and axis-aligned normals.
    f.push(0, 0, 0, 0, 0, -5, 0.5f, 0.5f, 0.5f);
    f.push(tiny, 0, 0, 0, 0, -5, 0.5f, 0.5f, 0.5f);
    f.push(1e15f, 1e15f, 0, 0, 0, -5, 0.5f, 0.5f, 0.5f); // |n|^2 near float range
    f.push(1e-15f, 0, -1e-15f, 0, 0, -5, 0.5f, 0.5f, 0.5f);
    for (int axis = 0; axis < 3; ++axis)
        for (float sign : {1.f, -1.f}) {
            float n[3] = {0, 0, 0};
            n[axis] = sign;
            f.push(n[0], n[1], n[2], 0.1f, 0.2f, -3, 1, 1, 1);
        }
    // Grazing: N almost perpendicular to the first light's L = (0, 1, 0).
    for (float e : {0.f, 1e-7f, -1e-7f, 1e-3f, -1e-3f}) f.push(1, e, 0, 0, 0, -2, 0.3f, 0.6f, 0.9f);
    // Mirror direction exactly toward the viewer, so R.V = 1.
    f.push(0, 0.70710678f, 0.70710678f, 0, 0, -1, 1, 1, 1);
    for (size_t i = 0; i < randomCount; ++i)
        f.push(u(rng), u(rng), u(rng), 3 * u(rng), 3 * u(rng), -1 - 4 * c(rng), c(rng), c(rng),
               2 * c(rng));
    return f;
}

struct ShadeCase {
    std::vector<LightK> lights;
    float kA, kD, kS, s;
};

// Lights along +y (so the grazing cases graze), behind the viewer, and in front of it.
std::vector<ShadeCase> shadeCases() {
    auto light = [](float x, float y, float z, float cr, float cg, float cb, float kD, float kS) {
        const float len = std::sqrt(x * x + y * y + z * z);
        return LightK{x / len, y / len, z / len, kD * cr, kD * cg,
                      kD * cb, kS * cr, kS * cg, kS * cb};
    };
    std::vector<ShadeCase> cases;
    for (float s : {0.f, 1.f, 3.f, 7.5f, 128.f, 128.5f}) { // whole s: multiplies; else exp2
        ShadeCase c{{}, 0.1f, 0.3f, 0.6f, s};
        c.lights.push_back(light(0, 1, 0, 1, 0.1f, 0.1f, c.kD, c.kS));
        c.lights.push_back(light(0, 0, -1, 0.1f, 0.1f, 1, c.kD, c.kS)); // behind: toward -z
        c.lights.push_back(light(1, 0.5f, 1, 0.1f, 1, 0.1f, c.kD, c.kS));
        cases.push_back(c);
    }
    cases.push_back({{}, 0.2f, 0.7f, 0.9f, 10.f}); // no lights: ambient only
    // A tiny kA: kA*c of a tiny negative color flushes to -0 (makeFragments' extremes).
    cases.push_back({{light(0, 1, 0, 1, 1, 1, 0.3f, 0.6f), light(1, 0, 0, 1, 1, 1, 0.3f, 0.6f)},
                     1e-20f,
                     0.3f,
                     0.6f,
                     12.f});
    cases.push_back({{light(0, 1, 0, 4, 4, 4, 1, 1)}, 1.f, 1.f, 1.f, 2.f}); // terms clamp at 1
    // A light with a negative color component: the terms need the lower clamp too
    // (ShadeParams::termClamp is Both).
    cases.push_back(
        {{light(0, 1, 0, 1, -0.5f, 0.2f, 0.7f, 0.5f), light(1, 0.5f, 1, 0.3f, 0.3f, 1, 0.7f, 0.5f)},
         0.1f,
         0.7f,
         0.5f,
         12.f});
    // kS*I overflowing to +inf: the terms take both clamps, as for a negative one.
    cases.push_back({{light(0, 1, 0, 3e38f, 1, 1, 0.3f, 10.f)}, 0.1f, 0.3f, 10.f, 12.f});
    return cases;
}

bool finiteLights(const ShadeCase& c) {
    for (const LightK& l : c.lights)
        for (const float k : {l.kdR, l.kdG, l.kdB, l.ksR, l.ksG, l.ksB})
            if (!std::isfinite(k)) return false;
    return true;
}

std::vector<float> runShade(const Kernels& k, const Fragments& f, const ShadeCase& c, bool persp) {
    std::vector<float> out(3 * f.size());
    ShadeJob job{f.nx.data(),
                 f.ny.data(),
                 f.nz.data(),
                 f.px.data(),
                 f.py.data(),
                 f.pz.data(),
                 f.r.data(),
                 f.g.data(),
                 f.b.data(),
                 out.data(),
                 out.data() + f.size(),
                 out.data() + 2 * f.size(),
                 f.size(),
                 ShadeParams{c.lights.data(), int(c.lights.size()), c.kA, c.s},
                 persp};
    simd::FlushDenormals ftz;
    k.shade(job);
    return out;
}

TEST(ShadeKernel, WideEqualsScalarBitForBit) {
    const Fragments f = makeFragments(1, 4099, true); // not a multiple of 8: the tail runs too
    for (const IsaKernels& isa : isaLevels())
        for (const ShadeCase& c : shadeCases())
            for (bool persp : {false, true}) {
                std::vector<float> wide = runShade(*isa.wide, f, c, persp);
                std::vector<float> scalar = runShade(*isa.scalar, f, c, persp);
                const size_t i = firstDifference(wide, scalar);
                EXPECT_EQ(i, wide.size()) << isa.name << " s=" << c.s << " persp=" << persp
                                          << " first differing output " << i;
            }
}

// Both widths against the double-precision reference. The kernel's pow is exp2(s log2 x) with
// polynomials good to ~1e-7 relative, or repeated squaring for whole s ((s-1) 2^-24 relative),
// so the error bound grows with s: 1e-6 * (1 + s) absolute per term, and there are up to 2
// terms per light.
TEST(ShadeKernel, MatchesReference) {
    const Fragments f = makeFragments(2, 2000);
    for (const IsaKernels& isa : isaLevels())
        for (const ShadeCase& c : shadeCases())
            for (bool persp : {false, true}) {
                if (!finiteLights(c)) continue; // the reference has no overflowing kS*I
                std::vector<float> out = runShade(*isa.wide, f, c, persp);
                std::vector<gzref::Light> lights;
                for (const LightK& l : c.lights) {
                    // Recover I from kD*I (kD > 0 in every case).
                    lights.push_back(
                        {{l.lx, l.ly, l.lz}, {l.kdR / c.kD, l.kdG / c.kD, l.kdB / c.kD}});
                }
                const gzref::Material m{c.kA, c.kD, c.kS, c.s};
                const double tol = 1e-6 * (1 + c.s) * (1 + 2 * double(c.lights.size())) + 1e-6;
                for (size_t i = 0; i < f.size(); ++i) {
                    std::array<double, 3> v{0, 0, 1};
                    if (persp) {
                        const double len =
                            std::sqrt(double(f.px[i]) * f.px[i] + double(f.py[i]) * f.py[i] +
                                      double(f.pz[i]) * f.pz[i]);
                        v = {-f.px[i] / len, -f.py[i] / len, -f.pz[i] / len};
                    }
                    // The denormal-length normal is zero under flush-to-zero: ambient only.
                    std::array<double, 3> n{f.nx[i], f.ny[i], f.nz[i]};
                    if (std::fpclassify(f.nx[i]) == FP_SUBNORMAL) n = {0, 0, 0};
                    const auto ref = gzref::shade(n, v, {f.r[i], f.g[i], f.b[i]}, lights, m);
                    for (int ch = 0; ch < 3; ++ch)
                        ASSERT_NEAR(out[ch * f.size() + i], ref[ch], tol)
                            << isa.name << " fragment " << i << " channel " << ch << " s=" << c.s
                            << " persp=" << persp;
                }
            }
}

TEST(VertexKernel, WideEqualsScalarBitForBit) {
    constexpr size_t n = 1024;
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(-2.f, 2.f);
    std::vector<float> in[kVertexIn];
    for (auto& p : in) {
        p.resize(n);
        for (float& v : p) v = u(rng);
    }
    for (int k : {kInNx, kInNy, kInNz}) in[k][5] = 0.f; // one zero normal
    LightK lights[2] = {{0, 1, 0, 0.3f, 0.03f, 0.03f, 0.6f, 0.06f, 0.06f},
                        {0.6f, 0, 0.8f, 0.03f, 0.3f, 0.03f, 0.06f, 0.6f, 0.06f}};
    const ShadeParams sp{lights, 2, 0.1f, 3.f};
    float mvp[16], mv[16], nrm[9];
    for (int i = 0; i < 16; ++i) mvp[i] = u(rng), mv[i] = u(rng);
    for (int i = 0; i < 9; ++i) nrm[i] = u(rng);
    for (const IsaKernels& isa : isaLevels())
        for (bool light : {false, true})
            for (bool persp : {false, true}) {
                std::vector<float> outs[2];
                for (int w = 0; w < 2; ++w) {
                    SoaPlanes<kVertexIn> vin;
                    SoaPlanes<kVertexOut> vout;
                    vin.resize(n);
                    vout.resize(n);
                    VertexJob job{};
                    for (int p = 0; p < kVertexIn; ++p) {
                        std::copy(in[p].begin(), in[p].end(), vin.plane(p));
                        job.in[p] = vin.plane(p);
                    }
                    for (int p = 0; p < kVertexOut; ++p) job.out[p] = vout.plane(p);
                    job.count = n;
                    std::copy(mvp, mvp + 16, job.mvp);
                    std::copy(mv, mv + 16, job.mv);
                    std::copy(nrm, nrm + 9, job.nrm);
                    job.gouraud = light ? &sp : nullptr;
                    job.perspective = persp;
                    simd::FlushDenormals ftz;
                    (w == 0 ? isa.wide : isa.scalar)->vertexStage(job);
                    for (int p = 0; p < kVertexOut; ++p)
                        outs[w].insert(outs[w].end(), vout.plane(p), vout.plane(p) + n);
                }
                EXPECT_TRUE(sameBits(outs[0], outs[1]))
                    << isa.name << " light=" << light << " persp=" << persp
                    << " first difference at " << firstDifference(outs[0], outs[1]);
            }
}

// A tile's buffers (raster.h): depth and color, pair-major, the color in one of the formats.
struct TileBuffers {
    ColorFormat format = ColorFormat::Rgba32F;
    std::vector<float, Uninitialized<float>> depth, color; // aligned for every lane type

    TileBuffers(ColorFormat f, float d, const float rgba[4]) : format(f) {
        depth.assign(limits::kPixelsPerTile, d);
        color.resize(limits::kPairsPerTile * colorFloatsPerPair(f));
        for (int y = 0; y < limits::kTileSize; ++y)
            for (int x = 0; x < limits::kTileSize; ++x) setColor(x, y, rgba);
    }
    static size_t at(int x, int y) {
        return size_t(y / limits::kPairH * limits::kPairsPerTileRow + x / limits::kPairW) *
                   limits::kPairSize +
               size_t(limits::kPairLane.lane[y % limits::kPairH][x % limits::kPairW]);
    }
    float& d(int x, int y) { return depth[at(x, y)]; }
    float d(int x, int y) const { return depth[at(x, y)]; }
    // Channel c of pixel (x, y): RGBA32F's float, or RGBA8's byte as a float.
    float c(int x, int y, int ch) const {
        const size_t i = at(x, y);
        if (format == ColorFormat::Rgba32F)
            return color[i / limits::kPairSize * 4 * limits::kPairSize +
                         size_t(ch) * limits::kPairSize + i % limits::kPairSize];
        return float((std::bit_cast<uint32_t>(color[i]) >> (8 * ch)) & 0xff);
    }
    void setColor(int x, int y, const float rgba[4]) {
        const size_t i = at(x, y);
        if (format == ColorFormat::Rgba32F) {
            for (int ch = 0; ch < 4; ++ch)
                color[i / limits::kPairSize * 4 * limits::kPairSize +
                      size_t(ch) * limits::kPairSize + i % limits::kPairSize] = rgba[ch];
            return;
        }
        uint32_t w = 0;
        for (int ch = 0; ch < 4; ++ch) w |= uint32_t(toUnorm8(rgba[ch])) << (8 * ch);
        color[i] = std::bit_cast<float>(w);
    }
    bool operator==(const TileBuffers& o) const {
        return format == o.format && depth.size() == o.depth.size() &&
               std::memcmp(depth.data(), o.depth.data(), depth.size() * sizeof(float)) == 0 &&
               std::memcmp(color.data(), o.color.data(), color.size() * sizeof(float)) == 0;
    }
};

constexpr float kClearRgba[4] = {0.125f, 0.25f, 0.375f, 0.5f}, kClearDepth = -3.f;
constexpr float kInitial[4] = {0.25f, 0.25f, 0.25f, 0.25f};

struct TileRun {
    TileBuffers tile;
    FragmentCounts counts;
};

// Renders `tris` (in order) into a copy of `initial`, the tile at (x0, y0) of a frameW x frameH
// frame; `lazy`: the LazyPlane bits the kernel fills with kClearRgba and kClearDepth first.
TileRun runTile(const Kernels& k, const std::vector<const TriSetup*>& order,
                const DrawStateK* states, const TileBuffers& initial, int frameW, int frameH,
                uint8_t lazy = 0, bool keepHidden = false, int x0 = 0, int y0 = 0) {
    TileRun run{initial, {}};
    TileJob job{run.tile.depth.data(),
                run.tile.color.data(),
                initial.format,
                x0,
                y0,
                frameW,
                frameH,
                order.data(),
                order.size(),
                states,
                lazy,
                {kClearRgba[0], kClearRgba[1], kClearRgba[2], kClearRgba[3]},
                kClearDepth,
                keepHidden};
    simd::FlushDenormals ftz;
    run.counts = k.renderTile(job);
    return run;
}

std::vector<const TriSetup*> inOrder(const TriList& tris) {
    std::vector<const TriSetup*> order(tris.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = &tris[i];
    return order;
}

// Random triangles in clip space (some crossing the near plane, the frame edges, the guard band)
// with random varyings, through the shared setup into one 64x64 tile, keeping `varyings`.
TriList randomTriangles(uint32_t seed, int count, int frameW, int frameH,
                        int varyings = kVaryings) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.3f, 1.3f), c(0.f, 1.f);
    const size_t n = size_t(count) * 3;
    std::vector<std::vector<float>> planes(kVertexOut, std::vector<float>(n));
    for (size_t v = 0; v < n; ++v) {
        const float w = 0.5f + 2 * c(rng);
        planes[kOutCx][v] = u(rng) * w;
        planes[kOutCy][v] = u(rng) * w;
        planes[kOutCz][v] = u(rng) * w;
        planes[kOutCw][v] = w;
        for (int k = 0; k < kVaryings; ++k) planes[kOutVaryings + k][v] = 2 * c(rng) - 0.5f;
    }
    const float* ptrs[kVertexOut];
    for (int p = 0; p < kVertexOut; ++p) ptrs[p] = planes[p].data();
    TriList tris;
    tris.clear(varyings);
    setupTriangles(ptrs, nullptr, 0, size_t(count), {frameW, frameH, 0, varyings}, tris);
    tris.link();
    return tris;
}

std::vector<DrawStateK> drawStates(const ShadeParams& sp) {
    std::vector<DrawStateK> v;
    for (FragMode mode : {FragMode::Color, FragMode::Phong})
        for (bool depth : {false, true})
            for (bool persp : {false, true}) v.push_back(DrawStateK{sp, mode, depth, persp});
    return v;
}

constexpr ColorFormat kFormats[2] = {ColorFormat::Rgba32F, ColorFormat::Rgba8};

TEST(RasterKernel, WideEqualsScalarOnRandomTriangles) {
    LightK lights[2] = {{0, 1, 0, 0.3f, 0.03f, 0.03f, 0.6f, 0.06f, 0.06f},
                        {0.6f, 0, 0.8f, 0.03f, 0.3f, 0.03f, 0.06f, 0.6f, 0.06f}};
    const ShadeParams sp{lights, 2, 0.1f, 12.f};
    // Frames inside one tile: 61x58, where pairs straddle the right border (the kernel steps
    // the border half-planes too), 60x57, where they straddle the bottom one, and 56x58, where
    // none does (the three edges alone; pixels past the borders are still in the tile).
    for (const auto& [W, H] : {std::pair{61, 58}, std::pair{60, 57}, std::pair{56, 58}})
        for (const ColorFormat format : kFormats) {
            const TileBuffers initial(format, -1.f, kInitial);
            for (const IsaKernels& isa : isaLevels())
                for (const DrawStateK& ds : drawStates(sp)) {
                    const TriList tris =
                        randomTriangles(4, 300, W, H, varyingsFor(ds.mode, ds.perspective));
                    ASSERT_GT(tris.size(), 200u);
                    const auto order = inOrder(tris);
                    const TileRun wide = runTile(*isa.wide, order, &ds, initial, W, H);
                    const TileRun scalar = runTile(*isa.scalar, order, &ds, initial, W, H);
                    EXPECT_GT(wide.counts.written, 1000u);
                    EXPECT_EQ(wide.counts.written, scalar.counts.written) << isa.name;
                    EXPECT_EQ(wide.counts.lit, scalar.counts.lit) << isa.name;
                    EXPECT_TRUE(wide.tile == scalar.tile)
                        << isa.name << " " << W << "x" << H << " mode=" << int(ds.mode)
                        << " depth=" << ds.depthTest << " persp=" << ds.perspective
                        << " rgba8=" << (format == ColorFormat::Rgba8);
                    // Pixels past the frame's borders keep what they held.
                    for (int y = 0; y < limits::kTileSize; ++y)
                        for (int x = 0; x < limits::kTileSize; ++x) {
                            if (x < W && y < H) continue;
                            ASSERT_EQ(wide.tile.c(x, y, 0), initial.c(x, y, 0))
                                << isa.name << " pixel " << x << "," << y;
                            ASSERT_EQ(wide.tile.d(x, y), -1.f)
                                << isa.name << " pixel " << x << "," << y;
                        }
                }
        }
}

// An RGBA8 frame stores each color the way an 8-bit file stores it: the RGBA32F tile of the same
// triangles, rounded by toUnorm8, byte for byte; the depths are the same bits.
TEST(RasterKernel, Rgba8TilesHoldTheRoundedRgba32FColors) {
    LightK lights[2] = {{0, 1, 0, 0.9f, 0.5f, 0.3f, 0.9f, 0.7f, 0.5f},
                        {0.6f, 0, 0.8f, 0.4f, 0.9f, 0.2f, 0.6f, 0.9f, 0.6f}};
    const ShadeParams sp{lights, 2, 0.3f, 7.f};
    const int W = 61, H = 57;
    for (const IsaKernels& isa : isaLevels())
        for (const Kernels* k : {isa.wide, isa.scalar})
            for (const DrawStateK& ds : drawStates(sp)) {
                // Varyings from -0.5 to 1.5: colors below 0 and above 1 are clamped.
                const TriList tris =
                    randomTriangles(12, 200, W, H, varyingsFor(ds.mode, ds.perspective));
                const auto order = inOrder(tris);
                const TileRun f32 =
                    runTile(*k, order, &ds, TileBuffers(ColorFormat::Rgba32F, -1, kInitial), W, H);
                const TileRun u8 =
                    runTile(*k, order, &ds, TileBuffers(ColorFormat::Rgba8, -1, kInitial), W, H);
                EXPECT_EQ(std::memcmp(f32.tile.depth.data(), u8.tile.depth.data(),
                                      f32.tile.depth.size() * sizeof(float)),
                          0);
                size_t clamped = 0;
                for (int y = 0; y < H; ++y)
                    for (int x = 0; x < W; ++x)
                        for (int ch = 0; ch < 4; ++ch) {
                            const float v = f32.tile.c(x, y, ch);
                            clamped += v < 0.f || v > 1.f;
                            ASSERT_EQ(u8.tile.c(x, y, ch), float(toUnorm8(v)))
                                << isa.name << " pixel " << x << "," << y << " channel " << ch
                                << ": " << v << " mode " << int(ds.mode);
                        }
                EXPECT_GT(clamped, 100u);
            }
}

// The tile kernel skips the triangles the depth test rejects at every pixel (raster.inl
// DepthBounds): the same bits and fragment counts as drawing them all (TileJob::keepHidden), and
// it does skip. The tile is the bottom-right one of a 125x122 frame (origin 64,64; 61x58 of it in
// the frame). An occluder flat on its left (where a block's bound is its depth, so triangles
// ulps in front of it are the closest calls) and tilted on its right, then three probes 1-3 ulps
// in front of its flat part, and small and large
// triangles from 2 ulps behind it to 4 in front (corner by corner, some crossing it, or all
// corners alike) and well behind it, in three draw states (Color and Phong under the depth test,
// Color without), over cleared and over drawn depths, with lazy and filled depth planes. (A margin
// of the bound 2^-22 too small, or a block row or column left out, fails it.)
TEST(RasterKernel, SkippingHiddenTrianglesChangesNoBit) {
    const int W = 125, H = 122, X0 = 64, Y0 = 64;
    std::mt19937 rng(31);
    std::uniform_real_distribution<float> ux{float(X0), float(W)}, uy{float(Y0), float(H)};
    std::uniform_real_distribution<float> size(0.3f, 18.f), u(-1.f, 1.f);
    // Pixel coordinates and the occluder's z_ndc there (API depth = -z_ndc at w = 1).
    const auto occluderZ = [](float x, float y) {
        return x < 100 ? -0.3f : -0.3f - 0.004f * (x - 100) + 0.002f * (y - Y0);
    };
    struct Corner {
        float x, y, z;
    };
    std::vector<Corner> corners;
    const float ox[12] = {X0, 100, 100, X0, 100, X0, 100, W, W, 100, W, 100};
    const float oy[12] = {Y0, Y0, H, Y0, H, H, Y0, Y0, H, Y0, H, H};
    for (int k = 0; k < 12; ++k) corners.push_back({ox[k], oy[k], occluderZ(ox[k], oy[k])});
    // Probes over the flat part, 1, 2 and 3 ulps in front of it at every corner: visible, and
    // within the margin of the bound.
    for (int k = 1; k <= 3; ++k) {
        const float z0 = occluderZ(X0, Y0), ulp = std::nextafter(z0, 1.f) - z0;
        const float px[3] = {66, 93, 66}, py[3] = {66 + 6.f * k, 70 + 6.f * k, 120};
        for (int v = 0; v < 3; ++v) corners.push_back({px[v], py[v], z0 - float(k) * ulp});
    }
    for (int i = 0; i < 500; ++i) {
        const float cx = ux(rng), cy = uy(rng), r = i % 10 == 0 ? 3 * size(rng) : size(rng);
        const int offset = int(rng() % 7) - 2; // every other triangle: one offset for all corners
        for (int k = 0; k < 3; ++k) {
            const float x = std::clamp(cx + r * u(rng), float(X0), float(W));
            const float y = std::clamp(cy + r * u(rng), float(Y0), float(H));
            const float z0 = occluderZ(x, y), ulp = std::nextafter(z0, 1.f) - z0;
            const int ulps = i % 2 ? offset : int(rng() % 7) - 2;
            // Nearer is lower z; every third triangle lies well behind the occluder.
            corners.push_back({x, y, i % 3 == 2 ? z0 + 0.05f : z0 - float(ulps) * ulp});
        }
    }
    const size_t n = corners.size();
    std::vector<std::vector<float>> planes(kVertexOut, std::vector<float>(n));
    std::mt19937 colors(5);
    std::uniform_real_distribution<float> c(0.f, 1.f);
    for (size_t v = 0; v < n; ++v) {
        planes[kOutCx][v] = 2 * corners[v].x / W - 1, planes[kOutCy][v] = 1 - 2 * corners[v].y / H;
        planes[kOutCz][v] = corners[v].z, planes[kOutCw][v] = 1.f;
        for (int k = 0; k < kVaryings; ++k) planes[kOutVaryings + k][v] = c(colors);
    }
    const float* ptrs[kVertexOut];
    for (int p = 0; p < kVertexOut; ++p) ptrs[p] = planes[p].data();
    TriList tris;
    setupTriangles(ptrs, nullptr, 0, n / 3, {W, H, 0, kVaryings}, tris);
    tris.link();
    ASSERT_GT(tris.size(), 400u);
    for (size_t i = 5; i < tris.size(); ++i) // the occluder's two and the probes in state 0
        tris.records[i].state = uint32_t(i % 7 == 0 ? 2 : i % 2);
    const auto order = inOrder(tris);
    LightK light{0.6f, 0, 0.8f, 0.3f, 0.3f, 0.3f, 0.6f, 0.6f, 0.6f};
    const ShadeParams sp{&light, 1, 0.1f, 12.f};
    const std::vector<DrawStateK> states = {{sp, FragMode::Color, true, false},
                                            {sp, FragMode::Phong, true, true},
                                            {sp, FragMode::Color, false, false}};
    const TileBuffers cleared(ColorFormat::Rgba32F, -1.f, kInitial);
    TileBuffers drawn = cleared;
    for (size_t p = 0; p < size_t(limits::kPairsPerTile); p += 3) // some pairs nearer than all
        for (int lane = 0; lane < limits::kPairSize; ++lane)
            drawn.depth[p * limits::kPairSize + size_t(lane)] = 0.5f;
    for (const IsaKernels& isa : isaLevels())
        for (const Kernels* k : {isa.wide, isa.scalar})
            for (const TileBuffers* initial : {&cleared, static_cast<const TileBuffers*>(&drawn)})
                for (uint8_t lazy : {uint8_t(0), uint8_t(kLazyDepth)}) {
                    const TileRun skip =
                        runTile(*k, order, states.data(), *initial, W, H, lazy, false, X0, Y0);
                    const TileRun all =
                        runTile(*k, order, states.data(), *initial, W, H, lazy, true, X0, Y0);
                    const std::string where =
                        std::string(isa.name) + (k == isa.wide ? " wide" : " scalar") +
                        (initial == &drawn ? " drawn" : " cleared") + (lazy ? " lazy" : "");
                    EXPECT_TRUE(skip.tile == all.tile) << where;
                    EXPECT_EQ(skip.counts.written, all.counts.written) << where;
                    EXPECT_EQ(skip.counts.lit, all.counts.lit) << where;
                    EXPECT_GT(all.counts.written, 1500u) << where;
                    EXPECT_EQ(all.counts.skipped, 0u) << where;
                    EXPECT_GT(skip.counts.skipped, 20u) << where;
                }
}

// The fragment stage shades each pixel once, from its visible triangle, after the whole pass;
// rendering the triangles one tile job each, so each one's fragments are shaded before the
// next is drawn, must give the same bits. The triangles mix four draw states (two light sets,
// Color, no depth test), first interleaved triangle by triangle, then in runs, so every flush
// of the lighting queue on a change of state is taken.
TEST(RasterKernel, ShadingTheVisibleEqualsShadingEachTriangleAtOnce) {
    LightK lightsA[2] = {{0, 1, 0, 0.3f, 0.03f, 0.03f, 0.6f, 0.06f, 0.06f},
                         {0.6f, 0, 0.8f, 0.03f, 0.3f, 0.03f, 0.06f, 0.6f, 0.06f}};
    LightK lightB{0, 0, 1, 0.5f, 0.4f, 0.3f, 0.9f, 0.8f, 0.7f};
    const ShadeParams spA{lightsA, 2, 0.1f, 12.f}, spB{&lightB, 1, 0.3f, 2.5f};
    const int W = 60, H = 58;
    for (bool persp : {false, true})
        for (const ColorFormat format : kFormats) {
            const std::vector<DrawStateK> states = {{spA, FragMode::Phong, true, persp},
                                                    {spB, FragMode::Phong, true, persp},
                                                    {spA, FragMode::Color, true, persp},
                                                    {spB, FragMode::Phong, false, persp}};
            // Every record keeps all varyings, whatever its state reads.
            TriList tris = randomTriangles(21, 400, W, H);
            ASSERT_GT(tris.size(), 250u);
            for (size_t i = 0; i < tris.size(); ++i)
                tris.records[i].state = uint32_t(i < 120 ? i % 4 : (i / 70) % 2);
            const TileBuffers initial(format, -1.f, kInitial);
            const auto order = inOrder(tris);
            for (const IsaKernels& isa : isaLevels())
                for (const Kernels* k : {isa.wide, isa.scalar}) {
                    const TileRun all = runTile(*k, order, states.data(), initial, W, H);
                    TileRun each{initial, {}};
                    for (size_t i = 0; i < order.size(); ++i) {
                        const TileRun one = runTile(*k, {order[i]}, states.data(), each.tile, W, H);
                        each.tile = one.tile;
                        each.counts.written += one.counts.written;
                        each.counts.lit += one.counts.lit;
                    }
                    EXPECT_TRUE(all.tile == each.tile)
                        << isa.name << (k == isa.wide ? " wide" : " scalar") << " persp=" << persp;
                    EXPECT_EQ(all.counts.written, each.counts.written) << isa.name;
                    EXPECT_GT(all.counts.lit, 1000u) << isa.name;
                    EXPECT_LT(all.counts.lit, each.counts.lit)
                        << isa.name << ": overwritten fragments are not lit";
                }
        }
}

// A tile's lazy planes (TileJob::lazy): stale memory (NaN) in them renders exactly as the
// same memory filled with the clear values beforehand, and the other planes are kept.
TEST(RasterKernel, LazyPlanesRenderAsClearedOnes) {
    LightK light{0.6f, 0, 0.8f, 0.3f, 0.3f, 0.3f, 0.6f, 0.6f, 0.6f};
    const ShadeParams sp{&light, 1, 0.1f, 12.f};
    const int W = 61, H = 58;
    const float stale4[4] = {NAN, NAN, NAN, NAN}, kept4[4] = {0.75f, 0.75f, 0.75f, 0.75f};
    for (const ColorFormat format : kFormats)
        for (const uint8_t lazy : {uint8_t(kLazyColor), uint8_t(kLazyDepth),
                                   uint8_t(kLazyColor | kLazyDepth), uint8_t(0)}) {
            TileBuffers stale(format, 0.f, (lazy & kLazyColor) ? stale4 : kept4);
            for (int y = 0; y < limits::kTileSize; ++y)
                for (int x = 0; x < limits::kTileSize; ++x)
                    stale.d(x, y) = (lazy & kLazyDepth) ? NAN : -2.f + 0.01f * float(x % 8);
            if ((lazy & kLazyColor) && format == ColorFormat::Rgba8)
                for (float& c : stale.color) c = NAN; // not a word the kernel could write
            TileBuffers filled = stale;
            for (int y = 0; y < limits::kTileSize; ++y)
                for (int x = 0; x < limits::kTileSize; ++x) {
                    if (lazy & kLazyDepth) filled.d(x, y) = kClearDepth;
                    if (lazy & kLazyColor) filled.setColor(x, y, kClearRgba);
                }
            for (const IsaKernels& isa : isaLevels())
                for (const DrawStateK& ds : drawStates(sp)) {
                    const TriList tris = randomTriangles(9, 16, W, H); // leaves pixels uncovered
                    const auto order = inOrder(tris);
                    const TileRun wide = runTile(*isa.wide, order, &ds, stale, W, H, lazy);
                    const TileRun scalar = runTile(*isa.scalar, order, &ds, stale, W, H, lazy);
                    const TileRun eager = runTile(*isa.wide, order, &ds, filled, W, H);
                    EXPECT_GT(wide.counts.written, 100u);
                    ASSERT_TRUE(wide.tile == eager.tile)
                        << isa.name << " lazy " << int(lazy) << " mode " << int(ds.mode);
                    ASSERT_TRUE(scalar.tile == eager.tile)
                        << isa.name << " lazy " << int(lazy) << " mode " << int(ds.mode);
                }
        }
}

// Every lane mask of each stamp of a pair, made by the depth test: a triangle covering the
// whole 8x2 frame at depth 0, over a depth buffer that is nearer (+1) on the lanes to keep.
// The two stamps take different masks (m and m ^ 0xa5), so every 8-bit mask meets each half.
TEST(RasterKernel, EveryLaneMaskWritesExactlyItsLanes) {
    const float clip[3][4] = {{-1, -1, 0, 1}, {3, -1, 0, 1}, {-1, 3, 0, 1}}; // covers NDC square
    std::vector<std::vector<float>> planes(kVertexOut, std::vector<float>(3));
    for (int v = 0; v < 3; ++v) {
        for (int c = 0; c < 4; ++c) planes[kOutCx + c][v] = clip[v][c];
        for (int k = 0; k < kVaryings; ++k) planes[kOutVaryings + k][v] = 0.1f * float(k + v);
    }
    const float* ptrs[kVertexOut];
    for (int p = 0; p < kVertexOut; ++p) ptrs[p] = planes[p].data();
    TriList tris;
    setupTriangles(ptrs, nullptr, 0, 1, {8, 2, 0, kVaryings}, tris);
    tris.link();
    ASSERT_EQ(tris.size(), 1u);
    const auto order = inOrder(tris);
    LightK light{0, 0, 1, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f};
    const ShadeParams sp{&light, 1, 0.1f, 5.f};
    const float seven[4] = {7.f, 7.f, 7.f, 7.f};
    for (const IsaKernels& isa : isaLevels())
        for (const DrawStateK& ds : drawStates(sp)) {
            if (!ds.depthTest) continue;
            for (unsigned m = 0; m < 256; ++m) {
                const unsigned mask = m | (m ^ 0xa5u) << 8;
                TileBuffers initial(ColorFormat::Rgba32F, 1.f, seven);
                for (int lane = 0; lane < limits::kPairSize; ++lane)
                    initial.depth[size_t(lane)] = (mask >> lane) & 1 ? -1.f : 1.f; // -1 passes
                const TileRun wide = runTile(*isa.wide, order, &ds, initial, 8, 2);
                const TileRun scalar = runTile(*isa.scalar, order, &ds, initial, 8, 2);
                ASSERT_EQ(wide.counts.written, unsigned(std::popcount(mask)))
                    << isa.name << " mask " << mask;
                ASSERT_TRUE(wide.tile == scalar.tile) << isa.name << " mask " << mask;
                for (int y = 0; y < 2; ++y)
                    for (int x = 0; x < 8; ++x) {
                        const int lane = limits::kPairLane.lane[y][x];
                        const bool kept = (mask >> lane) & 1;
                        ASSERT_EQ(wide.tile.c(x, y, 0) == 7.f, !kept)
                            << "mask " << mask << " lane " << lane;
                        ASSERT_EQ(wide.tile.d(x, y) == 0.f, kept)
                            << "mask " << mask << " lane " << lane;
                    }
            }
        }
}

// Setup (setup.inl, one source over double lanes: four or eight triangles at a time in the wide
// tables, one in the scalar twins and the baseline) against the int64 scalar code that preceded
// it (setup_oracle.cpp): the same records, bit for bit, and the same order, at every table, over
// triangles of every kind setup sorts out: inside, clipped by the near and far planes and the
// guard band (their polygons set up by the kernels too), wholly outside, w <= 0, w = inf,
// subnormal w, zero area, both windings, sub-pixel and frame-sized, snapped coordinates on
// rounding ties, NaN corners; indexed and not, at every offset and group remainder, for frames of
// several sizes.
TEST(SetupKernel, EveryTableGivesTheOracleRecords) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(-1.f, 1.f), c(0.f, 1.f);
    std::uniform_int_distribution<int> kind(0, 11), tie(-(1 << 19), 1 << 19);
    const size_t triangles = 6000, n = 3 * triangles;
    std::vector<std::vector<float>> planes(kVertexOut, std::vector<float>(n));
    for (size_t t = 0; t < triangles; ++t) {
        const int k = kind(rng);
        const float spread = k == 0 ? 6.f : k == 1 ? 0.002f : 1.2f; // beyond the guard band / tiny
        float cx = u(rng), cy = u(rng);
        for (int v = 0; v < 3; ++v) {
            const size_t at = 3 * t + size_t(v);
            float w = 0.5f + 2 * c(rng);
            if (k == 2 && v == 0) w = -w;                    // behind the eye
            if (k == 3 && v == 1) w = 0.f;                   // on the eye plane
            if (k == 8 && v == 2) w = INFINITY;              // at infinity
            if (k == 9 && v == 0) w = 1e-40f, cx = cy = 0.f; // subnormal w
            float x = (cx + spread * u(rng)) * w, y = (cy + spread * u(rng)) * w;
            float z = (k == 4 ? 1.5f * u(rng) : 0.9f * u(rng)) * w; // near and far planes
            if (k == 5) { // w = 1 on NDC grids of 2^-19 and 2^-18: snapped x and y on ties for
                          // frames of 2048 x 1024 (and y for 1080 rows)
                w = 1.f;
                x = float(tie(rng)) / float(1 << 19), y = float(tie(rng)) / float(1 << 18);
                z = 0.f;
            }
            if (k == 6 && v == 2)
                x = planes[kOutCx][at - 1], y = planes[kOutCy][at - 1],
                w = planes[kOutCw][at - 1]; // a repeated corner: zero area
            if (k == 7) {                   // a NaN coordinate
                float* coords[4] = {&x, &y, &z, &w};
                if (v == 1) *coords[t % 4] = std::numeric_limits<float>::quiet_NaN();
            }
            planes[kOutCx][at] = x, planes[kOutCy][at] = y, planes[kOutCz][at] = z;
            planes[kOutCw][at] = w;
            for (int q = 0; q < kVaryings; ++q) planes[kOutVaryings + q][at] = 2 * c(rng) - 0.5f;
        }
    }
    std::vector<uint32_t> indices(n);
    for (size_t i = 0; i < n; ++i) indices[i] = uint32_t((i * 7919) % n); // a permutation
    const float* ptrs[kVertexOut];
    for (int p = 0; p < kVertexOut; ++p) ptrs[p] = planes[p].data();
    // The records but where their varyings are (each list's own array), then the varyings.
    const auto same = [](const TriList& a, const TriList& b) {
        if (a.size() != b.size() || a.varyings.size() != b.varyings.size()) return false;
        constexpr size_t planes = offsetof(TriSetup, varyings);
        for (size_t i = 0; i < a.size(); ++i)
            if (std::memcmp(&a[i], &b[i], planes) != 0 || a[i].state != b[i].state ||
                a[i].varyingCount != b[i].varyingCount)
                return false;
        // Bitwise, as memcmp would be, but without memcmp's null pointer when no varyings.
        return std::equal(a.varyings.begin(), a.varyings.end(), b.varyings.begin(),
                          [](float x, float y) {
                              return std::bit_cast<uint32_t>(x) == std::bit_cast<uint32_t>(y);
                          });
    };
    std::vector<std::pair<std::string, const Kernels*>> tables;
    for (const IsaKernels& isa : isaLevels()) {
        tables.emplace_back(std::string(isa.name) + " wide", isa.wide);
        tables.emplace_back(std::string(isa.name) + " scalar", isa.scalar);
    }
    // The triangles whose corners are all inside the clip volume, which the kernels set up
    // without the clipper.
    std::vector<uint32_t> inside;
    for (size_t t = 0; t < triangles; ++t) {
        bool in = true;
        for (int v = 0; v < 3; ++v) {
            const size_t at = 3 * t + size_t(v);
            const float x = planes[kOutCx][at], y = planes[kOutCy][at];
            const float z = planes[kOutCz][at], w = planes[kOutCw][at];
            in = in && w > 0.f && std::abs(x) <= w && std::abs(y) <= w && std::abs(z) <= w &&
                 std::isfinite(w);
        }
        if (in)
            for (int v = 0; v < 3; ++v) inside.push_back(uint32_t(3 * t + size_t(v)));
    }
    const size_t insideCount = inside.size() / 3;
    ASSERT_GT(insideCount, triangles / 10);
    for (const SetupTarget& target :
         {SetupTarget{1920, 1080, 5, kVaryings}, SetupTarget{2048, 1024, 5, kVaryings},
          SetupTarget{61, 58, 5, kVaryings}, SetupTarget{8192, 8192, 5, kVaryings},
          SetupTarget{1920, 1080, 5, kNx}, SetupTarget{1920, 1080, 5, kEx}}) {
        for (const uint32_t* idx :
             {static_cast<const uint32_t*>(nullptr), static_cast<const uint32_t*>(indices.data())})
            for (const auto& [first, count] :
                 {std::pair<size_t, size_t>{0, triangles}, {1, 5}, {3, 2}, {5, 7}, {17, 1}}) {
                TriList want;
                want.clear(target.varyings);
                oracle::setupTriangles(ptrs, idx, first, count, target, want);
                if (count == triangles && target.width == 1920) {
                    EXPECT_GT(want.size(), triangles / 2); // most are set up ...
                    EXPECT_LT(want.size(), triangles);     // ... some are not
                }
                for (const auto& [name, k] : tables) {
                    TriList got;
                    got.clear(target.varyings);
                    setupTriangles(*k, ptrs, idx, first, count, target, got);
                    EXPECT_TRUE(same(want, got))
                        << name << " " << target.width << "x" << target.height
                        << " varyings=" << target.varyings << " indexed=" << (idx != nullptr)
                        << " first=" << first << " count=" << count;
                }
                TriList got; // the overload without kernels (the baseline's scalar twin)
                got.clear(target.varyings);
                setupTriangles(ptrs, idx, first, count, target, got);
                EXPECT_TRUE(same(want, got))
                    << "no kernels " << target.width << "x" << target.height
                    << " indexed=" << (idx != nullptr) << " first=" << first << " count=" << count;
            }
        // The clipped triangles do give records (their polygons through the kernels): the
        // records of all triangles but those of the ones inside, in order, are theirs.
        TriList all, in;
        all.clear(target.varyings), in.clear(target.varyings);
        oracle::setupTriangles(ptrs, nullptr, 0, triangles, target, all);
        oracle::setupTriangles(ptrs, inside.data(), 0, insideCount, target, in);
        EXPECT_GT(all.size(), in.size() + triangles / 50) << target.width << "x" << target.height;
        // Each kernel alone, on the triangles inside, does all of them and gives the oracle's
        // records.
        for (const auto& [name, k] : tables) {
            TriList got;
            got.clear(target.varyings);
            got.records.resize(insideCount);
            got.varyings.resize(insideCount * 3 * size_t(target.varyings));
            SetupJob job{{ptrs[kOutCx], ptrs[kOutCy], ptrs[kOutCz], ptrs[kOutCw]},
                         {},
                         inside.data(),
                         0,
                         insideCount,
                         target.width,
                         target.height,
                         1.0 + 2.0 * limits::kGuardBandPixels / target.width,
                         1.0 + 2.0 * limits::kGuardBandPixels / target.height,
                         target.state,
                         target.varyings,
                         got.records.data(),
                         got.varyings.data(),
                         nullptr};
            for (int q = 0; q < kVaryings; ++q) job.varyings[q] = ptrs[kOutVaryings + q];
            const SetupDone done = k->setup(job);
            EXPECT_EQ(done.triangles, insideCount) << name << ": triangles inside left over";
            ASSERT_EQ(done.records, in.size()) << name;
            got.records.resize(done.records);
            got.varyings.resize(done.records * 3 * size_t(target.varyings));
            EXPECT_TRUE(same(in, got)) << name << " " << target.width << "x" << target.height;
        }
    }
}

// A clipped polygon's triangle whose corners project outside the doubles' range (1/w = inf for a
// subnormal w, an infinite x, a NaN x, a depth -z/w that overflows) gives no record, at every
// table; the polygon's other triangle gives the record the oracle gives for it.
TEST(SetupKernel, PolygonTrianglesProjectingBeyondDoublesAreDropped) {
    const double good[3][4] = {{-0.5, -0.5, 0.1, 1}, {0.5, -0.5, 0.1, 1}, {0.5, 0.5, 0.1, 1}};
    const double nan = std::numeric_limits<double>::quiet_NaN(), inf = INFINITY;
    const double bad[][4] = {
        {0, 0, 0, 1e-310}, {inf, 0.5, 0.1, 1}, {nan, 0.5, 0.1, 1}, {-0.5, 0.5, 1e300, 1e-10}};
    // The oracle's record of the good triangle, from the vertex stage (the values are floats).
    std::vector<std::vector<float>> planes(kVertexOut, std::vector<float>(3));
    for (int v = 0; v < 3; ++v) {
        for (int c = 0; c < 4; ++c) planes[kOutCx + c][size_t(v)] = float(good[v][c]);
        for (int q = 0; q < kVaryings; ++q)
            planes[kOutVaryings + q][size_t(v)] = 0.25f * float(q + v);
    }
    const float* ptrs[kVertexOut];
    for (int p = 0; p < kVertexOut; ++p) ptrs[p] = planes[p].data();
    const SetupTarget target{64, 64, 3, kVaryings};
    TriList want;
    want.clear(kVaryings);
    oracle::setupTriangles(ptrs, nullptr, 0, 1, target, want);
    ASSERT_EQ(want.size(), 1u);
    for (const IsaKernels& isa : isaLevels())
        for (const Kernels* k : {isa.wide, isa.scalar})
            for (const auto& d : bad) {
                // The fan (good 0, 1, 2), (good 0, 2, bad).
                SetupPolygon polygon{};
                for (int c = 0; c < 4; ++c) {
                    for (int v = 0; v < 3; ++v) polygon.clip[c][v] = good[v][c];
                    polygon.clip[c][3] = d[c];
                }
                for (int q = 0; q < kVaryings; ++q)
                    for (int v = 0; v < 4; ++v) polygon.varyings[q][v] = 0.25 * (q + v);
                std::vector<TriSetup> out(2);
                std::vector<float> vary(2 * 3 * kVaryings);
                SetupJob job{};
                job.count = 2;
                job.width = target.width, job.height = target.height;
                job.state = target.state, job.varyingCount = kVaryings;
                job.out = out.data(), job.varyingsOut = vary.data();
                job.polygon = &polygon;
                const SetupDone done = k->setup(job);
                EXPECT_EQ(done.triangles, 2u) << isa.name;
                ASSERT_EQ(done.records, 1u) << isa.name << " bad corner " << d[0] << " " << d[1]
                                            << " " << d[2] << " " << d[3];
                constexpr size_t planesEnd = offsetof(TriSetup, varyings);
                EXPECT_EQ(std::memcmp(&out[0], &want[0], planesEnd), 0) << isa.name;
                EXPECT_EQ(
                    std::memcmp(vary.data(), want.varyings.data(), 3 * kVaryings * sizeof(float)),
                    0)
                    << isa.name;
            }
}

// A record's varyings are v0 and the differences v1 - v0, v2 - v0 (setup.h TriSetup). For a
// triangle that needs no clipping setup.inl takes them in float, from the vertex stage's floats,
// and says that gives the bits the double difference rounded to float would (as the clipper's
// doubles give): exact when the exponents are at most 28 apart, the larger operand either way
// beyond. Here on the records every table's setup writes, indexed and not, for varyings of every
// finite exponent, subnormals included, with gaps of 0 to 40 between corners, both windings.
TEST(SetupKernel, VaryingDifferencesAreTheRoundedDoubleDifferences) {
    std::mt19937 rng(7);
    std::uniform_int_distribution<uint32_t> mantissa(0, (1u << 23) - 1);
    std::uniform_int_distribution<int> exponent(0, 254), gap(0, 40), sign(0, 1);
    const auto make = [&](int e) {
        return std::bit_cast<float>(uint32_t(sign(rng)) << 31 | uint32_t(e) << 23 | mantissa(rng));
    };
    const size_t triangles = 4000, n = 3 * triangles;
    std::vector<std::vector<float>> planes(kVertexOut, std::vector<float>(n));
    // One triangle well inside the frame, counterclockwise in NDC for even t, clockwise for odd.
    const float xs[3] = {-0.5f, 0.5f, 0.f}, ys[3] = {-0.5f, -0.5f, 0.5f};
    for (size_t t = 0; t < triangles; ++t)
        for (int v = 0; v < 3; ++v) {
            const size_t at = 3 * t + size_t(v);
            const int corner = t % 2 == 0 || v == 0 ? v : 3 - v;
            planes[kOutCx][at] = xs[corner], planes[kOutCy][at] = ys[corner];
            planes[kOutCz][at] = 0.1f, planes[kOutCw][at] = 1.f;
        }
    for (int q = 0; q < kVaryings; ++q)
        for (size_t t = 0; t < triangles; ++t) {
            const int e = exponent(rng);
            planes[kOutVaryings + q][3 * t] = make(e);
            for (int v = 1; v < 3; ++v)
                planes[kOutVaryings + q][3 * t + size_t(v)] = make(std::max(0, e - gap(rng)));
        }
    const float* ptrs[kVertexOut];
    for (int p = 0; p < kVertexOut; ++p) ptrs[p] = planes[p].data();
    std::vector<uint32_t> identity(n); // the same triangles through the indexed path
    for (size_t i = 0; i < n; ++i) identity[i] = uint32_t(i);
    const auto bits = [](float f) { return std::bit_cast<uint32_t>(f); };
    const auto rounded = [](float a, float b) { return float(double(a) - double(b)); };
    std::vector<std::pair<std::string, const Kernels*>> setups;
    for (const IsaKernels& isa : isaLevels()) {
        setups.emplace_back(std::string(isa.name) + " wide", isa.wide);
        setups.emplace_back(std::string(isa.name) + " scalar", isa.scalar);
    }
    for (const bool indexed : {false, true})
        for (const auto& [name, k] : setups) {
            TriList tris;
            setupTriangles(*k, ptrs, indexed ? identity.data() : nullptr, 0, triangles,
                           {64, 64, 0, kVaryings}, tris);
            tris.link();
            ASSERT_EQ(tris.size(), triangles);
            constexpr int n = kVaryings;
            size_t swapped = 0, subnormal = 0;
            for (size_t t = 0; t < triangles; ++t) {
                const auto vary = [&](int q, int c) {
                    return planes[kOutVaryings + q][3 * t + size_t(c)];
                };
                // The record's vertex 1 is the triangle's 1 or (wound the other way) its 2.
                bool inOrder = true;
                for (int q = 0; q < kVaryings; ++q)
                    inOrder = inOrder && bits(tris[t].varyings[n + q]) ==
                                             bits(rounded(vary(q, 1), vary(q, 0)));
                const int one = inOrder ? 1 : 2;
                swapped += one == 2;
                for (int q = 0; q < kVaryings; ++q) {
                    const float d1 = rounded(vary(q, one), vary(q, 0));
                    const float d2 = rounded(vary(q, 3 - one), vary(q, 0));
                    subnormal += std::fpclassify(d1) == FP_SUBNORMAL;
                    ASSERT_EQ(bits(tris[t].varyings[q]), bits(vary(q, 0))) << t << " " << q;
                    ASSERT_EQ(bits(tris[t].varyings[n + q]), bits(d1))
                        << "triangle " << t << " varying " << q << ": " << vary(q, one) << " - "
                        << vary(q, 0) << " (" << name << ", indexed=" << indexed << ")";
                    ASSERT_EQ(bits(tris[t].varyings[2 * n + q]), bits(d2))
                        << "triangle " << t << " varying " << q << ": " << vary(q, 3 - one) << " - "
                        << vary(q, 0) << " (" << name << ", indexed=" << indexed << ")";
                }
            }
            EXPECT_EQ(swapped, triangles / 2) << "half the triangles are wound the other way";
            EXPECT_GT(subnormal, 0u) << "some differences are subnormal";
        }
}

} // namespace
} // namespace gz
