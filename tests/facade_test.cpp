// facade_test.cpp — the Gz facade's argument checks, its ISA and thread choices, and snapshots:
// each bad argument is a gz::Error with its message that leaves the state as it was.
#include <gz/gz.h>

#include "scenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

namespace gz {
namespace {

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

// `call` throws a gz::Error whose message contains `what`.
void expectError(const std::function<void()>& call, const std::string& what,
                 const std::string& context) {
    try {
        call();
        ADD_FAILURE() << context << ": no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find(what), std::string::npos)
            << context << ": " << e.what();
    }
}

using gztest::sameBits;

// A lit, depth-tested triangle over most of a 16 x 12 frame (orthographic, identity view).
Mesh triangle() {
    Mesh m;
    m.addVertex(-0.9f, -0.9f, 0, 0.3f, 0.2f, 1, 1, 0.5f, 0.25f, 1);
    m.addVertex(0.9f, -0.9f, 0.2f, -0.2f, 0.1f, 1, 0.5f, 1, 0.25f, 1);
    m.addVertex(0, 0.9f, -0.2f, 0, -0.4f, 1, 0.25f, 0.5f, 1, 1);
    return m;
}

void setUp(Gz& gz) {
    gz.initFrameSize(16, 12, PixelFormat::Rgba32F);
    gz.orthographic(-1, 1, -1, 1, -1, 1);
    gz.enable(GZ_LIGHTING | GZ_DEPTH_TEST);
    gz.shadeModel(GZ_PHONG);
    gz.addLight({0.2f, -0.5f, -1}, {1, 0.9f, 0.8f});
    gz.material(0.2f, 0.5f, 0.4f, 7);
}

Image draw(Gz& gz) {
    gz.clear();
    gz.drawMesh(triangle());
    return gz.toImage();
}

// A material with a negative or non-finite coefficient and a light with a non-finite direction
// or color are errors, and the material and lights stay as they were: the image is unchanged.
TEST(Facade, BadMaterialsAndLightsAreErrorsAndChangeNothing) {
    Gz gz;
    setUp(gz);
    const Image before = draw(gz);
    for (const float bad : {-0.5f, -kInf, kInf, kNan})
        for (int k = 0; k < 4; ++k) {
            float c[4] = {0.1f, 0.3f, 0.6f, 3};
            c[k] = bad;
            expectError([&] { gz.material(c[0], c[1], c[2], c[3]); },
                        "material coefficients must be finite and >= 0",
                        "material coefficient " + std::to_string(k) + " = " + std::to_string(bad));
        }
    for (const float bad : {kInf, -kInf, kNan})
        for (int k = 0; k < 6; ++k) {
            float v[6] = {0, -1, 0, 1, 1, 1};
            v[k] = bad;
            expectError(
                [&] {
                    gz.addLight({v[0], v[1], v[2]}, {v[3], v[4], v[5]});
                },
                "light direction and color must be finite",
                "light component " + std::to_string(k) + " = " + std::to_string(bad));
        }
    EXPECT_TRUE(sameBits(before, draw(gz)));
    gz.material(0.2f, 0.5f, 0.4f, 0); // zero is allowed
    EXPECT_FALSE(sameBits(before, draw(gz))) << "the material reaches the image";
}

// An empty orthographic volume, a perspective outside 0 < fovy < 180, aspect > 0,
// 0 < near < far, and a rotation about a zero axis are errors that keep the matrices.
TEST(Facade, BadProjectionsAndRotationsAreErrorsAndKeepTheMatrices) {
    Gz gz;
    gz.orthographic(-2, 6, -1, 3, 0.5f, 10.5f);
    gz.rotate(30, {0, 0, 1});
    const glm::dmat4 projection = gz.projectionMatrix(), model = gz.modelMatrix();
    const char* ortho = "orthographic: empty view volume";
    expectError([&] { gz.orthographic(1, 1, -1, 1, 1, 2); }, ortho, "l == r");
    expectError([&] { gz.orthographic(-1, 1, 2, 2, 1, 2); }, ortho, "b == t");
    expectError([&] { gz.orthographic(-1, 1, -1, 1, 3, 3); }, ortho, "n == f");
    const char* persp = "perspective: expected 0 < fovy < 180, aspect > 0 and 0 < near < far";
    const float cases[][4] = {
        {0, 1, 1, 10},   {180, 1, 1, 10},   {-10, 1, 1, 10}, {kNan, 1, 1, 10}, {50, 0, 1, 10},
        {50, -1, 1, 10}, {50, kNan, 1, 10}, {50, 1, 0, 10},  {50, 1, -1, 10},  {50, 1, 10, 10},
        {50, 1, 10, 5},  {50, 1, kNan, 10}, {50, 1, 1, kNan}};
    for (const auto& c : cases)
        expectError([&] { gz.perspective(c[0], c[1], c[2], c[3]); }, persp,
                    "perspective " + std::to_string(c[0]) + " " + std::to_string(c[1]) + " " +
                        std::to_string(c[2]) + " " + std::to_string(c[3]));
    expectError([&] { gz.rotate(45, {0, 0, 0}); }, "rotate: zero axis", "zero axis");
    EXPECT_EQ(gz.projectionMatrix(), projection);
    EXPECT_EQ(gz.modelMatrix(), model);
}

// Reading or clearing a frame before initFrameSize is an error, so is drawing.
TEST(Facade, FrameCallsBeforeInitFrameSizeAreErrors) {
    Gz gz;
    expectError([&] { gz.toImage(); }, "toImage before initFrameSize", "toImage");
    expectError([&] { gz.depthImage(); }, "depthImage before initFrameSize", "depthImage");
    expectError([&] { gz.clear(); }, "clear before initFrameSize", "clear");
    expectError([&] { gz.drawMesh(triangle()); }, "draw before initFrameSize", "drawMesh");
    gz.initFrameSize(3, 2);
    EXPECT_EQ(gz.toImage().width(), 3);
}

// The frame's format: RGBA8 unless initFrameSize asks for RGBA32F; toImage() returns it. A new
// frame holds the clear color, quantized in RGBA8.
TEST(Facade, TheDefaultFrameIsRgba8) {
    Gz gz;
    gz.clearColor({0.3f, -0.5f, 2.f, 0.5f});
    gz.initFrameSize(5, 3);
    const Image img = gz.toImage();
    ASSERT_EQ(img.format(), PixelFormat::Rgba8);
    ASSERT_EQ(img.width(), 5);
    ASSERT_EQ(img.height(), 3);
    // 0.3 * 255 = 76.5 -> 77, -0.5 -> 0, 2 -> 255, 127.5 -> 128.
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x)
            EXPECT_EQ(std::vector<uint8_t>(img.pixel8(x, y), img.pixel8(x, y) + 4),
                      (std::vector<uint8_t>{77, 0, 255, 128}))
                << x << "," << y;
    gz.initFrameSize(5, 3, PixelFormat::Rgba32F);
    const Image floats = gz.toImage();
    ASSERT_EQ(floats.format(), PixelFormat::Rgba32F);
    EXPECT_EQ(floats.pixel(4, 2)[1], -0.5f); // unclamped
    EXPECT_EQ(floats.pixel(4, 2)[2], 2.f);
    gz.initFrameSize(5, 3, PixelFormat::Rgba8);
    EXPECT_EQ(gz.toImage().format(), PixelFormat::Rgba8);
}

// A new format alone (the same size) is a new frame in that format, which draws as any other.
TEST(Facade, ANewFormatAloneMakesANewFrame) {
    Gz a, b;
    setUp(a);
    setUp(b); // RGBA32F, 16 x 12
    a.drawMesh(triangle());
    ASSERT_EQ(a.toImage().format(), PixelFormat::Rgba32F);
    a.initFrameSize(16, 12, PixelFormat::Rgba8);
    const Image cleared = a.toImage();
    ASSERT_EQ(cleared.format(), PixelFormat::Rgba8);
    std::vector<uint8_t> clearBytes;
    for (int p = 0; p < 16 * 12; ++p) clearBytes.insert(clearBytes.end(), {0, 0, 0, 255});
    EXPECT_EQ(cleared.bytes(), clearBytes) << "the clear color (0, 0, 0, 1) everywhere";
    a.drawMesh(triangle());
    b.drawMesh(triangle());
    const Image floats = b.toImage();
    EXPECT_EQ(a.toImage().bytes(), floats.toRgba8());
    a.initFrameSize(16, 12, PixelFormat::Rgba32F); // and back
    a.drawMesh(triangle());
    EXPECT_TRUE(sameBits(a.toImage(), floats));
}

TEST(Facade, AnUnknownPixelFormatIsAnError) {
    Gz gz;
    expectError([&] { gz.initFrameSize(4, 4, PixelFormat(2)); },
                "initFrameSize: expected the pixel format PixelFormat::Rgba8 or Rgba32F, got 2",
                "format 2");
    EXPECT_THROW(gz.toImage(), Error) << "no frame was made";
}

// Each ISA level the CPU runs is the one in use; one it does not run is an error naming it.
TEST(Facade, IsaLevels) {
    for (const Isa isa : {Isa::Baseline, Isa::Avx2, Isa::Avx512}) {
        Options o;
        o.isa = isa;
        if (isaSupported(isa)) {
            EXPECT_EQ(Gz(o).isa(), isa) << isaName(isa);
        } else {
            expectError([&] { Gz g(o); }, "this CPU cannot run the", isaName(isa));
        }
    }
    const Isa best = isaSupported(Isa::Avx512) ? Isa::Avx512
                     : isaSupported(Isa::Avx2) ? Isa::Avx2
                                               : Isa::Baseline;
    EXPECT_EQ(Gz().isa(), best);
    EXPECT_TRUE(isaSupported(Isa::Auto));
    EXPECT_TRUE(isaSupported(Isa::Baseline));
    EXPECT_STREQ(isaName(Isa::Auto), "auto");
    EXPECT_STREQ(isaName(Isa::Avx512), "avx512");
    EXPECT_STREQ(isaName(Isa::Avx2), "avx2");
    EXPECT_STREQ(isaName(Isa::Baseline), "baseline");
}

// A snapshot holds the whole context: restoring it brings back the frame, the matrices, the
// lights, the material and the state, whatever happened since; it is a copy (later calls do
// not reach it) and can be restored more than once, and into another Gz.
TEST(Facade, SnapshotAndRestore) {
    Gz gz;
    setUp(gz);
    gz.clear();
    gz.translate({0.1f, 0, 0});
    gz.drawMesh(triangle());
    const Image atSnapshot = gz.toImage();
    const glm::dmat4 model = gz.modelMatrix(), projection = gz.projectionMatrix();
    const auto snapshot = gz.snapshot();
    // What a second draw adds with the state at the snapshot.
    gz.drawMesh(triangle());
    const Image drawnTwice = gz.toImage();

    // Change everything (the frame's format too: RGBA8), then restore.
    gz.initFrameSize(5, 7);
    gz.clearColor({1, 0, 1, 1});
    gz.clear();
    gz.perspective(40, 1, 1, 10);
    gz.lookAt({1, 2, 3}, {0, 0, 0}, {0, 1, 0});
    gz.pushMatrix();
    gz.scale({2, 2, 2});
    gz.clearLights();
    gz.addLight({1, 0, 0}, {0, 1, 0});
    gz.material(0.9f, 0.1f, 0.1f, 1);
    gz.disable(GZ_LIGHTING | GZ_DEPTH_TEST);
    gz.shadeModel(GZ_GOURAUD);
    gz.restore(*snapshot);
    EXPECT_TRUE(sameBits(gz.toImage(), atSnapshot));
    EXPECT_EQ(gz.modelMatrix(), model);
    EXPECT_EQ(gz.projectionMatrix(), projection);
    gz.drawMesh(triangle()); // lights, material, shading and depth test as at the snapshot
    EXPECT_TRUE(sameBits(gz.toImage(), drawnTwice));
    EXPECT_THROW(gz.popMatrix(), Error); // the stack as at the snapshot: the push is undone

    gz.restore(*snapshot); // again
    EXPECT_TRUE(sameBits(gz.toImage(), atSnapshot));
    Gz other;
    other.restore(*snapshot);
    EXPECT_TRUE(sameBits(other.toImage(), atSnapshot));
    other.drawMesh(triangle());
    EXPECT_TRUE(sameBits(other.toImage(), drawnTwice));
}

} // namespace
} // namespace gz
