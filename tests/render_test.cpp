// Whole images: both backends bit for bit, both against the textbook reference, thread counts,
// and the seed's four teapot images.
#include "scenes.h"
#include "tris.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

namespace {

using namespace gztest;

// The agreement both backends must reach with the reference. The kernels compute in float (with
// a polynomial pow, good to ~1e-7 relative), the reference in double: saved 8-bit values differ
// by one step where a value lies near a rounding boundary, so a difference of 1/255 is allowed
// everywhere. Larger differences are allowed on at most 0.1% of the pixels: where a pixel center
// lies within float rounding of an edge or two surfaces lie within float rounding in depth,
// the two renderers may pick different triangles.
constexpr double kMaxFractionOffByMoreThanOne = 0.001;

void expectAgreesWithReference(const gz::Image& img, const gzref::Image& ref,
                               const std::string& what) {
    const Agreement a = compare(img, ref);
    EXPECT_LE(double(a.offByMoreThanOne), kMaxFractionOffByMoreThanOne * double(a.pixels))
        << what << ": " << a.offByMoreThanOne << " of " << a.pixels
        << " pixels differ by more than 1/255 (max " << a.maxDifference << ", PSNR " << a.psnr
        << ")";
    ::testing::Test::RecordProperty(what + "_psnr", std::to_string(a.psnr));
    std::printf("%-28s PSNR %6.2f dB, %zu px off by >1/255, max %d\n", what.c_str(), a.psnr,
                a.offByMoreThanOne, a.maxDifference);
}

// Every ISA level's simd and scalar images are bit-identical; each agrees with the reference.
void checkScene(const SceneSpec& scene, const std::string& what, size_t minCovered) {
    const gzref::Image ref = renderReference(scene);
    size_t covered = 0;
    const glm::vec4& clear = scene.clearColor;
    for (size_t p = 0; p < ref.depth.size(); ++p)
        covered += ref.rgba[4 * p] != clear.r || ref.rgba[4 * p + 1] != clear.g ||
                   ref.rgba[4 * p + 2] != clear.b || ref.rgba[4 * p + 3] != clear.a;
    EXPECT_GE(covered, minCovered) << what << ": the scene should cover the frame";
    const std::vector<gz::Options> backends = allBackends();
    std::vector<gz::Image> images;
    for (const gz::Options& o : backends) {
        images.push_back(renderGz(scene, o));
        expectAgreesWithReference(images.back(), ref, what + " " + describe(o));
    }
    for (size_t i = 0; i + 1 < backends.size(); i += 2) // pairs: simd, scalar of one ISA
        EXPECT_TRUE(sameBits(images[i], images[i + 1]))
            << what << ": " << describe(backends[i]) << " and " << describe(backends[i + 1])
            << " differ";
}

const gz::Mesh& teapot() {
    static const gz::Mesh mesh = gz::loadTris(GZ_DATA_DIR "/teapot.tris");
    return mesh;
}

TEST(SeedScene, FourTeapotsMatchAcrossBackendsAndReference) {
    for (bool phong : {false, true})
        for (int image : {1, 2})
            checkScene(seedScene(teapot(), phong, image),
                       std::string(phong ? "Phong" : "Gouraud") + std::to_string(image), 10000);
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
        d.transforms = [](gz::Gz& gz) {
            gz.lookAt({0.5f, 0.3f, 2.f}, {0, 0, 0}, {0, 1, 0});
            gz.perspective(70, 157.f / 83.f, 0.5f, 6);
            gz.rotate(20, {0, 1, 1});
        };
    else
        d.transforms = [](gz::Gz& gz) {
            gz.lookAt({1, 2, 5}, {0, 0, 0}, {0, 1, 0});
            gz.orthographic(-3.5f, 3.5f, -2, 2, 1, 9);
            gz.scale({1, 0.7f, 1.3f});
        };
    s.draws.push_back(std::move(d));
    return s;
}

TEST(RandomScenes, MatchAcrossBackendsAndReference) {
    uint32_t seed = 10;
    for (bool perspective : {false, true})
        for (int mode = 0; mode < 3; ++mode) // colors only, Gouraud, Phong
            for (bool depth : {true, false}) {
                const std::string what = std::string(perspective ? "persp" : "ortho") + " mode" +
                                         std::to_string(mode) + (depth ? " depth" : "");
                checkScene(randomScene(seed++, perspective, mode > 0, mode == 2, depth), what,
                           3000);
            }
}

TEST(Threads, ImageDoesNotDependOnThreadCount) {
    const SceneSpec scene = randomScene(99, true, true, true, true);
    gz::Options one;
    one.threads = 1;
    const gz::Image base = renderGz(scene, one);
    for (int threads : {2, 3, 8}) {
        gz::Options o;
        o.threads = threads;
        EXPECT_TRUE(sameBits(base, renderGz(scene, o))) << threads << " threads";
    }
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
    gz.initFrameSize(scene.width, scene.height);
    gz.clearColor(scene.clearColor);
    gz.clear();
    const DrawSpec& d = scene.draws[0];
    d.transforms(gz);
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
        cover.transforms = [](gz::Gz& gz) { // NDC: the identity view and projection
            gz.lookAt({0, 0, 0}, {0, 0, -1}, {0, 1, 0});
            gz.orthographic(-1, 1, -1, 1, -1, 1);
        };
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

TEST(Draws, ManyDrawsPastThePendingLimitKeepSubmissionOrder) {
    // More triangles than the engine keeps pending, without depth test: the last one drawn over
    // a pixel must win, as in the reference.
    SceneSpec s = randomScene(7, false, false, false, false);
    s.draws[0].mesh = randomMesh(8, 70000, 2.5f);
    const gz::Image img = renderGz(s, {});
    expectAgreesWithReference(img, renderReference(s), "70k triangles");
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
        gz.initFrameSize(200, 150); // 4x3 tiles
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
