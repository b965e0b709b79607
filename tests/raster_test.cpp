// raster_test.cpp — rasterization through the Gz facade, on every backend and ISA level this CPU
// runs: watertightness, the top-left rule, near and far clipping, the depth test and its units,
// row order, perspective-correct interpolation, and the frame-size errors.
//
// Every expected value is derived by hand from gz.h's conventions (see the comments); nothing is
// taken from a run of the engine. Coverage is read from alpha: the clear color is (0,0,0,0) and
// every vertex has alpha 1 with lighting off, so a pixel's alpha is 1 exactly when some triangle
// covered it.
#include <gz/gz.h>

#include <gtest/gtest.h>

#include "variants.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <numbers>
#include <ostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace glm {
static void PrintTo(const vec4& v, std::ostream* os) {
    *os << "(" << v.r << ", " << v.g << ", " << v.b << ", " << v.a << ")";
}
} // namespace glm

namespace gz {
namespace {

// --- Variants: every backend at every ISA level ------------------------------------------------

using test::cpuRuns;
using test::kVariants;
using test::Variant;
using test::variantName;

// --- Coverage masks ----------------------------------------------------------------------------

using Mask = std::vector<uint8_t>; // row-major, row 0 at the top, 1 = covered

Mask coverage(const Image& im) {
    Mask m(size_t(im.width()) * im.height());
    for (int y = 0; y < im.height(); ++y)
        for (int x = 0; x < im.width(); ++x)
            m[size_t(y) * im.width() + x] = im.pixel(x, y)[3] > 0.5f;
    return m;
}

Mask maskOf(int W, int H, const std::function<bool(int, int)>& covered) {
    Mask m(size_t(W) * H);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) m[size_t(y) * W + x] = covered(x, y);
    return m;
}

// Pixels x0..x1, y0..y1 (inclusive).
Mask rectMask(int W, int H, int x0, int x1, int y0, int y1) {
    return maskOf(W, H, [=](int x, int y) { return x >= x0 && x <= x1 && y >= y0 && y <= y1; });
}

size_t countOf(const Mask& m) { return size_t(std::count(m.begin(), m.end(), uint8_t(1))); }

// "" when equal, else the first differing pixels.
std::string maskDiff(const Mask& got, const Mask& want, int W) {
    std::ostringstream s;
    int n = 0;
    for (size_t i = 0; i < got.size() && i < want.size(); ++i) {
        if (got[i] == want[i]) continue;
        if (n++ < 12) s << " (" << i % W << "," << i / W << (got[i] ? ": extra)" : ": missing)");
    }
    if (got.size() != want.size()) s << " size " << got.size() << " != " << want.size();
    if (n) s << " -- " << n << " pixels differ";
    return s.str();
}

// --- Geometry ----------------------------------------------------------------------------------

// A triangle mesh in object coordinates, shared vertices by index.
struct Tiling {
    std::vector<glm::dvec3> v;
    std::vector<std::array<uint32_t, 3>> tris;
    bool valid = true; // the generator's own check that its triangles do not fold over
};

void addVertex(Mesh& m, const glm::dvec3& p, const glm::vec4& c) {
    m.addVertex(float(p.x), float(p.y), float(p.z), 0.f, 0.f, 1.f, c.r, c.g, c.b, c.a);
}

Mesh triangleMesh(const std::vector<std::array<glm::dvec3, 3>>& tris,
                  const glm::vec4& c = {1, 1, 1, 1}) {
    Mesh m;
    for (const auto& t : tris)
        for (const glm::dvec3& p : t) addVertex(m, p, c);
    return m;
}

Mesh indexedMesh(const Tiling& t) {
    Mesh m;
    for (const glm::dvec3& p : t.v) addVertex(m, p, {1, 1, 1, 1});
    for (const auto& tri : t.tris)
        for (uint32_t i : tri) m.indices.push_back(i);
    return m;
}

Mesh oneTriangle(const Tiling& t, size_t i) {
    const auto& k = t.tris[i];
    return triangleMesh({{t.v[k[0]], t.v[k[1]], t.v[k[2]]}});
}

// Screen point (x right, y down from the top edge, in pixels) to pixelSpace() object coordinates.
glm::dvec3 fromScreen(double x, double y, int H, double z = 0.0) { return {x, H - y, z}; }

// Axis-aligned rectangle [x0, x1] x [y0, y1] on the screen as two triangles, at depth z.
std::vector<std::array<glm::dvec3, 3>> screenRect(double x0, double x1, double y0, double y1, int H,
                                                  double z = 0.0) {
    const glm::dvec3 tl = fromScreen(x0, y0, H, z), tr = fromScreen(x1, y0, H, z);
    const glm::dvec3 bl = fromScreen(x0, y1, H, z), br = fromScreen(x1, y1, H, z);
    return {{tl, tr, br}, {tl, br, bl}};
}

enum class Snap { None, Subpixel, PixelCenter };

double snapTo(double v, Snap s) {
    switch (s) {
    case Snap::Subpixel:
        return std::round(v * 256.0) / 256.0;
    case Snap::PixelCenter:
        return std::floor(v) + 0.5;
    default:
        return v;
    }
}

double orient(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

// A grid over the screen rectangle [-1.5, W + 1.5] x [-1.5, H + 1.5] (its corners are pixel
// centers and 1/256-exact, and it covers every pixel of the frame), nx x ny cells; interior
// vertices jittered by up to `jitter` cells on each axis, boundary vertices only along their
// side, then snapped. Each cell is split along a random diagonal. mixedWinding lists a random half
// of the triangles clockwise, so a shared edge may appear in the same order in both neighbors.
Tiling jitteredGrid(int W, int H, int nx, int ny, double jitter, Snap snap, uint32_t seed,
                    bool mixedWinding) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const double x0 = -1.5, y0 = -1.5, x1 = W + 1.5, y1 = H + 1.5;
    const double cw = (x1 - x0) / nx, ch = (y1 - y0) / ny;
    Tiling t;
    for (int j = 0; j <= ny; ++j)
        for (int i = 0; i <= nx; ++i) {
            double x = i == 0 ? x0 : i == nx ? x1 : snapTo(x0 + cw * (i + jitter * u(rng)), snap);
            double y = j == 0 ? y0 : j == ny ? y1 : snapTo(y0 + ch * (j + jitter * u(rng)), snap);
            t.v.push_back(fromScreen(x, y, H));
        }
    auto at = [&](int i, int j) { return uint32_t(j * (nx + 1) + i); };
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            const uint32_t a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
            std::array<uint32_t, 3> t1{a, b, c}, t2{a, c, d};
            if (rng() & 1) t1 = {a, b, d}, t2 = {b, c, d};
            for (auto* tri : {&t1, &t2}) {
                // Object y is up, so a consistently wound grid has one orientation throughout.
                if (!(orient(t.v[(*tri)[0]], t.v[(*tri)[1]], t.v[(*tri)[2]]) < 0)) t.valid = false;
                if (mixedWinding && (rng() & 1)) std::swap((*tri)[1], (*tri)[2]);
                t.tris.push_back(*tri);
            }
        }
    return t;
}

// A fan around screen point `center` out to the rectangle [x0, x1] x [y0, y1]: the corners and
// every perimeter position in `along` (distance along the perimeter from (x0, y0), clockwise on
// the screen), snapped; consecutive equal points are merged.
Tiling fan(glm::dvec2 center, double x0, double y0, double x1, double y1, std::vector<double> along,
           Snap snap, int H) {
    const double w = x1 - x0, h = y1 - y0;
    for (double corner : {0.0, w, w + h, 2 * w + h}) along.push_back(corner);
    std::sort(along.begin(), along.end());
    std::vector<glm::dvec2> ring;
    for (double L : along) {
        glm::dvec2 p;
        if (L < w)
            p = {x0 + L, y0};
        else if (L < w + h)
            p = {x1, y0 + (L - w)};
        else if (L < 2 * w + h)
            p = {x1 - (L - w - h), y1};
        else
            p = {x0, y1 - (L - 2 * w - h)};
        p = {snapTo(p.x, snap), snapTo(p.y, snap)};
        if (ring.empty() || p != ring.back()) ring.push_back(p);
    }
    while (ring.size() > 1 && ring.back() == ring.front()) ring.pop_back();
    Tiling t;
    t.v.push_back(fromScreen(center.x, center.y, H));
    for (const glm::dvec2& p : ring) t.v.push_back(fromScreen(p.x, p.y, H));
    const uint32_t n = uint32_t(ring.size());
    for (uint32_t k = 0; k < n; ++k) t.tris.push_back({0, 1 + k, 1 + (k + 1) % n});
    for (const auto& tri : t.tris)
        if (!(orient(t.v[tri[0]], t.v[tri[1]], t.v[tri[2]]) < 0)) t.valid = false;
    return t;
}

// --- Perspective reference: ray casting in double, sharing nothing with the engine --------------

// Identity view and model, gluPerspective(fovy, aspect, n, f) with aspect = W/H as the API gets it.
struct Camera {
    int W, H;
    float fovy, n, f;
    double aspect() const { return double(float(W) / float(H)); }
};

// Whether the eye ray through screen point (sx, sy) meets triangle t (eye space) between the
// near and far planes. The ray is s * d with d = (x_ndc aspect tan(fovy/2), y_ndc tan(fovy/2),
// -1), x_ndc = 2 sx / W - 1, y_ndc = 1 - 2 sy / H (gluPerspective inverted), so the hit's -z is
// s and the clip planes are n <= s <= f.
bool rayHits(const Camera& c, const std::array<glm::dvec3, 3>& t, double sx, double sy) {
    const double th = std::tan(double(c.fovy) * std::numbers::pi / 360.0);
    const glm::dvec3 d((2 * sx / c.W - 1) * c.aspect() * th, (1 - 2 * sy / c.H) * th, -1.0);
    const glm::dvec3 e1 = t[1] - t[0], e2 = t[2] - t[0];
    const glm::dvec3 p = glm::cross(d, e2);
    const double det = glm::dot(e1, p);
    if (std::abs(det) < 1e-300) return false;
    const glm::dvec3 s = -t[0];
    const double u = glm::dot(s, p) / det;
    const glm::dvec3 q = glm::cross(s, e1);
    const double v = glm::dot(d, q) / det;
    const double dist = glm::dot(e2, q) / det;
    return u >= 0 && v >= 0 && u + v <= 1 && dist >= c.n && dist <= c.f;
}

// 1 when the pixel center and the corners of a square of half-size eps around it are all inside,
// 0 when none is, -1 (a pixel on the border, not judged) otherwise. eps = 1/50 pixel is ten times
// the largest snapping displacement (1/512).
int classify(const std::function<bool(double, double)>& inside, int px, int py, double eps = 0.02) {
    const double cx = px + 0.5, cy = py + 0.5;
    const int in = inside(cx, cy) + inside(cx - eps, cy - eps) + inside(cx + eps, cy - eps) +
                   inside(cx - eps, cy + eps) + inside(cx + eps, cy + eps);
    return in == 5 ? 1 : in == 0 ? 0 : -1;
}

// --- The fixture -------------------------------------------------------------------------------

class RasterTest : public testing::TestWithParam<Variant> {
  protected:
    void SetUp() override {
        if (!cpuRuns(GetParam().isa))
            GTEST_SKIP() << "this CPU does not run the " << isaName(GetParam().isa) << " kernels";
        gz_ = std::make_unique<Gz>(Options{GetParam().backend, GetParam().isa});
        ASSERT_EQ(gz_->isa(), GetParam().isa);
        ASSERT_EQ(gz_->backend(), GetParam().backend);
    }

    Gz& gz() { return *gz_; }

    // A W x H frame whose object units are pixels: with identity view and model,
    // orthographic(0, W, 0, H, -1, 1) gives x_ndc = 2x/W - 1, y_ndc = 2y/H - 1, z_ndc = -z, so
    // xs = (x_ndc + 1) W/2 = x, ys = (1 - y_ndc) H/2 = H - y, and the API depth -z_ndc = z.
    void pixelSpace(int W, int H) {
        gz().clearColor({0, 0, 0, 0});
        gz().clearDepth(-1.f);
        gz().initFrameSize(W, H, gz::PixelFormat::Rgba32F);
        gz().orthographic(0.f, float(W), 0.f, float(H), -1.f, 1.f);
        gz().disable(GZ_DEPTH_TEST | GZ_LIGHTING);
    }

    void perspectiveSpace(const Camera& c) {
        gz().clearColor({0, 0, 0, 0});
        gz().clearDepth(-1.f);
        gz().initFrameSize(c.W, c.H, gz::PixelFormat::Rgba32F);
        gz().perspective(c.fovy, float(c.W) / float(c.H), c.n, c.f);
        gz().disable(GZ_DEPTH_TEST | GZ_LIGHTING);
    }

    // The pixels one draw of m covers in a cleared frame.
    Mask drawAlone(const Mesh& m) {
        gz().clear();
        gz().drawMesh(m);
        return coverage(gz().toImage());
    }

    // How many of the tiling's triangles cover each pixel, each drawn alone in its own frame.
    std::vector<int> coverCounts(const Tiling& t) {
        std::vector<int> count;
        for (size_t i = 0; i < t.tris.size(); ++i) {
            const Mask m = drawAlone(oneTriangle(t, i));
            count.resize(m.size());
            for (size_t p = 0; p < m.size(); ++p) count[p] += m[p];
        }
        return count;
    }

    // Every pixel of the frame is covered by exactly one triangle of the tiling (whose outer
    // boundary contains the frame): counted triangle by triangle, and again with the whole tiling
    // in one indexed draw, which must cover every pixel and write exactly W*H fragments.
    void expectEachPixelOnce(int W, int H, const Tiling& t) {
        ASSERT_TRUE(t.valid) << "test generator: a triangle folds over";
        pixelSpace(W, H);
        const std::vector<int> count = coverCounts(t);
        ASSERT_EQ(count.size(), size_t(W) * H);
        int holes = 0, doubles = 0;
        std::ostringstream where;
        for (size_t p = 0; p < count.size(); ++p) {
            if (count[p] == 1) continue;
            (count[p] == 0 ? holes : doubles)++;
            if (holes + doubles <= 12)
                where << " (" << p % W << "," << p / W << "): " << count[p] << " times";
        }
        EXPECT_EQ(holes, 0) << t.tris.size() << " triangles;" << where.str();
        EXPECT_EQ(doubles, 0) << t.tris.size() << " triangles;" << where.str();

        gz().clear();
        gz().resetStats();
        gz().drawMesh(indexedMesh(t));
        const Mask all = coverage(gz().toImage());
        EXPECT_EQ(countOf(all), size_t(W) * H) << "the whole tiling leaves holes";
        const FrameStats st = gz().stats();
        EXPECT_EQ(st.triangles, t.tris.size());
        EXPECT_EQ(st.fragments, uint64_t(W) * H) << "some pixel is shaded twice or never";
    }

    // Every pixel the ray-cast reference calls inside is covered, every one it calls outside is
    // not (pixels on the border are not judged). Returns the number of pixels judged inside.
    size_t expectMatchesRayCast(const Mask& got, const Camera& c,
                                const std::vector<std::array<glm::dvec3, 3>>& tris) {
        auto inside = [&](double sx, double sy) {
            for (const auto& t : tris)
                if (rayHits(c, t, sx, sy)) return true;
            return false;
        };
        size_t in = 0, border = 0, wrong = 0;
        std::ostringstream where;
        for (int y = 0; y < c.H; ++y)
            for (int x = 0; x < c.W; ++x) {
                const int k = classify(inside, x, y);
                if (k < 0) {
                    ++border;
                    continue;
                }
                in += k;
                if (got[size_t(y) * c.W + x] != k && wrong++ < 12)
                    where << " (" << x << "," << y << (k ? ": missing)" : ": extra)");
            }
        EXPECT_EQ(wrong, 0u) << where.str();
        EXPECT_LT(border, size_t(c.W + c.H) * 3) << "test: too many border pixels to judge";
        return in;
    }

    std::unique_ptr<Gz> gz_;
};

// --- 1. Watertightness -------------------------------------------------------------------------

// Vertices anywhere (float positions), both diagonal directions, consistent winding: a shared edge
// is listed a->b by one neighbor and b->a by the other.
TEST_P(RasterTest, WatertightJitteredGrid) {
    expectEachPixelOnce(97, 61, jitteredGrid(97, 61, 12, 8, 0.3, Snap::None, 1, false));
}

// Half the triangles listed clockwise: shared edges in the same order in both neighbors, too.
TEST_P(RasterTest, WatertightJitteredGridMixedWinding) {
    expectEachPixelOnce(97, 61, jitteredGrid(97, 61, 12, 8, 0.3, Snap::None, 2, true));
    expectEachPixelOnce(64, 48, jitteredGrid(64, 48, 9, 7, 0.3, Snap::None, 3, true));
}

// Cells of about 50x40 pixels over several 64-pixel tiles: each row of such a triangle is
// first narrowed to the stamp columns its edges reach (raster.inl), and no covered stamp may be
// left out, including where an edge runs exactly through pixel centers.
TEST_P(RasterTest, WatertightLargeCells) {
    expectEachPixelOnce(301, 157, jitteredGrid(301, 157, 6, 4, 0.4, Snap::None, 21, false));
    expectEachPixelOnce(301, 157, jitteredGrid(301, 157, 6, 4, 0.4, Snap::None, 22, true));
    expectEachPixelOnce(301, 157, jitteredGrid(301, 157, 6, 4, 0.3, Snap::PixelCenter, 23, true));
    expectEachPixelOnce(301, 157, jitteredGrid(301, 157, 5, 5, 0.0, Snap::PixelCenter, 24, false));
}

// A regular grid of pixel centers: 10x8-pixel cells from (-1.5, -1.5), so every horizontal and
// vertical edge runs along a row or column of pixel centers and the diagonals (slope 4/5) pass
// through a pixel center every 5 columns: the top-left rule alone decides those pixels.
TEST_P(RasterTest, WatertightPixelCenterGrid) {
    expectEachPixelOnce(97, 61, jitteredGrid(97, 61, 10, 8, 0.0, Snap::PixelCenter, 4, false));
    expectEachPixelOnce(97, 61, jitteredGrid(97, 61, 10, 8, 0.0, Snap::PixelCenter, 5, true));
}

// Jittered vertices moved onto pixel centers: edges of many slopes through pixel centers.
TEST_P(RasterTest, WatertightJitteredPixelCenterGrid) {
    expectEachPixelOnce(97, 61, jitteredGrid(97, 61, 10, 8, 0.25, Snap::PixelCenter, 6, false));
    expectEachPixelOnce(97, 61, jitteredGrid(97, 61, 10, 8, 0.25, Snap::PixelCenter, 7, true));
}

// Vertices on exact 1/256 positions (what snapping leaves unchanged).
TEST_P(RasterTest, WatertightSubpixelGrid) {
    expectEachPixelOnce(97, 61, jitteredGrid(97, 61, 12, 8, 0.3, Snap::Subpixel, 8, false));
    expectEachPixelOnce(97, 61, jitteredGrid(97, 61, 12, 8, 0.3, Snap::Subpixel, 9, true));
}

// A fan of slivers around an interior point: random perimeter points plus clusters 1/256 pixel
// and 1/100 pixel apart, so many triangles are far thinner than a pixel.
TEST_P(RasterTest, WatertightFanOfSlivers) {
    const int W = 97, H = 61;
    const double x0 = -1.5, y0 = -1.5, x1 = W + 1.5, y1 = H + 1.5;
    const double perimeter = 2 * ((x1 - x0) + (y1 - y0));
    for (Snap snap : {Snap::None, Snap::Subpixel}) {
        std::mt19937 rng(10);
        std::uniform_real_distribution<double> u(0.0, perimeter);
        std::vector<double> along;
        for (int i = 0; i < 120; ++i) along.push_back(u(rng));
        for (int c = 0; c < 8; ++c) {
            const double base = u(rng);
            for (int k = 0; k < 12; ++k) along.push_back(std::fmod(base + k / 256.0, perimeter));
        }
        for (int c = 0; c < 8; ++c) {
            const double base = u(rng);
            for (int k = 0; k < 12; ++k) along.push_back(std::fmod(base + k * 0.01, perimeter));
        }
        SCOPED_TRACE(snap == Snap::None ? "float positions" : "1/256 positions");
        expectEachPixelOnce(W, H, fan({41.37, 23.81}, x0, y0, x1, y1, along, snap, H));
    }
}

// A fan around the pixel center (40.5, 30.5) to every pixel center on the perimeter: ~330
// triangles meet at one pixel center, and many edges pass through further pixel centers.
TEST_P(RasterTest, WatertightFanAroundPixelCenter) {
    const int W = 97, H = 61;
    const double x0 = -1.5, y0 = -1.5, x1 = W + 1.5, y1 = H + 1.5;
    std::vector<double> along;
    for (int L = 1; L < 2 * (W + 3 + H + 3); ++L) along.push_back(L);
    const Tiling t = fan({40.5, 30.5}, x0, y0, x1, y1, along, Snap::None, H);
    EXPECT_GT(t.tris.size(), 300u);
    expectEachPixelOnce(W, H, t);
}

// Outer vertices 30000 and 2000000 pixels away, beyond the guard band (and, unclipped, beyond
// what 32-bit edge arithmetic holds): the shared edges are clipped, and must still meet exactly.
TEST_P(RasterTest, WatertightFanBeyondGuardBand) {
    const int W = 97, H = 61;
    for (double scale : {1.0, 2000000.0 / 30000}) {
        std::mt19937 rng(11);
        const double x0 = -30000.25 * scale, y0 = -29000.75 * scale, x1 = 30100.5 * scale,
                     y1 = 31000.125 * scale;
        std::uniform_real_distribution<double> u(0.0, 2 * ((x1 - x0) + (y1 - y0)));
        std::vector<double> along;
        for (int i = 0; i < 60; ++i) along.push_back(u(rng));
        SCOPED_TRACE("outer vertices " + std::to_string(x1) + " pixels away");
        expectEachPixelOnce(W, H, fan({50.3, 20.7}, x0, y0, x1, y1, along, Snap::None, H));
    }
}

// --- 2. The top-left rule ----------------------------------------------------------------------

// A rectangle whose edges run through pixel centers: screen x in [2.5, 6.5], y in [3.5, 7.5]
// (y down). Pixel (px, py) is sampled at (px + 0.5, py + 0.5); a center on the left (x = 2.5,
// px = 2) or top (y = 3.5, py = 3) edge is covered, on the right (px = 6) or bottom (py = 7)
// edge it is not: columns 2..5 and rows 3..6, 16 pixels. The diagonal from the top-left corner
// (2.5, 3.5) to the bottom-right one (6.5, 7.5) passes through the centers (3.5, 4.5),
// (4.5, 5.5), (5.5, 6.5): it is the left edge of the upper-right triangle (interior to its right)
// and the right edge of the lower-left one, so those pixels belong to the upper-right triangle.
TEST_P(RasterTest, TopLeftRectangleThroughPixelCenters) {
    const int W = 19, H = 11;
    pixelSpace(W, H);
    const glm::dvec3 tl = fromScreen(2.5, 3.5, H), tr = fromScreen(6.5, 3.5, H);
    const glm::dvec3 bl = fromScreen(2.5, 7.5, H), br = fromScreen(6.5, 7.5, H);
    const Mask upper = drawAlone(triangleMesh({{tl, tr, br}}));
    const Mask lower = drawAlone(triangleMesh({{tl, br, bl}}));
    // Upper-right: px - 2 >= py - 3 (on or right of the diagonal), columns 2..5, rows 3..6.
    EXPECT_EQ(maskDiff(upper,
                       maskOf(W, H,
                              [](int x, int y) {
                                  return x >= 2 && x <= 5 && y >= 3 && y <= 6 && x - 2 >= y - 3;
                              }),
                       W),
              "");
    EXPECT_EQ(countOf(upper), 10u); // 4 + 3 + 2 + 1
    // Lower-left: strictly left of the diagonal.
    EXPECT_EQ(maskDiff(lower,
                       maskOf(W, H,
                              [](int x, int y) {
                                  return x >= 2 && x <= 5 && y >= 3 && y <= 6 && x - 2 < y - 3;
                              }),
                       W),
              "");
    EXPECT_EQ(countOf(lower), 6u); // 0 + 1 + 2 + 3
    // Both at once: the rectangle, 16 pixels, each shaded once.
    gz().clear();
    gz().resetStats();
    gz().drawMesh(triangleMesh({{tl, tr, br}, {tl, br, bl}}));
    EXPECT_EQ(maskDiff(coverage(gz().toImage()), rectMask(W, H, 2, 5, 3, 6), W), "");
    EXPECT_EQ(gz().stats().fragments, 16u);
}

// Right triangles with their legs through pixel centers (y down):
// - (2.5, 2.5), (10.5, 2.5), (2.5, 10.5): top edge y = 2.5 and left edge x = 2.5 are kept, the
//   hypotenuse x + y = 13 (on its right) is not: px >= 2, py >= 2, (px+.5) + (py+.5) < 13, i.e.
//   i + j < 8 for i = px - 2, j = py - 2: 8 + 7 + ... + 1 = 36 pixels.
// - (10.5, 10.5), (2.5, 10.5), (10.5, 2.5): bottom edge y = 10.5 and right edge x = 10.5 dropped,
//   the hypotenuse is now on its left side, kept: px <= 9, py <= 9, px + py >= 12, i.e. u + v <= 6
//   for u = 9 - px, v = 9 - py: 7 + 6 + ... + 1 = 28 pixels. Together: the 8x8 square, once.
// Either vertex order gives the same pixels (no back-face culling, the rule is per edge).
TEST_P(RasterTest, TopLeftRightTriangles) {
    const int W = 19, H = 13;
    pixelSpace(W, H);
    const glm::dvec3 a = fromScreen(2.5, 2.5, H), b = fromScreen(10.5, 2.5, H);
    const glm::dvec3 c = fromScreen(2.5, 10.5, H), d = fromScreen(10.5, 10.5, H);
    const Mask wantUpper =
        maskOf(W, H, [](int x, int y) { return x >= 2 && y >= 2 && x + y < 12; });
    const Mask wantLower =
        maskOf(W, H, [](int x, int y) { return x <= 9 && y <= 9 && x + y >= 12; });
    ASSERT_EQ(countOf(wantUpper), 36u);
    ASSERT_EQ(countOf(wantLower), 28u);
    const std::array<glm::dvec3, 3> upperOrders[] = {{a, b, c}, {a, c, b}, {b, c, a}, {c, b, a}};
    for (const auto& t : upperOrders)
        EXPECT_EQ(maskDiff(drawAlone(triangleMesh({t})), wantUpper, W), "");
    const std::array<glm::dvec3, 3> lowerOrders[] = {{d, c, b}, {d, b, c}, {c, b, d}, {b, c, d}};
    for (const auto& t : lowerOrders)
        EXPECT_EQ(maskDiff(drawAlone(triangleMesh({t})), wantLower, W), "");
    gz().clear();
    gz().drawMesh(triangleMesh({{a, b, c}, {d, b, c}}));
    EXPECT_EQ(maskDiff(coverage(gz().toImage()), rectMask(W, H, 2, 9, 2, 9), W), "");
}

// Rectangles whose edges sit on a pixel center's row or column, or 1/256 pixel to either side.
// Left x = 2.5 + dl keeps column 2 iff dl <= 0 (on the edge: a left edge, kept); right x = 7.5 +
// dr keeps column 7 iff dr > 0 (on it: a right edge, dropped); top y = 1.5 + dt keeps row 1 iff
// dt <= 0; bottom y = 5.5 + db keeps row 5 iff db > 0. So columns 2 + (dl > 0) .. 6 + (dr > 0),
// rows 1 + (dt > 0) .. 4 + (db > 0). Offsets of 1/1024 snap away to 0 (round to the nearest
// 1/256, setup.h) and 3/1024 snap to 1/256; both are far from a rounding tie.
TEST_P(RasterTest, TopLeftSubpixelOffsets) {
    const int W = 19, H = 11;
    pixelSpace(W, H);
    struct Offset {
        double d;
        int sign; // of the snapped offset
    };
    const Offset offsets[] = {{-1.0 / 256, -1}, {0.0, 0},        {1.0 / 256, 1},   {1.0 / 1024, 0},
                              {-1.0 / 1024, 0}, {3.0 / 1024, 1}, {-3.0 / 1024, -1}};
    for (const Offset& l : offsets)
        for (const Offset& r : offsets)
            for (const Offset& t : {offsets[0], offsets[1], offsets[2], offsets[5]})
                for (const Offset& b : {offsets[0], offsets[1], offsets[2], offsets[6]}) {
                    const Mask got = drawAlone(
                        triangleMesh(screenRect(2.5 + l.d, 7.5 + r.d, 1.5 + t.d, 5.5 + b.d, H)));
                    const Mask want = rectMask(W, H, 2 + (l.sign > 0), 6 + (r.sign > 0),
                                               1 + (t.sign > 0), 4 + (b.sign > 0));
                    EXPECT_EQ(maskDiff(got, want, W), "")
                        << "offsets l " << l.d << " r " << r.d << " t " << t.d << " b " << b.d;
                }
}

// A one-pixel-wide column [2.5, 3.5] x [1.5, 6.5] covers exactly column 2, rows 1..5; a zero-area
// triangle (all three vertices on one line of pixel centers) covers nothing.
TEST_P(RasterTest, TopLeftThinShapes) {
    const int W = 19, H = 11;
    pixelSpace(W, H);
    EXPECT_EQ(maskDiff(drawAlone(triangleMesh(screenRect(2.5, 3.5, 1.5, 6.5, H))),
                       rectMask(W, H, 2, 2, 1, 5), W),
              "");
    const Mask none = drawAlone(triangleMesh(
        {{fromScreen(1.5, 2.5, H), fromScreen(5.5, 2.5, H), fromScreen(9.5, 2.5, H)}}));
    EXPECT_EQ(countOf(none), 0u);
}

// --- 3. Near and far clipping ------------------------------------------------------------------

// A ground triangle y = -1 with vertices (-40, -1, -60), (40, -1, -60), (0, -1, 20): its apex is
// behind the eye. gluPerspective(90, 1.5, 2, 100) on 96x64: tan(45) = 1, a pixel center (px+.5,
// py+.5) looks along ((2(px+.5)/96 - 1) 1.5, 1 - 2(py+.5)/64, -1), which meets y = -1 at
// distance s = 1/(2(py+.5)/64 - 1) (-z = s) when that is positive. Hand checks:
// - rows 0..31 look up or at the horizon (py = 31: y_ndc = +1/64): empty.
// - row 32: s = 64, beyond the far edge z = -60: empty.
// - row 33: s = 64/3, x = s * 1.5 x_ndc = 32 x_ndc, the half-width (20 - z)/2 = 124/6 there, so
//   |x_ndc| < 31/48: xs = 48 (1 + x_ndc) in (17, 79): columns 17..78.
// - row 47: s = 64/31 = 2.06 > n = 2, |x| <= 3.1 < half-width 11.03: the whole row.
// - rows 48..63: s <= 64/33 < 2 is in front of the near plane: empty. Without clipping at the
//   near plane these rows would fill (the triangle continues to z = 20).
// And the whole frame against the ray-cast reference.
TEST_P(RasterTest, NearPlaneGroundTriangle) {
    const Camera cam{96, 64, 90.f, 2.f, 100.f};
    perspectiveSpace(cam);
    const std::array<glm::dvec3, 3> ground{{{-40, -1, -60}, {40, -1, -60}, {0, -1, 20}}};
    const Mask got = drawAlone(triangleMesh({ground}));
    const int W = cam.W;
    auto row = [&](int y) {
        std::vector<int> cols;
        for (int x = 0; x < W; ++x)
            if (got[size_t(y) * W + x]) cols.push_back(x);
        return cols;
    };
    for (int y = 0; y <= 32; ++y) EXPECT_TRUE(row(y).empty()) << "row " << y;
    std::vector<int> want33;
    for (int x = 17; x <= 78; ++x) want33.push_back(x);
    EXPECT_EQ(row(33), want33);
    EXPECT_EQ(row(47).size(), size_t(W));
    for (int y = 48; y < cam.H; ++y) EXPECT_TRUE(row(y).empty()) << "row " << y;
    EXPECT_GT(expectMatchesRayCast(got, cam, {ground}), 500u);
}

// The apex behind the eye, exactly in the eye plane (w = 0), and between the eye and the near
// plane: the visible part is always what the ray-cast reference sees.
TEST_P(RasterTest, NearPlaneCrossingMatchesRayCast) {
    const Camera cam{97, 61, 75.f, 1.5f, 80.f};
    perspectiveSpace(cam);
    for (double apexZ : {30.0, 0.0, -0.5, -1.0}) {
        const std::array<glm::dvec3, 3> tris[] = {
            {{{-30, -1, -50}, {25, -1.5, -45}, {1, -0.5, apexZ}}}, // a floor, tilted
            {{{-6, -3, -8}, {5, -4, -9}, {0.5, 4, apexZ}}}, // a wall over the eye, 1.8..3.5 from it
        };
        for (const auto& t : tris) {
            SCOPED_TRACE("apex z " + std::to_string(apexZ));
            EXPECT_GT(expectMatchesRayCast(drawAlone(triangleMesh({t})), cam, {t}), 100u);
        }
    }
}

// Triangles that lie wholly in front of the near plane (between the eye and it), wholly behind
// the eye, or beyond the far plane draw nothing. The one behind the eye, (+-3, -3, 5), (0, 3, 5),
// would land on screen mirrored (x/w = x/-5) if it were divided by w without clipping.
TEST_P(RasterTest, ClippedAwayDrawsNothing) {
    const Camera cam{97, 61, 90.f, 2.f, 100.f};
    perspectiveSpace(cam);
    const std::array<glm::dvec3, 3> tris[] = {
        {{{-100, -100, -1.5}, {100, -100, -1.5}, {0, 100, -1.5}}},      // -z = 1.5 < n
        {{{-3, -3, 5}, {3, -3, 5}, {0, 3, 5}}},                         // behind the eye
        {{{-1, -1, -1}, {1, -1, 3}, {0, 1, -1.9}}},                     // all -z < n, some behind
        {{{-1000, -1000, -150}, {1000, -1000, -150}, {0, 1000, -150}}}, // -z = 150 > f
        {{{-1000, -1000, -101}, {1000, -1000, -300}, {0, 1000, -120}}}, // all beyond f
    };
    for (const auto& t : tris) EXPECT_EQ(countOf(drawAlone(triangleMesh({t}))), 0u);
    // The same triangles in front of the near plane draw (so the above is not vacuous).
    const std::array<glm::dvec3, 3> visible{
        {{-1000, -1000, -50}, {1000, -1000, -50}, {0, 1000, -50}}};
    EXPECT_EQ(countOf(drawAlone(triangleMesh({visible}))), size_t(cam.W) * cam.H);
}

// A wall receding across the far plane: (x, z) = (-12 + 24 s, -20 - 160 s) for s in [0, 1],
// y in [-2, 2], under gluPerspective(90, 1.5, 1, 100) on 96x64. It crosses -z = 100 at s = 1/2,
// x = 0: screen x = 48. Column 47 (x_ndc = -1/96) looks along (-t/64, ., -t): on the wall at
// -t/64 = -12 + 24 s, t = 20 + 160 s -> s = 0.441, t = 90.6 < 100: drawn. Column 48 (x_ndc =
// +1/96): s = 0.573, t = 111.6 > 100: cut (it would be drawn without the far plane, as s < 1).
// Column 29 (x_ndc = -37/96): s = 0.0038 >= 0, drawn; column 28 (x_ndc = -39/96): s < 0, off the
// wall. In rows 31 and 32 (y_ndc = +-1/64, so |y| = t/64 <= 1.42 < 2) that is columns 29..47.
TEST_P(RasterTest, FarPlaneCutsWall) {
    const Camera cam{96, 64, 90.f, 1.f, 100.f};
    perspectiveSpace(cam);
    const glm::dvec3 a{-12, -2, -20}, b{-12, 2, -20}, c{12, -2, -180}, d{12, 2, -180};
    const std::vector<std::array<glm::dvec3, 3>> wall{{a, c, d}, {a, d, b}};
    const Mask got = drawAlone(triangleMesh(wall));
    for (int y : {31, 32})
        for (int x = 0; x < cam.W; ++x)
            EXPECT_EQ(got[size_t(y) * cam.W + x], x >= 29 && x <= 47) << x << "," << y;
    EXPECT_GE(expectMatchesRayCast(got, cam, wall), 2u * 19u); // at least rows 31 and 32
}

// A ground tiling crossing the near (n = 2) and far (f = 20) planes: x in [-12, 12], z in
// [-60, 20] (partly behind the eye), y = -1, 8x8 jittered cells. The clipped shared edges must
// still meet: every pixel inside the clipped rectangle's image once, nothing outside.
TEST_P(RasterTest, WatertightAcrossNearAndFarPlanes) {
    const Camera cam{97, 61, 90.f, 2.f, 20.f};
    perspectiveSpace(cam);
    std::mt19937 rng(12);
    std::uniform_real_distribution<double> u(-0.25, 0.25);
    const int n = 8;
    Tiling t;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            double x = -12 + 24.0 * i / n, z = 20 - 80.0 * j / n;
            if (i > 0 && i < n) x += 3 * u(rng);
            if (j > 0 && j < n) z += 10 * u(rng);
            t.v.push_back({x, -1, z});
        }
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const uint32_t a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
            if ((i + j) % 2) {
                t.tris.push_back({a, b, c});
                t.tris.push_back({a, c, d});
            } else {
                t.tris.push_back({a, b, d});
                t.tris.push_back({b, c, d});
            }
        }
    const std::vector<int> count = coverCounts(t);
    const std::vector<std::array<glm::dvec3, 3>> rect{
        {{{-12, -1, 20}, {12, -1, 20}, {12, -1, -60}}},
        {{{-12, -1, 20}, {12, -1, -60}, {-12, -1, -60}}}};
    auto inside = [&](double sx, double sy) {
        return rayHits(cam, rect[0], sx, sy) || rayHits(cam, rect[1], sx, sy);
    };
    int inCount = 0, bad = 0;
    std::ostringstream where;
    for (int y = 0; y < cam.H; ++y)
        for (int x = 0; x < cam.W; ++x) {
            const int k = classify(inside, x, y);
            const int c = count[size_t(y) * cam.W + x];
            inCount += k == 1;
            if ((k >= 0 && c != k) || c > 1)
                if (bad++ < 12) where << " (" << x << "," << y << "): " << c << " want " << k;
        }
    EXPECT_EQ(bad, 0) << where.str();
    EXPECT_GT(inCount, 600);
}

// Orthographic clipping: under pixelSpace() the view volume is -1 <= z <= 1. A rectangle over
// screen x in [0, 70], rows 4..11 (y in [4, 12]), with z = (x - 35)/8 (from -4.375 to 4.375) keeps
// x in [27, 43]: columns 27..42 (centers 27.5..42.5), rows 4..11, 128 pixels, with depth
// z(px + .5) = (px + .5 - 35)/8 (depth is linear on the screen).
TEST_P(RasterTest, OrthographicDepthRangeClips) {
    const int W = 70, H = 16;
    pixelSpace(W, H);
    auto zAt = [](double x) { return (x - 35) / 8; };
    const glm::dvec3 tl = fromScreen(0, 4, H, zAt(0)), tr = fromScreen(70, 4, H, zAt(70));
    const glm::dvec3 bl = fromScreen(0, 12, H, zAt(0)), br = fromScreen(70, 12, H, zAt(70));
    gz().enable(GZ_DEPTH_TEST);
    const Mask got = drawAlone(triangleMesh({{tl, tr, br}, {tl, br, bl}}));
    EXPECT_EQ(maskDiff(got, rectMask(W, H, 27, 42, 4, 11), W), "");
    const std::vector<float> depth = gz().depthImage();
    for (int y = 4; y <= 11; ++y)
        for (int x = 27; x <= 42; ++x)
            EXPECT_NEAR(depth[size_t(y) * W + x], zAt(x + 0.5), 1e-5) << x << "," << y;
}

// --- 4. Depth ----------------------------------------------------------------------------------

// Under pixelSpace() the API depth is the object z. A: red, screen [4, 20] x [4, 14], z = 0.5;
// B: green, [10, 30] x [8, 19], z = -0.25. Integer bounds: A covers columns 4..19, rows 4..13;
// B columns 10..29, rows 8..18; they overlap in columns 10..19, rows 8..13.
class DepthScene {
  public:
    static constexpr int W = 37, H = 23;
    static Mesh a() { return triangleMesh(screenRect(4, 20, 4, 14, H, 0.5), {1, 0, 0, 1}); }
    static Mesh b() { return triangleMesh(screenRect(10, 30, 8, 19, H, -0.25), {0, 1, 0, 1}); }
};

glm::vec4 rgba(const Image& im, int x, int y) {
    const float* p = im.pixel(x, y);
    return {p[0], p[1], p[2], p[3]};
}

const glm::vec4 kRed{1, 0, 0, 1}, kGreen{0, 1, 0, 1}, kClear{0, 0, 0, 0};

// With the depth test the nearer (larger depth) A wins the overlap in either order.
TEST_P(RasterTest, DepthNearerWinsEitherOrder) {
    const int W = DepthScene::W, H = DepthScene::H;
    pixelSpace(W, H);
    gz().enable(GZ_DEPTH_TEST);
    for (bool aFirst : {true, false}) {
        gz().clear();
        gz().drawMesh(aFirst ? DepthScene::a() : DepthScene::b());
        gz().drawMesh(aFirst ? DepthScene::b() : DepthScene::a());
        const Image im = gz().toImage();
        const std::vector<float> d = gz().depthImage();
        SCOPED_TRACE(aFirst ? "A first" : "B first");
        EXPECT_EQ(rgba(im, 15, 11), kRed);   // overlap
        EXPECT_EQ(rgba(im, 10, 8), kRed);    // overlap corner
        EXPECT_EQ(rgba(im, 19, 13), kRed);   // overlap corner
        EXPECT_EQ(rgba(im, 6, 6), kRed);     // A only
        EXPECT_EQ(rgba(im, 25, 17), kGreen); // B only
        EXPECT_EQ(rgba(im, 20, 11), kGreen); // B only, just right of A
        EXPECT_EQ(rgba(im, 34, 2), kClear);
        EXPECT_EQ(d[11 * W + 15], 0.5f);
        EXPECT_EQ(d[17 * W + 25], -0.25f);
        EXPECT_EQ(d[2 * W + 34], -1.f);
    }
}

// Without the depth test the last draw wins, and depth is not written.
TEST_P(RasterTest, DepthOffLastWinsAndDepthUnwritten) {
    const int W = DepthScene::W, H = DepthScene::H;
    pixelSpace(W, H);
    for (bool aFirst : {true, false}) {
        gz().clear();
        gz().drawMesh(aFirst ? DepthScene::a() : DepthScene::b());
        gz().drawMesh(aFirst ? DepthScene::b() : DepthScene::a());
        const Image im = gz().toImage();
        SCOPED_TRACE(aFirst ? "A first" : "B first");
        EXPECT_EQ(rgba(im, 15, 11), aFirst ? kGreen : kRed);
        EXPECT_EQ(rgba(im, 6, 6), kRed);
        EXPECT_EQ(rgba(im, 25, 17), kGreen);
        for (float d : gz().depthImage()) ASSERT_EQ(d, -1.f);
    }
}

// The test is strict: a fragment at the stored depth is dropped, so the first of two equal-depth
// draws stays. Once with two different rectangles at the same constant z = 0.25, once with the
// same sloped rectangle (z from -0.6 to 0.3 across it) drawn red, then green.
TEST_P(RasterTest, DepthEqualKeepsFirst) {
    const int W = DepthScene::W, H = DepthScene::H;
    pixelSpace(W, H);
    gz().enable(GZ_DEPTH_TEST);
    gz().clear();
    gz().drawMesh(triangleMesh(screenRect(4, 20, 4, 14, H, 0.25), kRed));
    gz().drawMesh(triangleMesh(screenRect(10, 30, 8, 19, H, 0.25), kGreen));
    Image im = gz().toImage();
    EXPECT_EQ(rgba(im, 15, 11), kRed);
    EXPECT_EQ(rgba(im, 25, 17), kGreen);

    std::vector<std::array<glm::dvec3, 3>> sloped = {
        {fromScreen(3, 2, H, 0.3), fromScreen(33, 2, H, -0.6), fromScreen(33, 21, H, -0.1)},
        {fromScreen(3, 2, H, 0.3), fromScreen(33, 21, H, -0.1), fromScreen(3, 21, H, 0.1)}};
    gz().clear();
    gz().drawMesh(triangleMesh(sloped, kRed));
    gz().drawMesh(triangleMesh(sloped, kGreen));
    im = gz().toImage();
    size_t red = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const glm::vec4 c = rgba(im, x, y);
            EXPECT_NE(c, kGreen) << x << "," << y;
            red += c == kRed;
        }
    EXPECT_EQ(red, 30u * 19u); // columns 3..32, rows 2..20
}

// clearDepth(-100) lies behind everything, even the far plane (depth -1, z = -1 under
// pixelSpace()); the default clear depth -1 does not: a fragment at exactly -1 is not strictly
// nearer.
TEST_P(RasterTest, ClearDepthFarBehindEverything) {
    const int W = DepthScene::W, H = DepthScene::H;
    pixelSpace(W, H);
    gz().enable(GZ_DEPTH_TEST);
    for (double z : {-1.0, -0.999}) {
        const Mesh m = triangleMesh(screenRect(4, 20, 4, 14, H, z), kRed);
        gz().clearDepth(-100.f);
        const Mask got = drawAlone(m);
        EXPECT_EQ(maskDiff(got, rectMask(W, H, 4, 19, 4, 13), W), "") << "z " << z;
        const std::vector<float> d = gz().depthImage();
        EXPECT_EQ(d[6 * W + 6], float(z));
        EXPECT_EQ(d[20 * W + 30], -100.f);

        gz().clearDepth(-1.f);
        EXPECT_EQ(countOf(drawAlone(m)), z == -1.0 ? 0u : 16u * 10u) << "z " << z;
    }
}

// clearDepth(0.5) hides a fragment at depth 0 (z = 0) and lets one at 0.75 through.
TEST_P(RasterTest, ClearDepthHalfHidesDepthZero) {
    const int W = DepthScene::W, H = DepthScene::H;
    pixelSpace(W, H);
    gz().enable(GZ_DEPTH_TEST);
    gz().clearDepth(0.5f);
    EXPECT_EQ(countOf(drawAlone(triangleMesh(screenRect(4, 20, 4, 14, H, 0.0)))), 0u);
    for (float d : gz().depthImage()) ASSERT_EQ(d, 0.5f);
    EXPECT_EQ(countOf(drawAlone(triangleMesh(screenRect(4, 20, 4, 14, H, 0.75)))), 160u);
    const std::vector<float> d = gz().depthImage();
    EXPECT_EQ(d[6 * W + 6], 0.75f);
    EXPECT_EQ(d[20 * W + 30], 0.5f);
}

// Depth is -z_ndc under perspective too. gluPerspective(90, 1, 1, 3): z_clip = -2 z - 3, w = -z.
// At z = -2: z_clip = 1, w = 2, z_ndc = 1/2, depth -1/2. At z = -1.5: z_clip = 0, depth 0, the
// nearer one, which wins the depth test in either order.
TEST_P(RasterTest, DepthIsMinusNdcZUnderPerspective) {
    const Camera cam{41, 41, 90.f, 1.f, 3.f};
    perspectiveSpace(cam);
    gz().enable(GZ_DEPTH_TEST);
    auto wall = [](double z, glm::vec4 c) {
        return triangleMesh({{{{-10, -10, z}, {10, -10, z}, {0, 10, z}}}}, c);
    };
    for (bool farFirst : {true, false}) {
        gz().clear();
        gz().drawMesh(wall(farFirst ? -2 : -1.5, farFirst ? kGreen : kRed));
        gz().drawMesh(wall(farFirst ? -1.5 : -2, farFirst ? kRed : kGreen));
        EXPECT_EQ(rgba(gz().toImage(), 20, 20), kRed);
        EXPECT_NEAR(gz().depthImage()[20 * 41 + 20], 0.f, 1e-6);
    }
    gz().clear();
    gz().drawMesh(wall(-2, kGreen));
    const std::vector<float> d = gz().depthImage();
    for (int y = 0; y < 41; ++y)
        for (int x = 0; x < 41; ++x) EXPECT_NEAR(d[y * 41 + x], -0.5f, 1e-6) << x << "," << y;
}

// --- 5. Row 0 is the top -----------------------------------------------------------------------

// glOrtho(-1, 1, -1, 1, -1, 1) = diag(1, 1, -1): NDC = object x, y and z_ndc = -z, depth = z.
// On 40x30, xs = (x + 1) 20, ys = (1 - y) 15. The red triangle (-0.5, 0.25), (0.5, 0.25),
// (0, 0.75) spans ys 3.75..11.25: rows 4..10, the top half; pixel (20, 8) (x_ndc 0.025, y_ndc
// 0.433) is inside. The green one (-0.9, -0.9), (-0.1, -0.9), (-0.5, -0.1) lies bottom left:
// pixel (8, 25) (x_ndc -0.575, y_ndc -0.7, where it spans x in [-0.8, -0.2]) is inside. The red
// one at z = 0.3 has depth 0.3; depthImage() has row 0 at the top too.
TEST_P(RasterTest, RowZeroIsTop) {
    const int W = 40, H = 30;
    gz().clearColor({0, 0, 0, 0});
    gz().initFrameSize(W, H, gz::PixelFormat::Rgba32F);
    gz().orthographic(-1, 1, -1, 1, -1, 1);
    gz().enable(GZ_DEPTH_TEST);
    gz().drawMesh(triangleMesh({{{{-0.5, 0.25, 0.3}, {0.5, 0.25, 0.3}, {0, 0.75, 0.3}}}}, kRed));
    gz().drawMesh(triangleMesh({{{{-0.9, -0.9, 0}, {-0.1, -0.9, 0}, {-0.5, -0.1, 0}}}}, kGreen));
    const Image im = gz().toImage();
    size_t red = 0, green = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const glm::vec4 c = rgba(im, x, y);
            if (c == kRed) {
                ++red;
                EXPECT_TRUE(y >= 4 && y <= 10) << x << "," << y;
            } else if (c == kGreen) {
                ++green;
                EXPECT_TRUE(y >= 16 && x < 20) << x << "," << y;
            }
        }
    EXPECT_GT(red, 20u);
    EXPECT_GT(green, 20u);
    EXPECT_EQ(rgba(im, 20, 8), kRed);
    EXPECT_EQ(rgba(im, 20, 21), kClear);
    EXPECT_EQ(rgba(im, 8, 25), kGreen);
    EXPECT_EQ(rgba(im, 8, 4), kClear);
    const std::vector<float> d = gz().depthImage();
    EXPECT_NEAR(d[8 * W + 20], 0.3f, 1e-6);
    EXPECT_EQ(d[21 * W + 20], -1.f);
}

// The tiled frame read back pixel by pixel: on 133x71 (three tiles by two, the last ones partial,
// and stamps cut by the right and bottom borders), quads whose colors ramp with x and y put a
// different color in every pixel they cover, so any pixel read from a wrong lane, stamp or tile
// shows; their depths ramp with x and y too (an affine z, so both triangles of a quad share one
// plane). One quad covers x < 70, one the bottom-right tile's x >= 128, y >= 64 (cut stamps on
// both borders); the top-right tile is never drawn (it holds the clear values lazily).
TEST_P(RasterTest, ReadBackPlacesEveryPixel) {
    const int W = 133, H = 71;
    const auto covered = [](int px, int py) { return px < 70 || (px >= 128 && py >= 64); };
    pixelSpace(W, H);
    gz().clearColor({0.25f, 0.5f, 0.75f, 1});
    gz().clearDepth(-0.5f);
    gz().clear();
    gz().enable(GZ_DEPTH_TEST);
    Mesh quads; // object y = H - screen y: the bottom-right tile is object y < 71 - 64
    const float x[12] = {0, 70, 70, 0, 70, 0, 128, W, W, 128, W, 128};
    const float y[12] = {0, 0, H, 0, H, H, 0, 0, 7, 0, 7, 7};
    const auto depthAt = [&](float ox, float oy) { return 0.5f * ox / W + 0.25f * oy / H - 0.2f; };
    for (int k = 0; k < 12; ++k)
        quads.addVertex(x[k], y[k], depthAt(x[k], y[k]), 0, 0, 1, x[k] / W, y[k] / H, 0.5f, 1);
    gz().drawMesh(quads);
    const Image im = gz().toImage();
    const std::vector<float> d = gz().depthImage();
    ASSERT_EQ(im.width(), W);
    ASSERT_EQ(im.height(), H);
    ASSERT_EQ(d.size(), size_t(W) * H);
    for (int py = 0; py < H; ++py)
        for (int px = 0; px < W; ++px) {
            const glm::vec4 c = rgba(im, px, py);
            const float z = d[size_t(py) * W + px];
            if (covered(px, py)) { // colors 1/133 and 1/71 apart
                EXPECT_NEAR(c.r, (px + 0.5f) / W, 1e-4f) << px << "," << py;
                EXPECT_NEAR(c.g, (H - (py + 0.5f)) / H, 1e-4f) << px << "," << py;
                EXPECT_EQ(c.b, 0.5f);
                EXPECT_EQ(c.a, 1.f);
                // (Depths 0.5/133 and 0.25/71 apart.)
                EXPECT_NEAR(z, depthAt(px + 0.5f, H - (py + 0.5f)), 1e-5f) << px << "," << py;
            } else {
                EXPECT_EQ(c, glm::vec4(0.25f, 0.5f, 0.75f, 1)) << px << "," << py;
                EXPECT_EQ(z, -0.5f) << px << "," << py;
            }
        }
}

// --- 6. Perspective-correct interpolation ------------------------------------------------------

// gluPerspective(90, a = 99/61, 0.5, 10) on 99x61: x_ndc = x / (a (-z)), y_ndc = y / (-z).
// The quad A0 = (-a, -1, -1), A1 = (-a, 1, -1), B0 = (a, -1.5, -3), B1 = (a, 1.5, -3) lies in a
// vertical plane; A projects to xs = 0 (ys 0..61), B to x_ndc = 1/3, xs = 66 (ys 15.25..45.75),
// all 1/256-exact. Red ramps 0 at A to 1 at B, green the other way: on each triangle that is the
// affine t with x = -a + 2a t, z = -1 - 2t, so x_ndc = (2t - 1)/(2t + 1) and at a pixel center
// t = (1 + x_ndc) / (2 (1 - x_ndc)), x_ndc = 2 (px + .5)/99 - 1, whatever the row. Screen-space
// interpolation would give (px + .5)/66 instead: at px = 32, 0.244 versus 0.492.
// Depth: z_ndc = (10.5/-9.5 z + 10/-9.5) / (-z) at z = -1 - 2t, and depth = -z_ndc.
TEST_P(RasterTest, PerspectiveCorrectInterpolation) {
    const Camera cam{99, 61, 90.f, 0.5f, 10.f};
    perspectiveSpace(cam);
    gz().enable(GZ_DEPTH_TEST);
    const double a = cam.aspect();
    Mesh m;
    const glm::dvec3 a0{-a, -1, -1}, a1{-a, 1, -1}, b0{a, -1.5, -3}, b1{a, 1.5, -3};
    const glm::vec4 atA{0, 1, 0.5f, 1}, atB{1, 0, 0.5f, 1};
    for (const glm::dvec3* p : {&a0, &b0, &b1, &a0, &b1, &a1})
        addVertex(m, *p, p == &a0 || p == &a1 ? atA : atB);
    gz().clear();
    gz().drawMesh(m);
    const Image im = gz().toImage();
    const std::vector<float> depth = gz().depthImage();
    auto tAt = [](int px) {
        const double x = 2 * (px + 0.5) / 99 - 1;
        return (1 + x) / (2 * (1 - x));
    };
    for (int y = 16; y <= 45; ++y)
        for (int x = 0; x < cam.W; ++x) {
            const float* p = im.pixel(x, y);
            if (x >= 66) {
                EXPECT_EQ(p[3], 0.f) << x << "," << y;
                continue;
            }
            const double t = tAt(x), z = -1 - 2 * t;
            const double zNdc = (10.5 / -9.5 * z + 10 / -9.5) / -z;
            ASSERT_EQ(p[3], 1.f) << x << "," << y;
            EXPECT_NEAR(p[0], t, 1e-5) << x << "," << y;
            EXPECT_NEAR(p[1], 1 - t, 1e-5) << x << "," << y;
            EXPECT_NEAR(p[2], 0.5, 1e-5) << x << "," << y;
            EXPECT_NEAR(depth[size_t(y) * cam.W + x], -zNdc, 1e-5) << x << "," << y;
        }
    // At the screen midpoint the color is far from the screen-space midpoint of the colors:
    // x_ndc = -34/99, t = (65/99) / (2 * 133/99) = 65/266.
    EXPECT_NEAR(im.pixel(32, 30)[0], 65.0 / 266, 1e-5);
    EXPECT_GT(std::abs(im.pixel(32, 30)[0] - 32.5 / 66), 0.2);
}

// --- 7. Errors ---------------------------------------------------------------------------------

TEST_P(RasterTest, FrameSizeErrors) {
    const std::pair<int, int> bad[] = {{0, 10}, {10, 0}, {8193, 10}, {10, 8193}, {-1, 5}, {5, -1}};
    for (auto [w, h] : bad) EXPECT_THROW(gz().initFrameSize(w, h), Error) << w << "x" << h;
    EXPECT_NO_THROW(gz().initFrameSize(8192, 1));
    EXPECT_NO_THROW(gz().initFrameSize(1, 8192));
    EXPECT_NO_THROW(gz().initFrameSize(1, 1));
}

TEST_P(RasterTest, DrawBeforeInitFrameSizeThrows) {
    const Mesh m = triangleMesh({{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}}});
    EXPECT_THROW(gz().drawMesh(m), Error);
    gz().begin(GZ_TRIANGLES);
    gz().addVertex({0, 0, 0});
    gz().addVertex({1, 0, 0});
    gz().addVertex({0, 1, 0});
    EXPECT_THROW(gz().end(), Error);
    // Once the frame exists, the same draw works.
    gz().initFrameSize(8, 8);
    EXPECT_NO_THROW(gz().drawMesh(m));
}

TEST_P(RasterTest, PopMatrixOnEmptyStackThrows) {
    EXPECT_THROW(gz().popMatrix(), Error);
    gz().pushMatrix();
    EXPECT_NO_THROW(gz().popMatrix());
    EXPECT_THROW(gz().popMatrix(), Error);
}

INSTANTIATE_TEST_SUITE_P(Raster, RasterTest, testing::ValuesIn(kVariants), variantName);

} // namespace
} // namespace gz
