// Tests of the textbook reference renderer (tests/reference). Every expected value below was
// worked out by hand from the specification; the comments show the reasoning.
#include "reference/reference.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <set>
#include <utility>
#include <vector>

namespace {

using gzref::Draw;
using gzref::Frame;
using gzref::Image;
using gzref::Light;
using gzref::Mat4;
using gzref::Material;
using gzref::Vertex;
using RGB = std::array<double, 3>;
using RGBA = std::array<double, 4>;
using Pixel = std::pair<int, int>; // (px, py)

constexpr double kTol = 1e-12;

// --- Matrices (column-major: element (r, c) at [c*4 + r]) ---------------------------------------

Mat4 identity() {
    Mat4 m{};
    m[0] = m[5] = m[10] = m[15] = 1.0;
    return m;
}

Mat4 scaleMat(double x, double y, double z) {
    Mat4 m = identity();
    m[0] = x;
    m[5] = y;
    m[10] = z;
    return m;
}

Mat4 translateMat(double x, double y, double z) {
    Mat4 m = identity();
    m[12] = x;
    m[13] = y;
    m[14] = z;
    return m;
}

// +90 degrees about z: x axis -> y axis, y axis -> -x axis (exact entries).
Mat4 rotateZ90() {
    Mat4 m = identity();
    m[0] = 0.0;
    m[1] = 1.0; // column 0 = image of x = (0, 1, 0)
    m[4] = -1.0;
    m[5] = 0.0; // column 1 = image of y = (-1, 0, 0)
    return m;
}

// glOrtho(l, r, b, t, n, f).
Mat4 ortho(double l, double r, double b, double t, double n, double f) {
    Mat4 m{};
    m[0] = 2.0 / (r - l);
    m[5] = 2.0 / (t - b);
    m[10] = -2.0 / (f - n);
    m[12] = -(r + l) / (r - l);
    m[13] = -(t + b) / (t - b);
    m[14] = -(f + n) / (f - n);
    m[15] = 1.0;
    return m;
}

// Perspective with a 90 degree field of view, aspect 1 (x_c = x_e, y_c = y_e, written exactly),
// z_c = A z_e + B with A = -(f+n)/(f-n), B = -2fn/(f-n), and w_c = -z_e.
Mat4 frustum90(double n, double f) {
    Mat4 m{};
    m[0] = 1.0;
    m[5] = 1.0;
    m[10] = -(f + n) / (f - n);
    m[11] = -1.0;
    m[14] = -2.0 * f * n / (f - n);
    return m;
}

// --- Scene helpers -------------------------------------------------------------------------------

Vertex vert(double x, double y, double z, RGBA color = {1, 1, 1, 1}, RGB normal = {0, 0, 1}) {
    return Vertex{{x, y, z}, normal, color};
}

// With identity matrices clip = pos and w = 1, so a vertex lands on screen pixel coordinates
// (X, Y) when x = 2X/W - 1 and y = 1 - 2Y/H (exact for the dyadic values used here).
Vertex atPixel(int W, int H, double X, double Y, double z = 0.0, RGBA color = {1, 1, 1, 1},
               RGB normal = {0, 0, 1}) {
    return vert(2.0 * X / W - 1.0, 1.0 - 2.0 * Y / H, z, color, normal);
}

Draw makeDraw(std::vector<Vertex> vertices) {
    Draw d;
    d.vertices = std::move(vertices);
    d.model = d.view = d.proj = identity();
    return d;
}

Frame makeFrame(int W, int H, std::vector<Draw> draws) {
    Frame f;
    f.width = W;
    f.height = H;
    f.clearColor = {0, 0, 0, 0};
    f.clearDepth = -1.0;
    f.draws = std::move(draws);
    return f;
}

std::size_t idx(const Image& img, int px, int py) {
    return static_cast<std::size_t>(py) * img.width + px;
}

RGBA pixel(const Image& img, int px, int py) {
    const std::size_t i = idx(img, px, py) * 4;
    return {img.rgba[i], img.rgba[i + 1], img.rgba[i + 2], img.rgba[i + 3]};
}

double depthAt(const Image& img, int px, int py) { return img.depth[idx(img, px, py)]; }

// Pixels whose alpha differs from the clear alpha 0 (the test triangles have alpha 1).
std::set<Pixel> coverage(const Image& img) {
    std::set<Pixel> out;
    for (int py = 0; py < img.height; ++py)
        for (int px = 0; px < img.width; ++px)
            if (pixel(img, px, py)[3] != 0.0) out.insert({px, py});
    return out;
}

// A single unlit white triangle on a W x H frame, given in pixel coordinates.
std::set<Pixel> coverageOf(int W, int H, std::array<double, 2> a, std::array<double, 2> b,
                           std::array<double, 2> c) {
    Draw d =
        makeDraw({atPixel(W, H, a[0], a[1]), atPixel(W, H, b[0], b[1]), atPixel(W, H, c[0], c[1])});
    return coverage(gzref::render(makeFrame(W, H, {d})));
}

void expectRGB(const RGB& got, const RGB& want, double tol = kTol) {
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], want[k], tol) << "channel " << k;
}

// --- Clear ---------------------------------------------------------------------------------------

TEST(Reference, ClearOnly) {
    Frame f = makeFrame(3, 2, {});
    f.clearColor = {0.25, 0.5, 0.75, 1.5};
    f.clearDepth = 0.125;
    const Image img = gzref::render(f);
    ASSERT_EQ(img.width, 3);
    ASSERT_EQ(img.height, 2);
    ASSERT_EQ(img.rgba.size(), 3u * 2u * 4u);
    ASSERT_EQ(img.depth.size(), 3u * 2u);
    for (int py = 0; py < 2; ++py)
        for (int px = 0; px < 3; ++px) {
            EXPECT_EQ(pixel(img, px, py), (RGBA{0.25, 0.5, 0.75, 1.5}));
            EXPECT_EQ(depthAt(img, px, py), 0.125);
        }
}

// --- Coverage and the top-left rule --------------------------------------------------------------

// Triangle (0.5,0.5), (4.5,0.5), (0.5,4.5): its top edge y = 0.5 and left edge x = 0.5 run through
// pixel centers (included), the hypotenuse x + y = 5 too (a right edge: excluded). Centers
// (px+.5, py+.5) with px, py >= 0 and px + py + 1 < 5: px + py <= 3, i.e. 1+2+3+4 = 10 pixels.
TEST(Reference, TopLeftEdgesThroughCentersAreCovered) {
    const std::set<Pixel> got = coverageOf(8, 8, {0.5, 0.5}, {4.5, 0.5}, {0.5, 4.5});
    std::set<Pixel> want;
    for (int py = 0; py < 8; ++py)
        for (int px = 0; px < 8; ++px)
            if (px + py <= 3) want.insert({px, py});
    EXPECT_EQ(want.size(), 10u);
    EXPECT_EQ(got, want);
    // The corner pixel (0,0) sits exactly on the vertex shared by the top and left edges: covered.
    EXPECT_TRUE(got.count({0, 0}));
    // Pixel (4,0) sits exactly on vertex (4.5,0.5), on the right edge: not covered.
    EXPECT_FALSE(got.count({4, 0}));
}

// Triangle (4.5,0.5), (4.5,4.5), (0.5,4.5): right edge x = 4.5 and bottom edge y = 4.5 run
// through centers (excluded); the hypotenuse x + y = 5 is now a left edge (included).
// Centers with px <= 3, py <= 3 and px + py + 1 >= 5: sums 4, 5, 6 -> 3 + 2 + 1 = 6 pixels.
TEST(Reference, RightAndBottomEdgesThroughCentersAreNotCovered) {
    const std::set<Pixel> got = coverageOf(8, 8, {4.5, 0.5}, {4.5, 4.5}, {0.5, 4.5});
    std::set<Pixel> want;
    for (int py = 0; py <= 3; ++py)
        for (int px = 0; px <= 3; ++px)
            if (px + py >= 4) want.insert({px, py});
    EXPECT_EQ(want.size(), 6u);
    EXPECT_EQ(got, want);
}

// The two triangles above tile the square [0.5, 4.5]^2 along its diagonal: every center of
// pixels 0..3 x 0..3 is covered by exactly one of them (the diagonal pixels px + py = 4 go to the
// second triangle only), and rendering both together covers exactly the 16 pixels.
TEST(Reference, SharedDiagonalCoversEachPixelOnce) {
    const std::set<Pixel> first = coverageOf(8, 8, {0.5, 0.5}, {4.5, 0.5}, {0.5, 4.5});
    const std::set<Pixel> second = coverageOf(8, 8, {4.5, 0.5}, {4.5, 4.5}, {0.5, 4.5});
    std::set<Pixel> square;
    for (int py = 0; py <= 3; ++py)
        for (int px = 0; px <= 3; ++px) square.insert({px, py});
    for (const Pixel& p : first) EXPECT_FALSE(second.count(p)) << p.first << "," << p.second;
    std::set<Pixel> both = first;
    both.insert(second.begin(), second.end());
    EXPECT_EQ(both, square);

    // Both in one draw (a quad as two triangles sharing the diagonal).
    Draw d = makeDraw({atPixel(8, 8, 0.5, 0.5), atPixel(8, 8, 4.5, 0.5), atPixel(8, 8, 0.5, 4.5),
                       atPixel(8, 8, 4.5, 0.5), atPixel(8, 8, 4.5, 4.5), atPixel(8, 8, 0.5, 4.5)});
    EXPECT_EQ(coverage(gzref::render(makeFrame(8, 8, {d}))), square);
}

// No back-face culling: the same triangle with the other winding covers the same pixels.
TEST(Reference, WindingDoesNotMatter) {
    EXPECT_EQ(coverageOf(8, 8, {0.5, 0.5}, {0.5, 4.5}, {4.5, 0.5}),
              coverageOf(8, 8, {0.5, 0.5}, {4.5, 0.5}, {0.5, 4.5}));
    EXPECT_EQ(coverageOf(8, 8, {4.5, 0.5}, {0.5, 4.5}, {4.5, 4.5}).size(), 6u);
}

TEST(Reference, DegenerateTrianglesDrawNothing) {
    // Collinear vertices.
    EXPECT_TRUE(coverageOf(8, 8, {0.5, 0.5}, {2.5, 2.5}, {4.5, 4.5}).empty());
    // Vertices that all snap to the same 1/256 grid point (0.5 +- less than 1/512).
    EXPECT_TRUE(
        coverageOf(8, 8, {0.5, 0.5}, {0.5 + 1.0 / 1024, 0.5}, {0.5, 0.5 + 1.0 / 1024}).empty());
}

// Snapping: left and top edges at 0.5 + 1/512 pixel. xs*256 = 128.5 rounds half to even -> 128,
// so the edges snap to 0.5 and again run through the centers of column 0 / row 0 (covered).
// (Unsnapped, or rounded half up to 129, column 0 and row 0 would be missed.)
TEST(Reference, SnapsHalfToEvenOnThe256Grid) {
    const double e = 0.5 + 1.0 / 512;
    const std::set<Pixel> got = coverageOf(8, 8, {e, e}, {4.5, e}, {e, 4.5});
    EXPECT_EQ(got, coverageOf(8, 8, {0.5, 0.5}, {4.5, 0.5}, {0.5, 4.5}));
    EXPECT_EQ(got.size(), 10u);
}

// A triangle larger than the frame covers every pixel and nothing breaks.
TEST(Reference, OffscreenPartsAreIgnored) {
    // NDC (-1,-1), (3,-1), (-1,3): its hypotenuse x + y = 2 passes the frame corner (1,1) only.
    Draw d = makeDraw({vert(-1, -1, 0), vert(3, -1, 0), vert(-1, 3, 0)});
    EXPECT_EQ(coverage(gzref::render(makeFrame(5, 3, {d}))).size(), 15u);
    // Entirely outside the frame: nothing.
    Draw far = makeDraw({vert(2, 2, 0), vert(3, 2, 0), vert(2, 3, 0)});
    EXPECT_TRUE(coverage(gzref::render(makeFrame(5, 3, {far}))).empty());
}

// --- Transforms
// ------------------------------------------------------------------------------------

// proj = glOrtho(0,8, 0,8, 1,3): x_c = x/4 - 1, y_c = y/4 - 1, z_c = -z - 2. On an 8x8 frame the
// screen position is (x, 8 - y) and eye z = -2 gives z_c = 0, d = 0.
// Object (0,0,0), (4,0,0), (0,4,0) -> model translate(1,2,0) -> world (1,2), (5,2), (1,6)
// -> view translate(0,0,-2) -> eye z = -2 -> screen (1,6), (5,6), (1,2).
// Inside: x > 1 (left edge, centers never on it), y < 6, and y > x + 1 (the hypotenuse from
// (1,2) to (5,6) is a right edge: centers on it excluded). Centers: px >= 1, py <= 5,
// py >= px + 2 -> (1,3) (1,4) (1,5) (2,4) (2,5) (3,5).
TEST(Reference, ModelViewOrthoMapping) {
    Draw d = makeDraw({vert(0, 0, 0), vert(4, 0, 0), vert(0, 4, 0)});
    d.model = translateMat(1, 2, 0);
    d.view = translateMat(0, 0, -2);
    d.proj = ortho(0, 8, 0, 8, 1, 3);
    d.depthTest = true;
    const Image img = gzref::render(makeFrame(8, 8, {d}));
    const std::set<Pixel> want = {{1, 3}, {1, 4}, {1, 5}, {2, 4}, {2, 5}, {3, 5}};
    EXPECT_EQ(coverage(img), want);
    for (int py = 0; py < 8; ++py)
        for (int px = 0; px < 8; ++px)
            EXPECT_EQ(depthAt(img, px, py), want.count({px, py}) ? 0.0 : -1.0);
}

// --- Depth ---------------------------------------------------------------------------------------

// Full-frame triangle (NDC (-1,-1), (3,-1), (-1,3)) at clip z, so d = -z everywhere. On a 4x4
// frame it is (0,4), (8,4), (0,-4) on screen, area 64 pixels^2 = 2^22 grid units^2: at pixel
// centers every barycentric is dyadic, so colors and depths come out exact (EXPECT_EQ is fair).
Draw fullFrame(double z, RGBA color, bool depthTest) {
    Draw d = makeDraw({vert(-1, -1, z, color), vert(3, -1, z, color), vert(-1, 3, z, color)});
    d.depthTest = depthTest;
    return d;
}

const RGBA kRed = {1, 0, 0, 1};
const RGBA kGreen = {0, 1, 0, 1};

// `close` marks the pixels a float renderer may decide otherwise, and only those: centers within
// two snapping steps of an edge, depth tests between depths within 1e-5.
TEST(Reference, CloseMarksOnlyPixelsDecidedWithoutMargin) {
    const auto closeColumns = [](double edgeX) {
        // A triangle whose left edge is the vertical x = edgeX, the other two far outside.
        const Draw d =
            makeDraw({atPixel(16, 4, edgeX, -8), atPixel(16, 4, edgeX, 12), atPixel(16, 4, 40, 2)});
        const Image img = gzref::render(makeFrame(16, 4, {d}));
        std::set<int> columns;
        for (int py = 0; py < 4; ++py)
            for (int px = 0; px < 16; ++px)
                if (img.close[idx(img, px, py)]) columns.insert(px);
        return columns;
    };
    EXPECT_EQ(closeColumns(4.5), std::set<int>{4});             // through the centers
    EXPECT_EQ(closeColumns(4.5 + 2.0 / 256), std::set<int>{4}); // two steps right of them
    EXPECT_EQ(closeColumns(4.5 - 2.0 / 256), std::set<int>{4}); // two steps left
    EXPECT_TRUE(closeColumns(4.5 + 3.0 / 256).empty());
    EXPECT_TRUE(closeColumns(4.25).empty());

    const auto closePixels = [](double z1, double z2) {
        const Image img = gzref::render(
            makeFrame(4, 4, {fullFrame(z1, kRed, true), fullFrame(z2, kGreen, true)}));
        return std::count(img.close.begin(), img.close.end(), 1);
    };
    EXPECT_EQ(closePixels(0.25, 0.25), 16);
    EXPECT_EQ(closePixels(0.25, 0.25 - 0.9e-5), 16); // nearer by less than 1e-5: still close
    EXPECT_EQ(closePixels(0.25, 0.25 + 0.9e-5), 16); // farther by less
    EXPECT_EQ(closePixels(0.25, 0.25 - 2e-5), 0);
    EXPECT_EQ(closePixels(0.25, 0.3), 0);
    // Without the depth test nothing is compared.
    const Image img = gzref::render(
        makeFrame(4, 4, {fullFrame(0.25, kRed, false), fullFrame(0.25, kGreen, false)}));
    EXPECT_EQ(std::count(img.close.begin(), img.close.end(), 1), 0);
}

TEST(Reference, DepthTestNearerWinsRegardlessOfOrder) {
    // Red at z = -0.5 (d = 0.5, nearer), green at z = 0.5 (d = -0.5).
    const Image a =
        gzref::render(makeFrame(4, 4, {fullFrame(-0.5, kRed, true), fullFrame(0.5, kGreen, true)}));
    const Image b =
        gzref::render(makeFrame(4, 4, {fullFrame(0.5, kGreen, true), fullFrame(-0.5, kRed, true)}));
    for (int py = 0; py < 4; ++py)
        for (int px = 0; px < 4; ++px) {
            EXPECT_EQ(pixel(a, px, py), kRed);
            EXPECT_EQ(pixel(b, px, py), kRed);
            EXPECT_EQ(depthAt(a, px, py), 0.5);
            EXPECT_EQ(depthAt(b, px, py), 0.5);
        }
}

TEST(Reference, DepthTestEqualDepthKeepsFirst) {
    const Image img = gzref::render(
        makeFrame(4, 4, {fullFrame(0.25, kRed, true), fullFrame(0.25, kGreen, true)}));
    for (int py = 0; py < 4; ++py)
        for (int px = 0; px < 4; ++px) {
            EXPECT_EQ(pixel(img, px, py), kRed);
            EXPECT_EQ(depthAt(img, px, py), -0.25);
        }
}

TEST(Reference, DepthTestAgainstClearDepth) {
    // d = 0.5 is not nearer than a clear depth of 0.75: nothing is drawn.
    Frame f = makeFrame(4, 4, {fullFrame(-0.5, kRed, true)});
    f.clearDepth = 0.75;
    EXPECT_TRUE(coverage(gzref::render(f)).empty());
    // On the far plane (z = w, d = -1; inside the view volume) against clear depth -1: equal,
    // fails.
    EXPECT_TRUE(coverage(gzref::render(makeFrame(4, 4, {fullFrame(1.0, kRed, true)}))).empty());
    // ... but drawn without the depth test.
    EXPECT_EQ(coverage(gzref::render(makeFrame(4, 4, {fullFrame(1.0, kRed, false)}))).size(), 16u);
}

TEST(Reference, NoDepthTestLastWinsAndDepthIsNotWritten) {
    Frame f = makeFrame(4, 4, {fullFrame(-0.5, kRed, false), fullFrame(0.5, kGreen, false)});
    f.clearDepth = 0.75;
    const Image img = gzref::render(f);
    for (int py = 0; py < 4; ++py)
        for (int px = 0; px < 4; ++px) {
            EXPECT_EQ(pixel(img, px, py), kGreen);
            EXPECT_EQ(depthAt(img, px, py), 0.75);
        }
    // A depth-tested draw after an untested one only sees the clear depth: far green (d = -0.5)
    // still beats clear depth -1 over the nearer, untested red.
    const Image img2 = gzref::render(
        makeFrame(4, 4, {fullFrame(-0.5, kRed, false), fullFrame(0.5, kGreen, true)}));
    EXPECT_EQ(pixel(img2, 2, 1), kGreen);
    EXPECT_EQ(depthAt(img2, 2, 1), -0.5);
}

TEST(Reference, TrianglesOfADrawAreInOrder) {
    Draw d = fullFrame(0.0, kRed, false);
    const Draw g = fullFrame(0.0, kGreen, false);
    d.vertices.insert(d.vertices.end(), g.vertices.begin(), g.vertices.end());
    EXPECT_EQ(pixel(gzref::render(makeFrame(4, 4, {d})), 1, 1), kGreen);
}

// --- Clipping
// --------------------------------------------------------------------------------------

// proj = frustum90(n=1, f=3): z_c = -2 z_e - 3, w = -z_e. 48x48 frame: xs = (ndc+1)*24.
// P1 = (-1,-1,-2), P2 = (1,-1,-2): clip z = 1, w = 2, near distance w+z = 3 (inside).
// P0 = (0,0,-0.5): clip (0,0,-2,0.5), w+z = -1.5 (in front of the near plane: outside).
// Crossings at t = 3 / (3 + 1.5) = 2/3 from P2 and from P1 toward P0: clip (+-1/3, -1/3, -1, 1).
// Screen: P1 (12,36), P2 (36,36), crossings (16,32) and (32,32): a trapezoid over rows 32..35.
// Row 32.5+k spans x in [15.5-k, 32.5+k) (left edge included, right edge excluded):
// pixels 15-k .. 31+k, 17+2k of them -> 17+19+21+23 = 80 pixels, nothing above row 32.
TEST(Reference, NearPlaneClippingKeepsTheVisiblePart) {
    Draw d = makeDraw({vert(-1, -1, -2), vert(1, -1, -2), vert(0, 0, -0.5)});
    d.proj = frustum90(1, 3);
    d.depthTest = true;
    const Image img = gzref::render(makeFrame(48, 48, {d}));
    std::set<Pixel> want;
    for (int k = 0; k <= 3; ++k)
        for (int px = 15 - k; px <= 31 + k; ++px) want.insert({px, 32 + k});
    EXPECT_EQ(want.size(), 80u);
    EXPECT_EQ(coverage(img), want);
    // Depth runs from 1 (near plane, row 32) to -0.5 (P1/P2 at eye z = -2, d = -1/2).
    for (const Pixel& p : want) {
        EXPECT_LE(depthAt(img, p.first, p.second), 1.0);
        EXPECT_GE(depthAt(img, p.first, p.second), -0.5);
    }
}

// Identity matrices, 8x8: (0,0) z=-1, (8,0) z=-1, (0,8) z=3 (pixel coordinates). z = -1 + Y/2
// crosses the far plane z = w = 1 at Y = 4, so the visible part is (0,0), (8,0), (4,4), (0,4).
// Row py (center y = py + .5) spans x in [0, 7.5 - py), the slanted edge being a right edge:
// pixels 0 .. 6-py -> 7+6+5+4 = 22 pixels, none below row 3 (without the depth test, which
// would also reject d < -1). d = -z = 1 - Y/2: 0.75 at row 0.
TEST(Reference, FarPlaneClipping) {
    Draw d = makeDraw({atPixel(8, 8, 0, 0, -1), atPixel(8, 8, 8, 0, -1), atPixel(8, 8, 0, 8, 3)});
    std::set<Pixel> want;
    for (int py = 0; py <= 3; ++py)
        for (int px = 0; px <= 6 - py; ++px) want.insert({px, py});
    EXPECT_EQ(want.size(), 22u);
    EXPECT_EQ(coverage(gzref::render(makeFrame(8, 8, {d}))), want);
    d.depthTest = true;
    const Image img = gzref::render(makeFrame(8, 8, {d}));
    EXPECT_EQ(coverage(img), want);
    EXPECT_NEAR(depthAt(img, 0, 0), 0.75, kTol);
    EXPECT_NEAR(depthAt(img, 3, 3), -0.75, kTol);
}

// --- Interpolation -------------------------------------------------------------------------------

// proj = frustum90(0.5, 4.5): z_c = -1.25 z_e - 1.125, w = -z_e. 16x16 frame.
// A = (-0.5,-0.5,-1) black, B = (1,-1,-2) red, C = (-0.5,0.5,-1) black
// -> screen A (4,12), B (12,12), C (4,4); d_A = d_C = -(1.25-1.125)/1 = -0.125,
//    d_B = -(2.5-1.125)/2 = -0.6875.
// Pixel (7,11), center (7.5,11.5): lambda_B = 3.5/8 = 0.4375, lambda_C = 0.5/8 = 0.0625,
// lambda_A = 0.5. Depth (screen-linear) = 0.5*-0.125 + 0.4375*-0.6875 + 0.0625*-0.125
// = -0.37109375. Red (perspective-correct) = (0.4375/2) / (0.5 + 0.21875 + 0.0625) = 0.28
// (screen-linear would give 0.4375).
TEST(Reference, PerspectiveCorrectAttributesLinearDepth) {
    Draw d = makeDraw({vert(-0.5, -0.5, -1, {0, 0, 0, 1}), vert(1, -1, -2, {1, 0, 0, 1}),
                       vert(-0.5, 0.5, -1, {0, 0, 0, 1})});
    d.proj = frustum90(0.5, 4.5);
    d.depthTest = true;
    const Image img = gzref::render(makeFrame(16, 16, {d}));
    EXPECT_NEAR(pixel(img, 7, 11)[0], 0.28, kTol);
    EXPECT_NEAR(pixel(img, 7, 11)[3], 1.0, kTol);
    EXPECT_NEAR(depthAt(img, 7, 11), -0.37109375, kTol);
}

// The triangle used by the shading tests: v0 (30.5,0.5), v1 (0.5,60.5), v2 (60.5,60.5) on a 64x64
// frame. At pixel (30,30), center (30.5,30.5): lambda_0 = (60.5-30.5)/60 = 1/2, and by symmetry
// lambda_1 = lambda_2 = 1/4 (exact). Identity matrices: w = 1, so b = lambda.
constexpr int kS = 64;
std::vector<Vertex> shadingTriangle(RGBA c0, RGBA c1, RGBA c2, RGB n0, RGB n1, RGB n2) {
    return {atPixel(kS, kS, 30.5, 0.5, 0, c0, n0), atPixel(kS, kS, 0.5, 60.5, 0, c1, n1),
            atPixel(kS, kS, 60.5, 60.5, 0, c2, n2)};
}

// Alpha is interpolated and never lit: 1/2*0.5 + 1/4*0.25 + 1/4*1 = 0.5625.
// Gouraud lit colors are interpolated unclamped: kA = 2, c = (1, .5, .25) -> (2, 1, .5).
TEST(Reference, AlphaCarriedUnlitAndGouraudUnclamped) {
    const RGB n = {0, 0, 1};
    Draw d = makeDraw(
        shadingTriangle({1, 0.5, 0.25, 0.5}, {1, 0.5, 0.25, 0.25}, {1, 0.5, 0.25, 1}, n, n, n));
    d.lighting = true;
    d.material = {2.0, 0.0, 0.0, 1.0};
    d.lights = {Light{{0, 0, -1}, {1, 1, 1}}};
    for (bool phong : {false, true}) {
        d.phong = phong;
        const RGBA p = pixel(gzref::render(makeFrame(kS, kS, {d})), 30, 30);
        expectRGB({p[0], p[1], p[2]}, {2.0, 1.0, 0.5});
        EXPECT_NEAR(p[3], 0.5625, kTol) << "phong " << phong;
    }
    // Unlit: colors interpolated as they are. Red 1,0,0 -> 1/2; green .2,.6,1 -> .1+.15+.25 = .5.
    Draw u = makeDraw(shadingTriangle({1, 0.2, 0, 0.5}, {0, 0.6, 0, 0.25}, {0, 1, 0, 1}, n, n, n));
    const RGBA p = pixel(gzref::render(makeFrame(kS, kS, {u})), 30, 30);
    EXPECT_NEAR(p[0], 0.5, kTol);
    EXPECT_NEAR(p[1], 0.5, kTol);
    EXPECT_NEAR(p[2], 0.0, kTol);
    EXPECT_NEAR(p[3], 0.5625, kTol);
}

// Normals (0.6,0,0.8) at v0 and (-0.6,0,0.8) at v1, v2; light and V along +z; kS = 1, s = 20.
// At a vertex: N.L = 0.8, R = 1.6 N - L = (+-0.96, 0, 0.28), R.V = 0.28, 0.28^20 ~ 9e-12.
// Gouraud interpolates those ~0 values. Phong at (30,30): N = 1/2 n0 + 1/4 n1 + 1/4 n2 =
// (0, 0, 0.8) -> (0,0,1), R = V, specular = 1 (a highlight Gouraud misses).
TEST(Reference, GouraudAndPhongDifferOnAHighlight) {
    Draw d = makeDraw(shadingTriangle({1, 1, 1, 1}, {1, 1, 1, 1}, {1, 1, 1, 1}, {0.6, 0, 0.8},
                                      {-0.6, 0, 0.8}, {-0.6, 0, 0.8}));
    d.lighting = true;
    d.material = {0.0, 0.0, 1.0, 20.0};
    d.lights = {Light{{0, 0, -1}, {1, 1, 1}}};
    d.phong = false;
    const RGBA gouraud = pixel(gzref::render(makeFrame(kS, kS, {d})), 30, 30);
    d.phong = true;
    const RGBA phong = pixel(gzref::render(makeFrame(kS, kS, {d})), 30, 30);
    for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(gouraud[k], 0.0, 1e-10);
        EXPECT_NEAR(phong[k], 1.0, kTol);
    }
}

// --- Normals and lights in eye space
// ---------------------------------------------------------------

// Three lights along the eye axes with red, green, blue colors and kD = 1 make the lit color
// (max(Nx,0), max(Ny,0), max(Nz,0)) of the eye-space normal.
std::vector<Light> axisLights() {
    return {Light{{-1, 0, 0}, {1, 0, 0}}, Light{{0, -1, 0}, {0, 1, 0}},
            Light{{0, 0, -1}, {0, 0, 1}}};
}

// model = scale(2,1,1): normal matrix = inverse(transpose(diag(2,1,1))) = diag(1/2,1,1), so
// (1,1,0)/sqrt2 -> (1/2,1,0)/sqrt2 -> normalized (1,2,0)/sqrt5 (not (2,1,0)/sqrt5).
TEST(Reference, NormalTransformUnderNonUniformScale) {
    const double r = 1.0 / std::sqrt(2.0);
    const RGB n = {r, r, 0};
    for (bool phong : {false, true}) {
        Draw d = makeDraw({vert(-0.4, -0.5, 0, {1, 1, 1, 1}, n),
                           vert(0.4, -0.5, 0, {1, 1, 1, 1}, n), vert(0, 0.5, 0, {1, 1, 1, 1}, n)});
        d.model = scaleMat(2, 1, 1);
        d.lighting = true;
        d.phong = phong;
        d.material = {0.0, 1.0, 0.0, 1.0};
        d.lights = axisLights();
        const Image img = gzref::render(makeFrame(16, 16, {d}));
        const std::set<Pixel> cov = coverage(img);
        ASSERT_TRUE(cov.count({8, 8})); // screen triangle (1.6,12), (14.4,12), (8,4)
        for (const Pixel& p : cov) {
            const RGBA c = pixel(img, p.first, p.second);
            expectRGB({c[0], c[1], c[2]}, {1.0 / std::sqrt(5.0), 2.0 / std::sqrt(5.0), 0.0});
        }
    }
}

// model = shear x' = x + y (element (0,1) = 1): M^T = [1 0 0; 1 1 0; 0 0 1], inverse(M^T) =
// [1 0 0; -1 1 0; 0 0 1], so n = (1,0,0) -> (1,-1,0)/sqrt2 (it must stay perpendicular to the
// sheared plane tangent M*(0,1,0) = (1,1,0)). Lights toward +x (red) and toward -y (green):
// color = (1/sqrt2, 1/sqrt2, 0). (M*n or inverse(M)*n would both give (1,0,0) -> (1, 0, 0).)
TEST(Reference, NormalTransformUnderShear) {
    const RGB n = {1, 0, 0};
    Draw d = makeDraw({vert(-0.5, -0.5, 0, {1, 1, 1, 1}, n), vert(0.5, -0.5, 0, {1, 1, 1, 1}, n),
                       vert(0, 0.5, 0, {1, 1, 1, 1}, n)});
    d.model = identity();
    d.model[4] = 1.0;
    d.lighting = true;
    d.material = {0.0, 1.0, 0.0, 1.0};
    d.lights = {Light{{-1, 0, 0}, {1, 0, 0}}, Light{{0, 1, 0}, {0, 1, 0}}};
    const Image img = gzref::render(makeFrame(16, 16, {d}));
    const std::set<Pixel> cov = coverage(img);
    ASSERT_FALSE(cov.empty());
    const double r = 1.0 / std::sqrt(2.0);
    for (const Pixel& p : cov) {
        const RGBA c = pixel(img, p.first, p.second);
        expectRGB({c[0], c[1], c[2]}, {r, r, 0.0});
    }
}

// Lights are transformed by the view only. view = rotZ(90): world normal (1,0,0) -> eye (0,1,0);
// light travelling -x (L toward +x in world) -> eye L = (0,1,0): N.L = 1, diffuse 0.5.
// model = rotZ(90) instead rotates the normal but not the light: N.L = 0, black.
TEST(Reference, LightsFollowTheViewNotTheModel) {
    const RGB n = {1, 0, 0};
    Draw d = makeDraw({vert(-0.5, -0.5, 0, {1, 1, 1, 1}, n), vert(0.5, -0.5, 0, {1, 1, 1, 1}, n),
                       vert(0, 0.5, 0, {1, 1, 1, 1}, n)});
    d.lighting = true;
    d.material = {0.0, 0.5, 0.0, 1.0};
    d.lights = {Light{{-1, 0, 0}, {1, 1, 1}}};
    d.view = rotateZ90();
    const Image viewed = gzref::render(makeFrame(16, 16, {d}));
    d.view = identity();
    d.model = rotateZ90();
    const Image modeled = gzref::render(makeFrame(16, 16, {d}));
    ASSERT_TRUE(coverage(viewed).count({8, 8}));
    ASSERT_TRUE(coverage(modeled).count({8, 8}));
    const RGBA v = pixel(viewed, 8, 8), m = pixel(modeled, 8, 8);
    expectRGB({v[0], v[1], v[2]}, {0.5, 0.5, 0.5});
    expectRGB({m[0], m[1], m[2]}, {0.0, 0.0, 0.0});
}

// A zero normal stays zero: ambient only (kA*c = 0.5*(1,.5,.25)), Gouraud and Phong.
TEST(Reference, ZeroNormalGivesAmbientOnly) {
    const RGB z = {0, 0, 0};
    Draw d =
        makeDraw(shadingTriangle({1, 0.5, 0.25, 1}, {1, 0.5, 0.25, 1}, {1, 0.5, 0.25, 1}, z, z, z));
    d.lighting = true;
    d.material = {0.5, 1.0, 1.0, 0.0};
    d.lights = {Light{{0, 0, -1}, {1, 1, 1}}};
    for (bool phong : {false, true}) {
        d.phong = phong;
        const RGBA p = pixel(gzref::render(makeFrame(kS, kS, {d})), 30, 30);
        expectRGB({p[0], p[1], p[2]}, {0.5, 0.25, 0.125});
    }
}

// V under perspective. proj = frustum90(0.5, 4.5), eye-space vertices (3,0,-4), (-3,0,-4),
// (0,3,-4) -> screen (14,8), (2,8), (8,2) on 16x16; normals +z, L = +z, so R = (0,0,1) and
// specular (kS = 1, s = 1) = R.V = V.z.
//  - perspective off: V = (0,0,1) -> 1.
//  - Gouraud + perspective: each vertex has |P| = 5, V.z = 4/5 -> 0.8 everywhere.
//  - Phong + perspective at pixel (8,6): center NDC (0.0625, 0.1875) -> eye point on z = -4 is
//    (0.25, 0.75, -4), |P|^2 = 16.625, V.z = 4/sqrt(16.625).
TEST(Reference, ViewVectorUnderPerspective) {
    Draw d = makeDraw({vert(3, 0, -4), vert(-3, 0, -4), vert(0, 3, -4)});
    d.proj = frustum90(0.5, 4.5);
    d.lighting = true;
    d.material = {0.0, 0.0, 1.0, 1.0};
    d.lights = {Light{{0, 0, -1}, {1, 1, 1}}};
    auto at86 = [&](bool perspective, bool phong) {
        d.perspective = perspective;
        d.phong = phong;
        return pixel(gzref::render(makeFrame(16, 16, {d})), 8, 6)[0];
    };
    EXPECT_NEAR(at86(false, false), 1.0, kTol);
    EXPECT_NEAR(at86(false, true), 1.0, kTol);
    EXPECT_NEAR(at86(true, false), 0.8, kTol);
    EXPECT_NEAR(at86(true, true), 4.0 / std::sqrt(16.625), 1e-9);
}

// --- The lighting equation -----------------------------------------------------------------------

// N along L and V: N.L = 1, R = V, R.V = 1. kA .1, kD .5, kS .3, I = (1, .5, 3), c = (.2,.4,.6):
// ambient (.02,.04,.06); diffuse kD*I = (.5,.25,1.5 -> clamped 1); specular kS*I = (.3,.15,.9).
// Sum (0.82, 0.44, 1.96): each term clamped, the sum is not. n = (0,0,5) is normalized first.
TEST(ReferenceShade, NormalAlongLight) {
    const Material m{0.1, 0.5, 0.3, 10.0};
    const std::vector<Light> L = {Light{{0, 0, 1}, {1, 0.5, 3}}};
    expectRGB(gzref::shade({0, 0, 5}, {0, 0, 1}, {0.2, 0.4, 0.6}, L, m), {0.82, 0.44, 1.96});
}

// N.L < 0 with R.V > 0: N = (0,0,1), L = (.6,0,-.8): N.L = -.8, R = -1.6 N - L = (-.6,0,-.8);
// V = (-.6,0,-.8) gives R.V = 1, yet there is no specular: ambient only.
// Grazing N.L = 0 (L = (1,0,0)): R = -L, V = (-1,0,0), R.V = 1: still ambient only.
TEST(ReferenceShade, LightBehindSurfaceGivesAmbientOnly) {
    const Material m{0.25, 1.0, 1.0, 1.0};
    const RGB c = {1, 0.5, 0.25};
    expectRGB(gzref::shade({0, 0, 1}, {-0.6, 0, -0.8}, c, {Light{{0.6, 0, -0.8}, {1, 1, 1}}}, m),
              {0.25, 0.125, 0.0625});
    expectRGB(gzref::shade({0, 0, 1}, {-1, 0, 0}, c, {Light{{1, 0, 0}, {1, 1, 1}}}, m),
              {0.25, 0.125, 0.0625});
}

// s = 0: max(R.V,0)^0 = 1 even when R.V = 0 (pow(0,0) = 1) or R.V < 0 (max -> 0).
// N = L = (0,0,1), R = (0,0,1); V = (1,0,0) gives R.V = 0, V = (0,0,-1) gives R.V = -1.
// kA .1 + kD .2 + kS .3 = 0.6.
TEST(ReferenceShade, ZeroExponent) {
    const Material m{0.1, 0.2, 0.3, 0.0};
    const std::vector<Light> L = {Light{{0, 0, 1}, {1, 1, 1}}};
    expectRGB(gzref::shade({0, 0, 1}, {1, 0, 0}, {1, 1, 1}, L, m), {0.6, 0.6, 0.6});
    expectRGB(gzref::shade({0, 0, 1}, {0, 0, -1}, {1, 1, 1}, L, m), {0.6, 0.6, 0.6});
}

// L = (0,.6,.8): N.L = .8, R = 1.6 N - L = (0,-.6,.8), R.V = .8, ^2 = .64.
// .1 + .5*.8 + .5*.64 = 0.82.
TEST(ReferenceShade, OffAxisLight) {
    const Material m{0.1, 0.5, 0.5, 2.0};
    expectRGB(gzref::shade({0, 0, 1}, {0, 0, 1}, {1, 1, 1}, {Light{{0, 0.6, 0.8}, {1, 1, 1}}}, m),
              {0.82, 0.82, 0.82});
}

// Two lights sum: (.2,.4,.6)*1 + (1,1,1)*.8 = (1.0, 1.2, 1.4) (kA = kS = 0, kD = 1).
TEST(ReferenceShade, TwoLightsSum) {
    const Material m{0.0, 1.0, 0.0, 1.0};
    const std::vector<Light> L = {Light{{0, 0, 1}, {0.2, 0.4, 0.6}},
                                  Light{{0, 0.6, 0.8}, {1, 1, 1}}};
    expectRGB(gzref::shade({0, 0, 1}, {0, 0, 1}, {1, 1, 1}, L, m), {1.0, 1.2, 1.4});
}

// Each term is clamped to [0,1] on its own, ambient is not clamped:
// kA 1.5, kD 2, kS 3, N = L = V: 1.5 + clamp(2) + clamp(3) = 3.5.
// Negative light color: kD*I = (1*2, 1*-1, 1*.25) -> clamped (1, 0, .25).
TEST(ReferenceShade, EachTermClamped) {
    expectRGB(gzref::shade({0, 0, 1}, {0, 0, 1}, {1, 1, 1}, {Light{{0, 0, 1}, {1, 1, 1}}},
                           Material{1.5, 2.0, 3.0, 4.0}),
              {3.5, 3.5, 3.5});
    expectRGB(gzref::shade({0, 0, 1}, {0, 0, 1}, {1, 1, 1}, {Light{{0, 0, 1}, {2, -1, 0.25}}},
                           Material{0.0, 1.0, 0.0, 1.0}),
              {1.0, 0.0, 0.25});
}

// Zero normal or no lights: ambient only.
TEST(ReferenceShade, AmbientOnlyCases) {
    const Material m{0.5, 1.0, 1.0, 0.0};
    expectRGB(gzref::shade({0, 0, 0}, {0, 0, 1}, {1, 0.5, 0.25}, {Light{{0, 0, 1}, {1, 1, 1}}}, m),
              {0.5, 0.25, 0.125});
    expectRGB(gzref::shade({0, 0, 1}, {0, 0, 1}, {1, 0.5, 0.25}, {}, m), {0.5, 0.25, 0.125});
}

} // namespace

namespace {

// The reference's own transforms against hand values (written row by row).
void expectRows(const gzref::Mat4& m, const std::array<std::array<double, 4>, 4>& rows,
                double tol = 1e-12) {
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c)
            EXPECT_NEAR(m[c * 4 + r], rows[r][c], tol) << "row " << r << ", column " << c;
}

TEST(ReferenceTransforms, AgainstHandValues) {
    // Eye (0,0,5) at the origin, up y: a translation by (0, 0, -5).
    expectRows(gzref::lookAt({0, 0, 5}, {0, 0, 0}, {0, 1, 0}),
               {{{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, -5}, {0, 0, 0, 1}}});
    // Eye (10,10,10): s = (1,0,-1)/sqrt2, u = (-1,2,-1)/sqrt6, -f = (1,1,1)/sqrt3, the origin at
    // depth 10 sqrt3.
    const double r2 = std::sqrt(2.0), r3 = std::sqrt(3.0), r6 = std::sqrt(6.0);
    expectRows(gzref::lookAt({10, 10, 10}, {0, 0, 0}, {0, 1, 0}),
               {{{1 / r2, 0, -1 / r2, 0},
                 {-1 / r6, 2 / r6, -1 / r6, 0},
                 {1 / r3, 1 / r3, 1 / r3, -10 * r3},
                 {0, 0, 0, 1}}});
    // Looking along +x with up z: world x -> eye -z, z -> y, y -> -x.
    expectRows(gzref::lookAt({0, 0, 0}, {1, 0, 0}, {0, 0, 1}),
               {{{0, -1, 0, 0}, {0, 0, 1, 0}, {-1, 0, 0, 0}, {0, 0, 0, 1}}});
    // glOrtho(-2, 6, -1, 3, 0.5, 10.5).
    expectRows(gzref::orthographic(-2, 6, -1, 3, 0.5, 10.5),
               {{{0.25, 0, 0, -0.5}, {0, 0.5, 0, -0.5}, {0, 0, -0.2, -1.1}, {0, 0, 0, 1}}});
    // gluPerspective(60, 1.5, 1, 101): c = sqrt3; and (90, 1, 2, 6): c = 1.
    expectRows(gzref::perspective(60, 1.5, 1, 101),
               {{{r3 / 1.5, 0, 0, 0}, {0, r3, 0, 0}, {0, 0, -1.02, -2.02}, {0, 0, -1, 0}}});
    expectRows(gzref::perspective(90, 1, 2, 6),
               {{{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, -2, -6}, {0, 0, -1, 0}}});
    // rotate(90, z) (any length): x -> y, y -> -x; rotate(90, x): y -> z; rotate(120, (1,1,1))
    // permutes x -> y -> z -> x; rotate(-90, z): x -> -y.
    for (const double len : {1.0, 5.0})
        expectRows(gzref::rotate(90, {0, 0, len}),
                   {{{0, -1, 0, 0}, {1, 0, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}}, 1e-15);
    expectRows(gzref::rotate(90, {1, 0, 0}),
               {{{1, 0, 0, 0}, {0, 0, -1, 0}, {0, 1, 0, 0}, {0, 0, 0, 1}}}, 1e-15);
    expectRows(gzref::rotate(120, {1, 1, 1}),
               {{{0, 0, 1, 0}, {1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 0, 1}}}, 1e-12);
    expectRows(gzref::rotate(-90, {0, 0, 1}),
               {{{0, 1, 0, 0}, {-1, 0, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}}, 1e-15);
    // translate then scale: T S, (1,1,1) -> (3,5,7).
    expectRows(gzref::multiply(gzref::translate({1, 2, 3}), gzref::scale({2, 3, 4})),
               {{{2, 0, 0, 1}, {0, 3, 0, 2}, {0, 0, 4, 3}, {0, 0, 0, 1}}}, 0);
}

} // namespace
