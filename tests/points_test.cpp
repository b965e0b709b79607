// points_test.cpp — GZ_POINTS: each vertex covers the one pixel whose square holds its window
// position (row 0 at the top), clipped to the view volume and the frame, depth-tested and
// written like a fragment, lit as a vertex in either shade model; every backend bit for bit,
// and against the reference.
#include "scenes.h"

#include <gtest/gtest.h>

#include <random>

namespace {

using namespace gztest;

constexpr int kW = 12, kH = 8;

// A frame where object (x, y) is window (x, kH - y): orthographic 0..kW, 0..kH.
void pixelFrame(gz::Gz& gz) {
    gz.initFrameSize(kW, kH, gz::PixelFormat::Rgba32F);
    gz.clearColor({0.25f, 0.25f, 0.25f, 1});
    gz.clear();
    gz.orthographic(0, kW, 0, kH, -1, 1);
}

// The object position of window position (wx, wy).
glm::vec3 at(float wx, float wy, float z = 0) { return {wx, float(kH) - wy, z}; }

TEST(Points, EachPointAtAPixelCenterLightsExactlyItsPixel) {
    gz::Gz gz;
    pixelFrame(gz);
    struct P {
        int x, y;
        glm::vec4 c;
    };
    const P points[] = {{0, 0, {1, 0, 0, 1}},           // top-left corner: row 0 is the top row
                        {kW - 1, 0, {0, 1, 0, 1}},      // top-right
                        {0, kH - 1, {0, 0, 1, 1}},      // bottom-left
                        {kW - 1, kH - 1, {1, 1, 0, 1}}, // bottom-right
                        {5, 3, {0.5f, 0.75f, 0.125f, 0.5f}}};
    gz.begin(gz::GZ_POINTS);
    for (const P& p : points) {
        gz.addVertex(at(p.x + 0.5f, p.y + 0.5f));
        gz.addColor(p.c);
    }
    gz.end();
    const gz::Image img = gz.toImage();
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            glm::vec4 expected{0.25f, 0.25f, 0.25f, 1};
            for (const P& p : points)
                if (p.x == x && p.y == y) expected = p.c;
            const float* px = img.pixel(x, y);
            EXPECT_EQ(glm::vec4(px[0], px[1], px[2], px[3]), expected) << x << "," << y;
        }
    EXPECT_EQ(gz.stats().points, 5u);
    EXPECT_EQ(gz.stats().fragments, 5u);
    EXPECT_EQ(gz.stats().triangles, 0u);
}

TEST(Points, APointCoversThePixelWhoseSquareHoldsIt) {
    // Anywhere in [x, x+1) x [y, y+1): corners and near-edges of pixel (4, 2).
    for (glm::vec2 w : {glm::vec2(4.f, 2.f), glm::vec2(4.999f, 2.f), glm::vec2(4.f, 2.999f),
                        glm::vec2(4.999f, 2.999f), glm::vec2(4.25f, 2.75f)}) {
        gz::Gz gz;
        pixelFrame(gz);
        gz.begin(gz::GZ_POINTS);
        gz.addColor({1, 0, 0, 1});
        gz.addVertex(at(w.x, w.y));
        gz.end();
        const gz::Image img = gz.toImage();
        int lit = 0;
        for (int y = 0; y < kH; ++y)
            for (int x = 0; x < kW; ++x)
                if (img.pixel(x, y)[0] == 1.f) {
                    ++lit;
                    EXPECT_EQ(x, 4) << w.x << "," << w.y;
                    EXPECT_EQ(y, 2) << w.x << "," << w.y;
                }
        EXPECT_EQ(lit, 1) << w.x << "," << w.y;
    }
}

TEST(Points, OutsideTheViewVolumeOrTheFrameThereIsNoPoint) {
    gz::Gz gz;
    pixelFrame(gz);
    gz.begin(gz::GZ_POINTS);
    gz.addColor({1, 0, 0, 1});
    gz.addVertex(at(3.5f, 3.5f, 1.5f));  // beyond near (z > 1 in eye space means z_ndc < -1)
    gz.addVertex(at(4.5f, 3.5f, -1.5f)); // beyond far
    gz.addVertex(at(-0.5f, 3.5f));       // left of the frame
    gz.addVertex(at(kW + 0.f, 3.5f));    // x = right edge: pixel kW, outside
    gz.addVertex(at(3.5f, kH + 0.f));    // window y = kH: outside
    gz.addVertex(at(3.5f, -0.25f));      // above the top
    gz.addVertex({NAN, 2, 0});           // not a position
    gz.end();
    const gz::Image img = gz.toImage();
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) EXPECT_EQ(img.pixel(x, y)[0], 0.25f) << x << "," << y;
    EXPECT_EQ(gz.stats().points, 7u);
    EXPECT_EQ(gz.stats().fragments, 0u);
    // Just inside the near and far planes it is drawn.
    gz.begin(gz::GZ_POINTS);
    gz.addColor({1, 0, 0, 1});
    gz.addVertex(at(3.5f, 3.5f, 1.f));
    gz.addVertex(at(4.5f, 3.5f, -1.f));
    gz.end();
    const gz::Image inside = gz.toImage();
    EXPECT_EQ(inside.pixel(3, 3)[0], 1.f);
    EXPECT_EQ(inside.pixel(4, 3)[0], 1.f);
}

TEST(Points, DepthTestedAndWrittenLikeFragments) {
    for (bool depthTest : {true, false}) {
        gz::Gz gz;
        pixelFrame(gz);
        depthTest ? gz.enable(gz::GZ_DEPTH_TEST) : gz.disable(gz::GZ_DEPTH_TEST);
        gz.begin(gz::GZ_POINTS);
        // Orthographic -1..1 in z: API depth = -z_ndc = z_eye... z_obj 0.5 -> depth 0.5.
        gz.addVertex(at(2.5f, 1.5f, 0.5f)); // near, first
        gz.addColor({1, 0, 0, 1});
        gz.addVertex(at(2.5f, 1.5f, -0.5f)); // far, second
        gz.addColor({0, 1, 0, 1});
        gz.end();
        const gz::Image img = gz.toImage();
        const std::vector<float> depth = gz.depthImage();
        const float* p = img.pixel(2, 1);
        if (depthTest) {
            EXPECT_EQ(p[0], 1.f) << "the nearer point wins";
            EXPECT_EQ(depth[1 * kW + 2], 0.5f);
        } else {
            EXPECT_EQ(p[1], 1.f) << "the last point lands";
            EXPECT_EQ(depth[1 * kW + 2], -1.f) << "no depth write without the test";
        }
        // A triangle behind a point does not cover it under the test.
        gz.begin(gz::GZ_TRIANGLES);
        gz.addColor({0, 0, 1, 1});
        gz.addVertex({0, 0, 0});
        gz.addVertex({kW, 0, 0});
        gz.addVertex({0, kH * 2, 0});
        gz.end();
        const gz::Image after = gz.toImage();
        EXPECT_EQ(after.pixel(2, 1)[2], depthTest ? 0.f : 1.f);
    }
}

// Under lighting a point takes its vertex's Gouraud lighting, in either shade model: the same
// value a Gouraud triangle of three such vertices has inside.
TEST(Points, LitAsAVertexInEitherShadeModel) {
    const glm::vec3 n = glm::normalize(glm::vec3(0.3f, 0.6f, 0.8f));
    const glm::vec4 c{0.8f, 0.6f, 0.4f, 0.9f};
    const auto setup = [](gz::Gz& gz) {
        pixelFrame(gz);
        gz.enable(gz::GZ_LIGHTING);
        gz.addLight({0.2f, -0.5f, -1}, {1, 0.9f, 0.7f});
        gz.addLight({-1, 0, -0.3f}, {0.2f, 0.3f, 0.9f});
        gz.material(0.15f, 0.5f, 0.7f, 5);
    };
    gz::Gz tri;
    setup(tri);
    tri.shadeModel(gz::GZ_GOURAUD);
    tri.begin(gz::GZ_TRIANGLES);
    tri.addNormal(n);
    tri.addColor(c);
    tri.addVertex({0, 0, 0});
    tri.addVertex({kW, 0, 0});
    tri.addVertex({0, kH * 2, 0});
    tri.end();
    const gz::Image lit = tri.toImage();
    const float* expected = lit.pixel(2, 5);
    EXPECT_NE(expected[0], c.r) << "lighting should change the color";
    for (gz::GzShadeModel model : {gz::GZ_GOURAUD, gz::GZ_PHONG}) {
        gz::Gz gz;
        setup(gz);
        gz.shadeModel(model);
        gz.begin(gz::GZ_POINTS);
        gz.addNormal(n);
        gz.addColor(c);
        gz.addVertex(at(2.5f, 5.5f));
        gz.end();
        const gz::Image img = gz.toImage();
        for (int k = 0; k < 4; ++k) EXPECT_EQ(img.pixel(2, 5)[k], expected[k]) << model << " " << k;
        EXPECT_EQ(gz.stats().lit, 0u) << "no per-fragment lighting for points";
    }
}

// A cloud of points, some sharing pixels, some outside the volume.
SceneSpec pointScene(uint32_t seed, bool perspective, bool lighting, bool phong, bool depth) {
    SceneSpec s;
    s.width = 131;
    s.height = 77;
    s.clearColor = {0.2f, 0.1f, 0.3f, 0.5f};
    DrawSpec d;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.f, 1.f), c(0.f, 1.f);
    for (int i = 0; i < 6000; ++i)
        d.mesh.addVertex(2.5f * u(rng), 2.5f * u(rng), 2.5f * u(rng), u(rng), u(rng), u(rng),
                         c(rng), c(rng), c(rng), c(rng));
    d.mesh.primitive = gz::Primitive::Points;
    d.perspective = perspective;
    d.lighting = lighting;
    d.phong = phong;
    d.depthTest = depth;
    d.lights = {{{0.3f, -1, 0.2f}, {1, 0.9f, 0.8f}}, {{-1, 0.5f, -0.5f}, {0.2f, 0.4f, 1}}};
    d.kA = 0.2f, d.kD = 0.5f, d.kS = 0.7f, d.s = 20;
    if (perspective)
        d.transforms = {lookAt({0.5f, 0.3f, 3.f}, {0, 0, 0}, {0, 1, 0}),
                        gztest::perspective(70, 131.f / 77.f, 0.5f, 6)};
    else
        d.transforms = {lookAt({1, 2, 5}, {0, 0, 0}, {0, 1, 0}),
                        orthographic(-3.f, 3.f, -2, 2, 3, 7)};
    s.draws.push_back(std::move(d));
    return s;
}

TEST(Points, EveryBackendBitForBitAndTheReference) {
    uint32_t seed = 1;
    for (bool perspective : {false, true})
        for (int mode = 0; mode < 3; ++mode)
            for (bool depth : {true, false}) {
                const SceneSpec s = pointScene(seed++, perspective, mode > 0, mode == 2, depth);
                const gzref::Image ref = renderReference(s);
                size_t covered = 0;
                for (size_t p = 0; p < ref.depth.size(); ++p)
                    covered += ref.rgba[4 * p] != double(0.2f);
                EXPECT_GT(covered, 2000u);
                const std::string what = std::string(perspective ? "persp" : "ortho") + " mode" +
                                         std::to_string(mode) + (depth ? " depth" : "");
                gz::Image first;
                for (const gz::Options& o : allBackends()) {
                    const gz::Image img = renderGz(s, o);
                    const Agreement a = compare(img, ref);
                    // Points sit at random positions, a pixel edge within float rounding of
                    // one is unlikely: every pixel within one 8-bit step, at most 2 not.
                    EXPECT_LE(a.offByMoreThanOne, 2u) << what << " " << describe(o);
                    if (o.backend == gz::Backend::Scalar) {
                        EXPECT_TRUE(sameBits(first, img)) << what << " " << describe(o);
                    }
                    first = img;
                }
            }
}

TEST(Points, IndexedPointMeshesDrawTheirIndexedVertices) {
    SceneSpec s = pointScene(99, false, true, false, true);
    SceneSpec indexed = s;
    gz::Mesh& m = indexed.draws[0].mesh;
    // Every point twice, through indices, in reverse: the depth test makes order irrelevant
    // except for equal depths, and each pair is one point drawn twice.
    m.indices.clear();
    for (uint32_t i = uint32_t(m.vertexCount()); i-- > 0;)
        m.indices.push_back(i), m.indices.push_back(i);
    EXPECT_TRUE(sameBits(renderGz(s, {}), renderGz(indexed, {})));
    gz::FrameStats stats;
    renderGz(indexed, {}, nullptr, &stats);
    EXPECT_EQ(stats.points, 2 * s.draws[0].mesh.vertexCount());
}

} // namespace
