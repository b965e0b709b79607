// Whole images: both backends bit for bit, both against the textbook reference, thread counts,
// and the seed's four teapot images.
#include "io/tris.h"
#include "pipeline/limits.h"
#include "scenes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

namespace {

using namespace gztest;

// The agreement both backends must reach with the reference. The kernels compute in float (with
// a polynomial pow, good to ~1e-7 relative), the reference in double: saved 8-bit values differ
// by one step where a value lies near a rounding boundary, so a difference of 1/255 is allowed
// everywhere. Larger differences are allowed only where the reference marks a pixel `close`
// (its center within two snapping steps of an edge, or a depth test between depths within
// 1e-5): there the float and double renderers may pick different triangles, and then the
// colors differ by anything. Those pixels may be at most 0.1% of the frame.
constexpr double kMaxFractionOffByMoreThanOne = 0.001;

Agreement expectAgreesWithReference(const gz::Image& img, const gzref::Image& ref,
                                    const std::string& what) {
    const Agreement a = compare(img, ref);
    EXPECT_EQ(a.offAndNotClose, 0u)
        << what << ": " << a.offAndNotClose
        << " pixels differ by more than 1/255 where the reference decides with a margin";
    EXPECT_LE(double(a.offByMoreThanOne), kMaxFractionOffByMoreThanOne * double(a.pixels))
        << what << ": " << a.offByMoreThanOne << " of " << a.pixels
        << " pixels differ by more than 1/255 (max " << a.maxDifference << ", PSNR " << a.psnr
        << ")";
    ::testing::Test::RecordProperty(what + "_psnr", std::to_string(a.psnr));
    std::printf("%-28s PSNR %6.2f dB, %zu px off by >1/255, max %d (%zu px close)\n", what.c_str(),
                a.psnr, a.offByMoreThanOne, a.maxDifference, a.close);
    return a;
}

// Every ISA level's simd and scalar images are bit-identical; each agrees with the reference.
// Returns, per backend of allBackends(), the pixels off by more than 1/255.
std::vector<size_t> checkScene(const SceneSpec& scene, const std::string& what, size_t minCovered) {
    const gzref::Image ref = renderReference(scene);
    size_t covered = 0;
    const glm::vec4& clear = scene.clearColor;
    for (size_t p = 0; p < ref.depth.size(); ++p)
        covered += ref.rgba[4 * p] != clear.r || ref.rgba[4 * p + 1] != clear.g ||
                   ref.rgba[4 * p + 2] != clear.b || ref.rgba[4 * p + 3] != clear.a;
    EXPECT_GE(covered, minCovered) << what << ": the scene should cover the frame";
    const std::vector<gz::Options> backends = allBackends();
    std::vector<gz::Image> images;
    std::vector<size_t> off;
    for (const gz::Options& o : backends) {
        images.push_back(renderGz(scene, o));
        off.push_back(expectAgreesWithReference(images.back(), ref, what + " " + describe(o))
                          .offByMoreThanOne);
    }
    for (size_t i = 0; i + 1 < backends.size(); i += 2) // pairs: simd, scalar of one ISA
        EXPECT_TRUE(sameBits(images[i], images[i + 1]))
            << what << ": " << describe(backends[i]) << " and " << describe(backends[i + 1])
            << " differ";
    return off;
}

const gz::Mesh& teapot() {
    static const gz::Mesh mesh = gz::loadTris(GZ_DATA_DIR "/teapot.tris");
    return mesh;
}

// The README's figure: every pixel of all four images is within one 8-bit step of the reference.
TEST(SeedScene, FourTeapotsMatchAcrossBackendsAndReference) {
    for (bool phong : {false, true})
        for (int image : {1, 2}) {
            const std::string what =
                std::string(phong ? "Phong" : "Gouraud") + std::to_string(image);
            const std::vector<size_t> off =
                checkScene(seedScene(teapot(), phong, image), what, 10000);
            for (size_t b = 0; b < off.size(); ++b)
                EXPECT_EQ(off[b], 0u) << what << " " << describe(allBackends()[b]);
        }
}

TEST(SeedScene, PhongAndGouraudCoverTheSamePixelsButShadeThemDifferently) {
    for (int image : {1, 2}) {
        std::vector<float> depthG, depthP;
        const gz::Image g = renderGz(seedScene(teapot(), false, image), {}, &depthG);
        const gz::Image p = renderGz(seedScene(teapot(), true, image), {}, &depthP);
        EXPECT_EQ(depthG, depthP) << "image " << image << ": same geometry, same depth";
        size_t differ = 0;
        for (size_t i = 0; i < g.data().size(); ++i)
            differ += std::abs(gz::toUnorm8(g.data()[i]) - gz::toUnorm8(p.data()[i])) > 2;
        EXPECT_GT(differ, 1000u) << "image " << image;
    }
}

SceneSpec randomScene(uint32_t seed, bool perspective, bool lighting, bool phong, bool depth) {
    SceneSpec s;
    s.width = 157; // neither a multiple of the tile nor of the stamp
    s.height = 83;
    s.clearColor = {0.2f, 0.1f, 0.3f, 0.5f};
    DrawSpec d;
    d.mesh = randomMesh(seed, 400, 2.5f);
    d.perspective = perspective;
    d.lighting = lighting;
    d.phong = phong;
    d.depthTest = depth;
    d.lights = {{{0.3f, -1, 0.2f}, {1, 0.9f, 0.8f}}, {{-1, 0.5f, -0.5f}, {0.2f, 0.4f, 1}}};
    d.kA = 0.2f, d.kD = 0.5f, d.kS = 0.7f, d.s = 20;
    // The eye sits inside the cloud of triangles under perspective: many cross the near plane.
    if (perspective)
        d.transforms = {lookAt({0.5f, 0.3f, 2.f}, {0, 0, 0}, {0, 1, 0}),
                        gztest::perspective(70, 157.f / 83.f, 0.5f, 6), rotate(20, {0, 1, 1})};
    else
        d.transforms = {lookAt({1, 2, 5}, {0, 0, 0}, {0, 1, 0}),
                        orthographic(-3.5f, 3.5f, -2, 2, 1, 9), scale({1, 0.7f, 1.3f})};
    s.draws.push_back(std::move(d));
    return s;
}

// The README's figure: the twelve random scenes are within 1/255 of the reference on every
// pixel but one, on each backend.
TEST(RandomScenes, MatchAcrossBackendsAndReference) {
    std::vector<size_t> off(allBackends().size(), 0);
    uint32_t seed = 10;
    for (bool perspective : {false, true})
        for (int mode = 0; mode < 3; ++mode) // colors only, Gouraud, Phong
            for (bool depth : {true, false}) {
                const std::string what = std::string(perspective ? "persp" : "ortho") + " mode" +
                                         std::to_string(mode) + (depth ? " depth" : "");
                const std::vector<size_t> o = checkScene(
                    randomScene(seed++, perspective, mode > 0, mode == 2, depth), what, 3000);
                for (size_t b = 0; b < off.size(); ++b) off[b] += o[b];
            }
    for (size_t b = 0; b < off.size(); ++b)
        EXPECT_LE(off[b], 1u) << describe(allBackends()[b]) << ": pixels off by more than 1/255";
}

// An RGBA8 frame (the default) holds what 8-bit files hold: its image is the RGBA32F frame's
// image of the same rendering quantized value by value with toUnorm8, on every backend and ISA
// level. The oracle is the scalar toUnorm8 here, whatever code resolves the RGBA8 frame.
void expectRgba8IsQuantizedFloat(SceneSpec scene, const std::string& what) {
    for (const gz::Options& o : allBackends()) {
        scene.format = gz::PixelFormat::Rgba32F;
        const gz::Image floats = renderGz(scene, o);
        scene.format = gz::PixelFormat::Rgba8;
        const gz::Image bytes = renderGz(scene, o);
        ASSERT_EQ(floats.format(), gz::PixelFormat::Rgba32F);
        ASSERT_EQ(bytes.format(), gz::PixelFormat::Rgba8) << what;
        ASSERT_EQ(bytes.width(), scene.width);
        ASSERT_EQ(bytes.height(), scene.height);
        size_t differ = 0, first = 0;
        for (size_t i = 0; i < floats.data().size(); ++i)
            if (bytes.bytes()[i] != gz::toUnorm8(floats.data()[i])) first = differ++ ? first : i;
        EXPECT_EQ(differ, 0u) << what << " " << describe(o) << ": first at pixel " << first / 4
                              << " channel " << first % 4 << ": " << int(bytes.bytes()[first])
                              << " for " << floats.data()[first];
    }
}

TEST(FrameFormats, Rgba8IsTheFloatFrameQuantizedOnTheSeedScene) {
    for (bool phong : {false, true})
        for (int image : {1, 2})
            expectRgba8IsQuantizedFloat(seedScene(teapot(), phong, image),
                                        std::string(phong ? "Phong" : "Gouraud") +
                                            std::to_string(image));
}

// The random scenes of every mode; then sparse ones, whose untouched tiles hold the clear color
// lazily (resolved from the clear value, not from a tile's planes), with a clear color outside
// [0, 1] and between two 8-bit steps.
TEST(FrameFormats, Rgba8IsTheFloatFrameQuantizedOnRandomScenes) {
    uint32_t seed = 40;
    for (bool perspective : {false, true})
        for (int mode = 0; mode < 3; ++mode)
            for (bool depth : {true, false}) {
                const uint32_t s = seed++;
                expectRgba8IsQuantizedFloat(randomScene(s, perspective, mode > 0, mode == 2, depth),
                                            "random " + std::to_string(s));
            }
    for (int mode = 0; mode < 3; ++mode) {
        SceneSpec sparse = randomScene(seed++, false, mode > 0, mode == 2, true);
        sparse.width = 300, sparse.height = 200; // 5 x 4 tiles, the corners untouched
        sparse.draws[0].mesh = randomMesh(seed, 30, 0.6f);
        sparse.clearColor = {-0.25f, 0.3f, 1.7f, 0.5f};
        expectRgba8IsQuantizedFloat(sparse, "sparse mode " + std::to_string(mode));
        sparse.format = gz::PixelFormat::Rgba8;
        const gz::Image img = renderGz(sparse, {});
        for (auto [x, y] : {std::pair{0, 0}, {299, 0}, {0, 199}, {299, 199}})
            EXPECT_EQ(std::vector<uint8_t>(img.pixel8(x, y), img.pixel8(x, y) + 4),
                      (std::vector<uint8_t>{0, 77, 255, 128}))
                << "corner " << x << "," << y << " holds the clear color";
    }
}

// The CPU time in ns each thread of this process has run, by thread id (Linux schedstat); empty
// where the kernel does not keep it.
std::map<long, uint64_t> threadCpuTimes() {
    std::map<long, uint64_t> times;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator("/proc/self/task", ec)) {
        std::ifstream in(e.path() / "schedstat");
        uint64_t ns = 0;
        if (in >> ns) times[std::stol(e.path().filename().string())] = ns;
    }
    return times;
}

// Threads that ran between two readings (new ones count when they ran at all).
int threadsThatRan(const std::map<long, uint64_t>& before, const std::map<long, uint64_t>& after) {
    int ran = 0;
    for (const auto& [tid, ns] : after) {
        const auto it = before.find(tid);
        ran += ns > (it == before.end() ? 0 : it->second);
    }
    return ran;
}

// The same bits on 1, 2, 3 and 8 threads. Counts beyond the hardware's are clamped to it unless
// oversubscribed, so on a 2-core machine 3 and 8 run only oversubscribed; the test checks that
// they do, from the CPU time of this process's threads: at least N threads ran while one Gz of
// N threads rendered (a frame of 60 tiles, so that every thread finds tiles to take; rendered
// up to 20 times, since oneTBB starts its workers as the work asks for them).
TEST(Threads, ImageDoesNotDependOnThreadCount) {
    SceneSpec scene = randomScene(99, true, true, true, true);
    scene.width *= 4, scene.height *= 4; // 628 x 332: 10 x 6 tiles
    gz::Options one;
    one.threads = 1;
    const gz::Image base = renderGz(scene, one);
    const bool observable = !threadCpuTimes().empty();
    for (int threads : {1, 2, 3, 8}) {
        gz::Options o;
        o.threads = threads;
        o.oversubscribe = true;
        gz::Gz gz(o);
        EXPECT_EQ(gz.threads(), threads);
        int ran = 0, renderings = 0;
        for (; renderings < 20 && ran < threads; ++renderings) {
            const auto before = threadCpuTimes();
            drawScene(gz, scene);
            ran = std::max(ran, threadsThatRan(before, threadCpuTimes()));
        }
        std::printf("%d threads: %d ran (in %d renderings)\n", threads, ran, renderings);
        if (observable) {
            EXPECT_GE(ran, threads) << "threads that rendered";
        }
        EXPECT_TRUE(sameBits(base, gz.toImage())) << threads << " threads";
    }
    if (!observable) GTEST_SKIP() << "no /proc/self/task/*/schedstat: thread counts not checked";
}

// Without oversubscription a request is clamped to the hardware's threads; 0 asks for all.
TEST(Threads, CountsAreClampedToTheHardware) {
    const int hardware = std::max(1, int(std::thread::hardware_concurrency()));
    for (int requested : {0, 1, 2, 3, 8, 1000}) {
        gz::Options o;
        o.threads = requested;
        EXPECT_EQ(gz::Gz(o).threads(), requested == 0 ? hardware : std::min(requested, hardware))
            << requested;
    }
    gz::Options all;
    all.oversubscribe = true;
    EXPECT_EQ(gz::Gz(all).threads(), hardware) << "0 with oversubscribe: the hardware's";
}

TEST(Draws, IndexedMeshRendersLikeItsExpansion) {
    SceneSpec a = randomScene(5, true, true, false, true);
    gz::Mesh& m = a.draws[0].mesh;
    // Index the triangles in reverse order of their vertices' storage.
    gz::Mesh indexed;
    const size_t n = m.vertexCount();
    for (size_t i = n; i-- > 0;)
        indexed.addVertex(m.x[i], m.y[i], m.z[i], m.nx[i], m.ny[i], m.nz[i], m.r[i], m.g[i], m.b[i],
                          m.a[i]);
    for (size_t i = 0; i < n; ++i) indexed.indices.push_back(uint32_t(n - 1 - i));
    SceneSpec b = a;
    b.draws[0].mesh = indexed;
    EXPECT_TRUE(sameBits(renderGz(a, {}), renderGz(b, {})));
}

TEST(Draws, ImmediateModeEqualsDrawMesh) {
    const SceneSpec scene = randomScene(6, false, true, true, true);
    const gz::Mesh& m = scene.draws[0].mesh;
    const gz::Image expected = renderGz(scene, {});
    SceneSpec empty = scene;
    empty.draws[0].mesh = gz::Mesh{};
    gz::Gz gz;
    gz.initFrameSize(scene.width, scene.height, scene.format);
    gz.clearColor(scene.clearColor);
    gz.clear();
    const DrawSpec& d = scene.draws[0];
    for (const Transform& t : d.transforms) apply(gz, t);
    for (const LightSpec& l : d.lights) gz.addLight(l.direction, l.color);
    gz.material(d.kA, d.kD, d.kS, d.s);
    gz.shadeModel(gz::GZ_PHONG);
    gz.enable(gz::GZ_LIGHTING | gz::GZ_DEPTH_TEST);
    gz.begin(gz::GZ_TRIANGLES);
    for (size_t i = 0; i < m.vertexCount(); ++i) {
        gz.addNormal({m.nx[i], m.ny[i], m.nz[i]});
        gz.addColor({m.r[i], m.g[i], m.b[i], m.a[i]});
        gz.addVertex({m.x[i], m.y[i], m.z[i]});
    }
    gz.end();
    EXPECT_TRUE(sameBits(expected, gz.toImage()));
}

// Phong lighting waits until the end of each tile's pass (raster.inl): in the meantime a pixel
// holds its pending fragment's barycentrics and triangle in its color planes. Draws of every
// mode and of different lights and materials, with and without the depth test, all over the
// same tiles: a pending fragment overwritten by a Color or Gouraud one must not be lit, one
// overwritten by another draw's Phong fragment must be lit with that draw's lights and material.
TEST(Deferred, MixedDrawsInOneTileMatchAcrossBackendsAndReference) {
    for (bool perspective : {false, true}) {
        SceneSpec s = randomScene(40 + perspective, perspective, true, true, true);
        const DrawSpec base = s.draws[0]; // lookAt resets the model matrix: each draw's own
        const auto add = [&](uint32_t seed, int triangles, bool lighting, bool phong, bool depth) {
            DrawSpec d = base;
            d.mesh = randomMesh(seed, triangles, 2.5f);
            d.lighting = lighting, d.phong = phong, d.depthTest = depth;
            d.lights = {{{0.f, 0.2f, -1}, {0.9f, 0.3f, 0.5f}}};
            d.kA = 0.3f, d.kD = 0.6f, d.kS = 0.4f, d.s = 2.5f;
            s.draws.push_back(std::move(d));
        };
        s.draws[0].mesh = randomMesh(50, 150, 2.5f); // Phong, the first lights and material
        add(51, 150, false, false, true);            // colors only
        add(52, 150, true, true, true);              // Phong, other lights and material
        add(53, 150, true, false, true);             // Gouraud
        add(54, 60, true, true, false);              // Phong without the depth test
        add(55, 40, false, false, false);            // colors only without the depth test
        checkScene(s, std::string("mixed ") + (perspective ? "persp" : "ortho"), 3000);
        // Deferring changes no bit: each draw rendered (and lit) before the next is submitted
        // gives the same image.
        SceneSpec eager = s;
        eager.finishEachDraw = true;
        for (const gz::Options& o : allBackends())
            EXPECT_TRUE(sameBits(renderGz(s, o), renderGz(eager, o))) << describe(o);
    }
}

// Only fragments still visible at the end are lit: on a cloud of 400 overlapping triangles, one
// per covered pixel (the depth buffer tells which pixels were covered), at every width, while
// more fragments than that are written. Gouraud lights no fragment; a Color draw over the whole
// frame leaves none to light.
TEST(Deferred, HiddenFragmentsAreNotLit) {
    for (const gz::Options& o : allBackends()) {
        const SceneSpec phong = randomScene(60, true, true, true, true);
        std::vector<float> depth;
        gz::FrameStats st;
        renderGz(phong, o, &depth, &st);
        const auto covered = uint64_t(std::count_if(
            depth.begin(), depth.end(), [&](float d) { return d != phong.clearDepth; }));
        EXPECT_GT(covered, 3000u) << describe(o);
        EXPECT_EQ(st.lit, covered) << describe(o);
        EXPECT_GT(st.fragments, covered + covered / 4) << describe(o) << ": the scene overdraws";

        renderGz(randomScene(60, true, true, false, true), o, nullptr, &st);
        EXPECT_EQ(st.lit, 0u) << describe(o) << ": Gouraud lights vertices";

        SceneSpec covering = phong;
        DrawSpec cover = phong.draws[0];
        cover.lighting = false, cover.depthTest = false;
        cover.transforms = {lookAt({0, 0, 0}, {0, 0, -1}, {0, 1, 0}), // NDC: identity view
                            orthographic(-1, 1, -1, 1, -1, 1)};       // and projection
        cover.perspective = false;
        cover.mesh = gz::Mesh{};
        const float xs[6] = {-1, 1, 1, -1, 1, -1}, ys[6] = {-1, -1, 1, -1, 1, 1};
        for (int i = 0; i < 6; ++i)
            cover.mesh.addVertex(xs[i], ys[i], 0, 0, 0, 1, 0.5f, 0.5f, 0.5f, 1);
        covering.draws.push_back(cover);
        const gz::Image img = renderGz(covering, o, nullptr, &st);
        EXPECT_EQ(st.lit, 0u) << describe(o) << ": every Phong fragment is overwritten";
        EXPECT_EQ(img.pixel(0, 0)[0], 0.5f);
        EXPECT_EQ(img.pixel(156, 82)[1], 0.5f);
    }
}

// More triangles than the engine keeps pending (limits::kMaxPendingTriangles): one draw of 2.5
// times the limit, and four draws of half the limit and one. A draw renders the pending
// triangles once its setup of a block of up to the limit leaves at least that many pending
// (some are culled, so not always after the first block): in the middle of the one draw and
// after the third of the four. Without the depth test the last triangle drawn over a pixel must
// still win: as in the reference for the one draw, and for the four as when each is rendered
// before the next is submitted. That the rendering in between ran shows in the same draws lit
// per fragment under the depth test: each rendering of the pending triangles lights the
// fragments visible then, so with one in between more are lit than there are covered pixels
// (without one exactly as many, Deferred.HiddenFragmentsAreNotLit).
TEST(Draws, ManyDrawsPastThePendingLimitKeepSubmissionOrder) {
    constexpr size_t kLimit = size_t(gz::limits::kMaxPendingTriangles);
    for (const bool oneDraw : {true, false}) {
        SceneSpec s = randomScene(7, false, false, false, false);
        DrawSpec d = s.draws[0];
        d.transforms = {lookAt({1, 2, 5}, {0, 0, 0}, {0, 1, 0}), // small triangles, so the
                        orthographic(-3.5f, 3.5f, -2, 2, 1, 9),  // reference keeps up
                        scale({0.15f, 0.105f, 0.195f})};
        s.draws.clear();
        size_t triangles = 0;
        for (int i = 0; i < (oneDraw ? 1 : 4); ++i) {
            const size_t n = oneDraw ? kLimit * 5 / 2 : kLimit / 2 + 1;
            d.mesh = randomMesh(uint32_t(8 + i), int(n), 16.f);
            s.draws.push_back(d);
            triangles += n;
        }
        const std::string what = oneDraw ? "2.5x pending, one draw" : "2x pending, 4 draws";
        const gz::Image img = renderGz(s, {});
        if (oneDraw) {
            expectAgreesWithReference(img, renderReference(s), what);
        } else {
            SceneSpec eager = s;
            eager.finishEachDraw = true;
            EXPECT_TRUE(sameBits(img, renderGz(eager, {}))) << what;
        }

        for (DrawSpec& p : s.draws) p.lighting = p.phong = p.depthTest = true;
        std::vector<float> depth;
        gz::FrameStats st;
        renderGz(s, {}, &depth, &st);
        const auto covered = uint64_t(
            std::count_if(depth.begin(), depth.end(), [&](float z) { return z != s.clearDepth; }));
        EXPECT_EQ(st.triangles, triangles) << what;
        EXPECT_GT(covered, 5000u) << what;
        EXPECT_GT(st.lit, covered) << what << ": no rendering before the end";
    }
}

} // namespace

namespace {

// A quad in NDC [x0,x1]x[y0,y1] at depth z (identity matrices, orthographic), one color.
gz::Mesh quad(float x0, float y0, float x1, float y1, float z, float r, float g, float b) {
    gz::Mesh m;
    const float xs[6] = {x0, x1, x1, x0, x1, x0}, ys[6] = {y0, y0, y1, y0, y1, y1};
    for (int i = 0; i < 6; ++i) m.addVertex(xs[i], ys[i], z, 0, 0, 1, r, g, b, 1);
    return m;
}

} // namespace

// Clears are lazy per tile: partial clears must still act on every tile, touched or not.
TEST(Clears, PartialClearsActOnEveryTileDrawnOrNot) {
    for (const gz::Options& o : gztest::allBackends()) {
        gz::Gz gz(o);
        gz.initFrameSize(200, 150, gz::PixelFormat::Rgba32F); // 4x3 tiles
        gz.enable(gz::GZ_DEPTH_TEST);
        gz.clearColor({0.1f, 0.2f, 0.3f, 1});
        gz.clear();
        // A: the left half, near (API depth = -z_ndc = 0.5).
        gz.drawMesh(quad(-1, -1, 0, 1, -0.5f, 1, 0, 0));
        gz.clear(gz::GZ_DEPTH_BUFFER); // depth only: A's color stays, its depth goes
        // B: the whole frame, farther than A was (depth -0.5): it passes everywhere now.
        gz.drawMesh(quad(-1, -1, 1, 0, 0.5f, 0, 1, 0)); // bottom half only
        const gz::Image img = gz.toImage();
        const std::vector<float> depth = gz.depthImage();
        auto at = [&](int x, int y) { return img.pixel(x, y); };
        // Top-left: A's red (color kept through the depth-only clear).
        EXPECT_EQ(at(10, 10)[0], 1.f) << gztest::describe(o);
        // Top-right: the clear color (never drawn), depth the clear depth -1.
        EXPECT_EQ(at(190, 10)[2], 0.3f);
        EXPECT_EQ(depth[10 * 200 + 190], -1.f);
        // Top-left depth: cleared to -1 after A.
        EXPECT_EQ(depth[10 * 200 + 10], -1.f);
        // Bottom: B's green over A and over the clear color.
        EXPECT_EQ(at(10, 140)[1], 1.f);
        EXPECT_EQ(at(190, 140)[1], 1.f);
        EXPECT_EQ(depth[140 * 200 + 190], -0.5f);

        // A color-only clear keeps the depth: C at B's depth (not strictly nearer) is rejected.
        gz.clearColor({0, 0, 0, 1});
        gz.clear(gz::GZ_COLOR_BUFFER);
        gz.drawMesh(quad(-1, -1, 1, 1, 0.5f, 0, 0, 1));
        const gz::Image img2 = gz.toImage();
        EXPECT_EQ(img2.pixel(10, 140)[2], 0.f) << "bottom: C is not nearer than B's depth";
        EXPECT_EQ(img2.pixel(10, 10)[2], 1.f) << "top: depth -1 there, C lands";
    }
}
