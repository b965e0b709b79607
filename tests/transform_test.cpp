// transform_test.cpp — the facade's matrices against hand-computed OpenGL values (gluLookAt,
// glOrtho, gluPerspective, the model stack), and, rendered on every backend and ISA level this
// CPU runs, the model and view matrices reaching the pixels and the normals going to eye space
// by the inverse transpose.
//
// glm::dmat4 is column-major: m[c][r] is row r, column c. The expected matrices below are
// written row by row, as on paper.
#include <gz/gz.h>

#include <gtest/gtest.h>

#include "variants.h"

#include <array>
#include <cmath>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace gz {
namespace {

using Rows = std::array<std::array<double, 4>, 4>;

void expectMatrix(const glm::dmat4& m, const Rows& rows, double tol = 1e-12) {
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c)
            EXPECT_NEAR(m[c][r], rows[r][c], tol) << "row " << r << ", column " << c;
}

void expectVec(const glm::dvec4& got, const glm::dvec4& want, double tol = 1e-12) {
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(got[i], want[i], tol) << "component " << i;
}

const Rows kIdentity{{{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}};

// OpenGL's initial matrices are identities.
TEST(Transform, DefaultsAreIdentity) {
    Gz gz;
    expectMatrix(gz.viewMatrix(), kIdentity, 0);
    expectMatrix(gz.modelMatrix(), kIdentity, 0);
    expectMatrix(gz.projectionMatrix(), kIdentity, 0);
}

// gluLookAt: f = normalize(center - eye), s = normalize(f x up), u = s x f; the rows are s, u, -f
// and the translation column is (-s.eye, -u.eye, f.eye).
// eye (0,0,5) at the origin, up y: f = (0,0,-1), s = (1,0,0), u = (0,1,0): a translation by
// (0, 0, -5).
TEST(Transform, LookAtDownTheZAxis) {
    Gz gz;
    gz.lookAt({0, 0, 5}, {0, 0, 0}, {0, 1, 0});
    expectMatrix(gz.viewMatrix(), {{{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, -5}, {0, 0, 0, 1}}});
}

// eye (10,10,10) at the origin, up y: f = -(1,1,1)/sqrt3, f x up = (1,0,-1)/sqrt3, so
// s = (1,0,-1)/sqrt2, u = s x f = (-1,2,-1)/sqrt6, -f = (1,1,1)/sqrt3; translation
// (-s.eye, -u.eye, f.eye) = (0, 0, -30/sqrt3 = -10 sqrt3). The eye maps to the origin and the
// origin to (0, 0, -10 sqrt3).
TEST(Transform, LookAtFromTheDiagonal) {
    Gz gz;
    gz.lookAt({10, 10, 10}, {0, 0, 0}, {0, 1, 0});
    const double r2 = std::sqrt(2.0), r3 = std::sqrt(3.0), r6 = std::sqrt(6.0);
    expectMatrix(gz.viewMatrix(), {{{1 / r2, 0, -1 / r2, 0},
                                    {-1 / r6, 2 / r6, -1 / r6, 0},
                                    {1 / r3, 1 / r3, 1 / r3, -10 * r3},
                                    {0, 0, 0, 1}}});
    expectVec(gz.viewMatrix() * glm::dvec4(10, 10, 10, 1), {0, 0, 0, 1});
    expectVec(gz.viewMatrix() * glm::dvec4(0, 0, 0, 1), {0, 0, -10 * r3, 1});
}

// eye (1,2,3) looking down -z at (1,2,2) with a tilted up (0, 2, 0.5): f = (0,0,-1),
// f x up = (2, 0, 0) -> s = (1,0,0), u = (0,1,0): up is made orthogonal, the view is a
// translation by -eye.
TEST(Transform, LookAtOrthogonalizesUp) {
    Gz gz;
    gz.lookAt({1, 2, 3}, {1, 2, 2}, {0, 2, 0.5f});
    expectMatrix(gz.viewMatrix(), {{{1, 0, 0, -1}, {0, 1, 0, -2}, {0, 0, 1, -3}, {0, 0, 0, 1}}});
}

// eye at the origin looking along +x with up z: f = (1,0,0), s = f x up = (0,-1,0),
// u = s x f = (0,0,1), -f = (-1,0,0). World x (ahead) goes to eye -z, world z (up) to eye y,
// world y (left) to eye -x.
TEST(Transform, LookAtSideways) {
    Gz gz;
    gz.lookAt({0, 0, 0}, {1, 0, 0}, {0, 0, 1});
    expectMatrix(gz.viewMatrix(), {{{0, -1, 0, 0}, {0, 0, 1, 0}, {-1, 0, 0, 0}, {0, 0, 0, 1}}});
}

TEST(Transform, LookAtResetsModelMatrix) {
    Gz gz;
    gz.translate({1, 2, 3});
    gz.rotate(30, {1, 0, 0});
    gz.scale({2, 2, 2});
    gz.lookAt({0, 0, 5}, {0, 0, 0}, {0, 1, 0});
    expectMatrix(gz.modelMatrix(), kIdentity, 0);
    expectMatrix(gz.viewMatrix(), {{{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, -5}, {0, 0, 0, 1}}});
}

// glOrtho(l, r, b, t, n, f): diagonal 2/(r-l), 2/(t-b), -2/(f-n), last column -(r+l)/(r-l),
// -(t+b)/(t-b), -(f+n)/(f-n). With (-2, 6, -1, 3, 0.5, 10.5): 2/8 = 0.25, 2/4 = 0.5,
// -2/10 = -0.2; -4/8 = -0.5, -2/4 = -0.5, -11/10 = -1.1.
TEST(Transform, OrthographicIsGlOrtho) {
    Gz gz;
    gz.translate({1, 0, 0});
    gz.orthographic(-2, 6, -1, 3, 0.5f, 10.5f);
    expectMatrix(gz.projectionMatrix(),
                 {{{0.25, 0, 0, -0.5}, {0, 0.5, 0, -0.5}, {0, 0, -0.2, -1.1}, {0, 0, 0, 1}}});
    // The projection leaves view and model alone.
    expectMatrix(gz.viewMatrix(), kIdentity, 0);
    expectMatrix(gz.modelMatrix(), {{{1, 0, 0, 1}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}}, 0);
    // The pixel-space projection used by the raster tests: x -> 2x/W - 1, y -> 2y/H - 1, z -> -z.
    gz.orthographic(0, 97, 0, 61, -1, 1);
    expectMatrix(gz.projectionMatrix(),
                 {{{2.0 / 97, 0, 0, -1}, {0, 2.0 / 61, 0, -1}, {0, 0, -1, 0}, {0, 0, 0, 1}}});
}

// gluPerspective(fovy, aspect, n, f): with c = cot(fovy/2): c/aspect, c, (f+n)/(n-f),
// 2fn/(n-f), and -1 in row 3, column 2. fovy 60, aspect 1.5, n 1, f 101: c = sqrt3,
// c/aspect = sqrt3/1.5, 102/-100 = -1.02, 202/-100 = -2.02.
TEST(Transform, PerspectiveIsGluPerspective) {
    Gz gz;
    gz.perspective(60, 1.5f, 1, 101);
    const double c = std::sqrt(3.0);
    expectMatrix(gz.projectionMatrix(),
                 {{{c / 1.5, 0, 0, 0}, {0, c, 0, 0}, {0, 0, -1.02, -2.02}, {0, 0, -1, 0}}});
    // fovy 90, aspect 1, n 2, f 6: c = 1, 8/-4 = -2, 24/-4 = -6.
    gz.perspective(90, 1, 2, 6);
    expectMatrix(gz.projectionMatrix(),
                 {{{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, -2, -6}, {0, 0, -1, 0}}});
    expectMatrix(gz.viewMatrix(), kIdentity, 0);
    expectMatrix(gz.modelMatrix(), kIdentity, 0);
}

// Post-multiplication: translate then scale gives M = T S, so p maps to T(S p):
// (1,1,1) -> (2,3,4) + (1,2,3) = (3,5,7), not S(T p) = (4,9,16).
TEST(Transform, TranslateThenScale) {
    Gz gz;
    gz.translate({1, 2, 3});
    gz.scale({2, 3, 4});
    expectMatrix(gz.modelMatrix(), {{{2, 0, 0, 1}, {0, 3, 0, 2}, {0, 0, 4, 3}, {0, 0, 0, 1}}}, 0);
    expectVec(gz.modelMatrix() * glm::dvec4(1, 1, 1, 1), {3, 5, 7, 1}, 0);
}

// Scale then translate: M = S T, p -> S(p + t): translation column (2*1, 3*2, 4*3).
TEST(Transform, ScaleThenTranslate) {
    Gz gz;
    gz.scale({2, 3, 4});
    gz.translate({1, 2, 3});
    expectMatrix(gz.modelMatrix(), {{{2, 0, 0, 2}, {0, 3, 0, 6}, {0, 0, 4, 12}, {0, 0, 0, 1}}}, 0);
}

// rotate(90, z) maps x to y and y to -x (right-handed, counterclockwise seen from +z), whatever
// the axis length; rotate(90, x) maps y to z; rotate(120, (1,1,1)) permutes x -> y -> z -> x.
TEST(Transform, Rotate) {
    for (glm::vec3 axis : {glm::vec3(0, 0, 1), glm::vec3(0, 0, 5)}) {
        Gz gz;
        gz.rotate(90, axis);
        expectVec(gz.modelMatrix() * glm::dvec4(1, 0, 0, 0), {0, 1, 0, 0}, 1e-15);
        expectVec(gz.modelMatrix() * glm::dvec4(0, 1, 0, 0), {-1, 0, 0, 0}, 1e-15);
        expectVec(gz.modelMatrix() * glm::dvec4(0, 0, 1, 1), {0, 0, 1, 1}, 1e-15);
    }
    Gz gz;
    gz.rotate(90, {1, 0, 0});
    expectVec(gz.modelMatrix() * glm::dvec4(0, 1, 0, 0), {0, 0, 1, 0}, 1e-15);
    expectVec(gz.modelMatrix() * glm::dvec4(0, 0, 1, 0), {0, -1, 0, 0}, 1e-15);
    gz.loadIdentity();
    gz.rotate(120, {1, 1, 1});
    expectVec(gz.modelMatrix() * glm::dvec4(1, 0, 0, 0), {0, 1, 0, 0}, 1e-12);
    expectVec(gz.modelMatrix() * glm::dvec4(0, 1, 0, 0), {0, 0, 1, 0}, 1e-12);
    expectVec(gz.modelMatrix() * glm::dvec4(0, 0, 1, 0), {1, 0, 0, 0}, 1e-12);
    gz.loadIdentity();
    gz.rotate(-90, {0, 0, 1});
    expectVec(gz.modelMatrix() * glm::dvec4(1, 0, 0, 0), {0, -1, 0, 0}, 1e-15);
}

// rotate then translate: M = R T, the origin goes to R (1,0,0) = (0,1,0).
TEST(Transform, RotateThenTranslate) {
    Gz gz;
    gz.rotate(90, {0, 0, 1});
    gz.translate({1, 0, 0});
    expectVec(gz.modelMatrix() * glm::dvec4(0, 0, 0, 1), {0, 1, 0, 1}, 1e-15);
}

TEST(Transform, PushPopLoadIdentity) {
    Gz gz;
    const Rows t{{{1, 0, 0, 1}, {0, 1, 0, 2}, {0, 0, 1, 3}, {0, 0, 0, 1}}};
    gz.translate({1, 2, 3});
    gz.pushMatrix();
    expectMatrix(gz.modelMatrix(), t, 0); // push copies the top
    gz.scale({2, 2, 2});
    expectMatrix(gz.modelMatrix(), {{{2, 0, 0, 1}, {0, 2, 0, 2}, {0, 0, 2, 3}, {0, 0, 0, 1}}}, 0);
    gz.popMatrix();
    expectMatrix(gz.modelMatrix(), t, 0);
    gz.pushMatrix();
    gz.loadIdentity(); // acts on the top only
    expectMatrix(gz.modelMatrix(), kIdentity, 0);
    gz.pushMatrix();
    gz.translate({5, 0, 0});
    gz.popMatrix();
    expectMatrix(gz.modelMatrix(), kIdentity, 0);
    gz.popMatrix();
    expectMatrix(gz.modelMatrix(), t, 0);
    gz.loadIdentity();
    expectMatrix(gz.modelMatrix(), kIdentity, 0);
    EXPECT_THROW(gz.popMatrix(), Error);
    // The model stack leaves view and projection alone.
    expectMatrix(gz.viewMatrix(), kIdentity, 0);
    expectMatrix(gz.projectionMatrix(), kIdentity, 0);
}

// --- Rendered: every backend at every ISA level ------------------------------------------------

using test::cpuRuns;
using test::kVariants;
using test::Variant;
using test::variantName;

constexpr int W = 37, H = 23;

class TransformRender : public testing::TestWithParam<Variant> {
  protected:
    void SetUp() override {
        if (!cpuRuns(GetParam().isa))
            GTEST_SKIP() << "this CPU does not run the " << isaName(GetParam().isa) << " kernels";
        gz_ = std::make_unique<Gz>(Options{GetParam().backend, GetParam().isa});
        ASSERT_EQ(gz_->isa(), GetParam().isa);
        // Pixel space (see raster_test.cpp): orthographic(0, W, 0, H, -1, 1) with identity view
        // puts eye (x, y) at screen (x, H - y), pixel (px, py) sampled at (px+.5, py+.5).
        gz_->clearColor({0, 0, 0, 0});
        gz_->initFrameSize(W, H, PixelFormat::Rgba32F);
        gz_->orthographic(0, W, 0, H, -1, 1);
    }

    Gz& gz() { return *gz_; }

    // Draws one triangle with the given normal at every vertex, white, alpha 1.
    void triangle(const std::array<glm::vec3, 3>& p, const glm::vec3& n) {
        gz().begin(GZ_TRIANGLES);
        gz().addNormal(n);
        gz().addColor({1, 1, 1, 1});
        for (const glm::vec3& v : p) gz().addVertex(v);
        gz().end();
    }

    // Columns x0..x1 and rows y0..y1 (inclusive) are covered, nothing else.
    void expectCovers(const Image& im, int x0, int x1, int y0, int y1) {
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x)
                EXPECT_EQ(im.pixel(x, y)[3], x >= x0 && x <= x1 && y >= y0 && y <= y1 ? 1.f : 0.f)
                    << x << "," << y;
    }

    std::unique_ptr<Gz> gz_;
};

// translate(10,0,0) then scale(2,1,1): x -> 2x + 10. The rectangle x in [1, 3], y in [5, 9] lands
// on x in [12, 16] (columns 12..15; S T would give [22, 26]) and screen y = 23 - y in [14, 18]
// (rows 14..17).
TEST_P(TransformRender, ModelMatrixReachesPixels) {
    gz().translate({10, 0, 0});
    gz().scale({2, 1, 1});
    triangle({{{1, 5, 0}, {3, 5, 0}, {3, 9, 0}}}, {0, 0, 1});
    triangle({{{1, 5, 0}, {3, 9, 0}, {1, 9, 0}}}, {0, 0, 1});
    expectCovers(gz().toImage(), 12, 15, 14, 17);
}

// translate(18,11,0) then rotate(90, z): (x, y) -> (18 - y, 11 + x). The rectangle x in [2, 6],
// y in [-1, 1] lands on x in [17, 19], y in [13, 17]: columns 17..18, screen y in [6, 10], rows
// 6..9.
TEST_P(TransformRender, RotationReachesPixels) {
    gz().translate({18, 11, 0});
    gz().rotate(90, {0, 0, 1});
    triangle({{{2, -1, 0}, {6, -1, 0}, {6, 1, 0}}}, {0, 0, 1});
    triangle({{{2, -1, 0}, {6, 1, 0}, {2, 1, 0}}}, {0, 0, 1});
    expectCovers(gz().toImage(), 17, 18, 6, 9);
}

// lookAt(eye (10,4,5), center (10,4,0), up y) is a translation by (-10,-4,-5). The rectangle
// x in [12, 16], y in [9, 13], z = 0 lands at eye x in [2, 6] (columns 2..5), y in [5, 9]
// (screen y in [14, 18], rows 14..17), z = -5. With glOrtho(0, W, 0, H, 1, 10):
// z_ndc = -2/9 z - 11/9 = -1/9, so depth = 1/9.
TEST_P(TransformRender, ViewMatrixReachesPixels) {
    gz().orthographic(0, W, 0, H, 1, 10);
    gz().lookAt({10, 4, 5}, {10, 4, 0}, {0, 1, 0});
    gz().enable(GZ_DEPTH_TEST);
    triangle({{{12, 9, 0}, {16, 9, 0}, {16, 13, 0}}}, {0, 0, 1});
    triangle({{{12, 9, 0}, {16, 13, 0}, {12, 13, 0}}}, {0, 0, 1});
    expectCovers(gz().toImage(), 2, 5, 14, 17);
    const std::vector<float> d = gz().depthImage();
    for (int y = 14; y <= 17; ++y)
        for (int x = 2; x <= 5; ++x) EXPECT_NEAR(d[y * W + x], 1.0 / 9, 1e-6) << x << "," << y;
}

// Normals under scale(2,1,1): the inverse transpose of diag(2,1,1) is diag(1/2,1,1), so the
// normal (1,1,0)/sqrt2 (or (3,3,0): normals need not be unit) becomes (1/2,1,0) ->
// N = (1,2,0)/sqrt5, not the wrongly scaled (2,1,0)/sqrt5. Lit with kA = 0, kD = 1, kS = 0 and
// one white light, every channel is max(N.L, 0):
// - light travelling (-1,0,0): L = (1,0,0), N.L = 1/sqrt5 = 0.447 (wrong normal: 0.894);
// - light travelling (0,-1,0): L = (0,1,0), N.L = 2/sqrt5 = 0.894 (wrong normal: 0.447).
// The triangle (5,3), (15,3), (5,18) scales to (10,3), (30,3), (10,18); pixel (14, 16) (at
// (14.5, 6.5)) and pixel (25, 18) (at (25.5, 4.5), outside the unscaled triangle) are inside it.
TEST_P(TransformRender, NormalsUseInverseTranspose) {
    const double r5 = std::sqrt(5.0);
    struct Case {
        glm::vec3 lightDirection;
        double want;
    };
    const Case cases[] = {{{-1, 0, 0}, 1 / r5}, {{0, -1, 0}, 2 / r5}};
    const float r2 = float(1 / std::sqrt(2.0));
    for (GzShadeModel model : {GZ_GOURAUD, GZ_PHONG})
        for (glm::vec3 normal : {glm::vec3(r2, r2, 0), glm::vec3(3, 3, 0)})
            for (const Case& c : cases) {
                SCOPED_TRACE(std::string(model == GZ_GOURAUD ? "Gouraud" : "Phong") + ", light " +
                             std::to_string(c.lightDirection.x) + " " +
                             std::to_string(c.lightDirection.y) + ", normal " +
                             std::to_string(normal.x));
                gz().clear();
                gz().loadIdentity();
                gz().enable(GZ_LIGHTING);
                gz().shadeModel(model);
                gz().material(0, 1, 0, 1);
                gz().clearLights();
                gz().addLight(c.lightDirection, {1, 1, 1});
                gz().scale({2, 1, 1});
                triangle({{{5, 3, 0}, {15, 3, 0}, {5, 18, 0}}}, normal);
                const Image im = gz().toImage();
                int lit = 0;
                for (int y = 0; y < H; ++y)
                    for (int x = 0; x < W; ++x) {
                        const float* p = im.pixel(x, y);
                        if (p[3] == 0.f) continue;
                        ++lit;
                        for (int k = 0; k < 3; ++k)
                            ASSERT_NEAR(p[k], c.want, 1e-5) << x << "," << y << " channel " << k;
                        ASSERT_EQ(p[3], 1.f);
                    }
                EXPECT_EQ(im.pixel(14, 16)[3], 1.f);
                EXPECT_EQ(im.pixel(25, 18)[3], 1.f);
                EXPECT_GT(lit, 100);
            }
}

// The same with a rotated view: lookAt(origin, (0,0,-1), up (1,0,0)) has rows s = (0,-1,0),
// u = (1,0,0), -f = (0,0,1): eye = (-y, x, z). The model scale(2,1,1) makes the world normal
// (1,2,0)/sqrt5, in the eye (-2,1,0)/sqrt5. The light travelling (-1,0,0) in the world travels
// (0,-1,0) in the eye: L = (0,1,0), N.L = 1/sqrt5 (as in the world: rotations keep dot
// products). A normal scaled wrongly gives 2/sqrt5, a light left unrotated L = (1,0,0) and
// N.L = -2/sqrt5 -> 0. The triangle (3,-8), (9,-8), (3,-30) goes to the world (6,-8), (18,-8),
// (6,-30), to the eye (8,6), (8,18), (30,6): pixel (12, 14) (eye (12.5, 8.5)) is inside.
TEST_P(TransformRender, NormalsAndLightsUnderRotatedView) {
    gz().lookAt({0, 0, 0}, {0, 0, -1}, {1, 0, 0});
    for (GzShadeModel model : {GZ_GOURAUD, GZ_PHONG}) {
        SCOPED_TRACE(model == GZ_GOURAUD ? "Gouraud" : "Phong");
        gz().clear();
        gz().loadIdentity();
        gz().enable(GZ_LIGHTING);
        gz().shadeModel(model);
        gz().material(0, 1, 0, 1);
        gz().clearLights();
        gz().addLight({-1, 0, 0}, {1, 1, 1});
        gz().scale({2, 1, 1});
        triangle({{{3, -8, 0}, {9, -8, 0}, {3, -30, 0}}}, {1, 1, 0});
        const Image im = gz().toImage();
        ASSERT_EQ(im.pixel(12, 14)[3], 1.f);
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(im.pixel(12, 14)[k], 1 / std::sqrt(5.0), 1e-5);
    }
}

INSTANTIATE_TEST_SUITE_P(Transform, TransformRender, testing::ValuesIn(kVariants), variantName);

} // namespace
} // namespace gz
