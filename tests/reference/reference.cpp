// Gz textbook reference renderer (see reference.h). Straight loops, doubles, one pixel at a time.
#include "reference.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>

namespace gzref {
namespace {

// ------------------------------------------------------------------------------------------------
// Tiny vector / matrix helpers
// ------------------------------------------------------------------------------------------------

using Vec3 = std::array<double, 3>;
using Vec4 = std::array<double, 4>;
/// 3x3 matrix, column-major like Mat4: element (row r, col c) is at [c*3 + r].
using Mat3 = std::array<double, 9>;

double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

Vec3 scale(const Vec3& a, double k) { return {a[0] * k, a[1] * k, a[2] * k}; }

Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }

/// a / |a|; the zero vector stays zero.
Vec3 normalize(const Vec3& a) {
    const double len = std::sqrt(dot(a, a));
    if (len == 0.0) return {0.0, 0.0, 0.0};
    return {a[0] / len, a[1] / len, a[2] / len};
}

/// Matrix product a*b.
Mat4 mul(const Mat4& a, const Mat4& b) {
    Mat4 out{};
    for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) {
            double sum = 0.0;
            for (int k = 0; k < 4; ++k) sum += a[k * 4 + r] * b[c * 4 + k];
            out[c * 4 + r] = sum;
        }
    }
    return out;
}

/// Matrix times column vector m*v.
Vec4 mul(const Mat4& m, const Vec4& v) {
    Vec4 out{};
    for (int r = 0; r < 4; ++r) {
        double sum = 0.0;
        for (int k = 0; k < 4; ++k) sum += m[k * 4 + r] * v[k];
        out[r] = sum;
    }
    return out;
}

/// Matrix times column vector m*v (3x3).
Vec3 mul(const Mat3& m, const Vec3& v) {
    Vec3 out{};
    for (int r = 0; r < 3; ++r) {
        double sum = 0.0;
        for (int k = 0; k < 3; ++k) sum += m[k * 3 + r] * v[k];
        out[r] = sum;
    }
    return out;
}

/// Upper-left 3x3 block of a 4x4 matrix.
Mat3 upper3x3(const Mat4& m) {
    Mat3 out{};
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) out[c * 3 + r] = m[c * 4 + r];
    return out;
}

Mat3 transpose(const Mat3& m) {
    Mat3 out{};
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) out[c * 3 + r] = m[r * 3 + c];
    return out;
}

/// Inverse of a 3x3 matrix by the adjugate: inverse = adj(m) / det(m), adj(m)(r,c) = cofactor(c,r).
/// Returns false (and leaves `out` untouched) when the matrix is singular.
bool inverse(const Mat3& m, Mat3& out) {
    auto e = [&](int r, int c) { return m[c * 3 + r]; };
    // cofactor(r, c) = (-1)^(r+c) * minor(r, c), written with cyclic indices (sign built in).
    auto cofactor = [&](int r, int c) {
        const int r1 = (r + 1) % 3, r2 = (r + 2) % 3;
        const int c1 = (c + 1) % 3, c2 = (c + 2) % 3;
        return e(r1, c1) * e(r2, c2) - e(r1, c2) * e(r2, c1);
    };
    // Determinant: expansion along row 0.
    const double det =
        e(0, 0) * cofactor(0, 0) + e(0, 1) * cofactor(0, 1) + e(0, 2) * cofactor(0, 2);
    if (det == 0.0) return false;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) out[c * 3 + r] = cofactor(c, r) / det;
    return true;
}

// ------------------------------------------------------------------------------------------------
// Pipeline data
// ------------------------------------------------------------------------------------------------

/// A vertex after the vertex stage (and, for clipped vertices, after interpolation in clip space).
struct ClipVertex {
    Vec4 clip;   ///< clip-space position
    Vec3 eye;    ///< eye-space position (for V under perspective, Phong)
    Vec3 normal; ///< unit (or zero) eye-space normal
    Vec4 color;  ///< RGBA; with Gouraud the RGB is already lit (unclamped)
};

/// Everything a triangle needs from its draw.
struct DrawState {
    const Draw& draw;
    std::vector<Light> lightsEye; ///< dir = unit vector toward the light, eye space
};

/// Direction to the eye: (0,0,1) without perspective, -normalize(P_eye) with it.
Vec3 viewDirection(bool perspective, const Vec3& eyePos) {
    if (!perspective) return {0.0, 0.0, 1.0};
    return scale(normalize(eyePos), -1.0);
}

/// a + t*(b - a) for every component.
template <std::size_t N>
std::array<double, N> lerp(const std::array<double, N>& a, const std::array<double, N>& b,
                           double t) {
    std::array<double, N> out{};
    for (std::size_t i = 0; i < N; ++i) out[i] = a[i] + t * (b[i] - a[i]);
    return out;
}

ClipVertex lerp(const ClipVertex& a, const ClipVertex& b, double t) {
    return {lerp(a.clip, b.clip, t), lerp(a.eye, b.eye, t), lerp(a.normal, b.normal, t),
            lerp(a.color, b.color, t)};
}

/// Signed distance to a clip plane: w + z for the near plane (zSign = +1, z >= -w),
/// w - z for the far plane (zSign = -1, z <= w). Inside iff >= 0.
double planeDistance(const ClipVertex& v, double zSign) { return v.clip[3] + zSign * v.clip[2]; }

/// One Sutherland-Hodgman pass against one plane. Walks the edges A->B in order: an inside A is
/// kept; an edge crossing the plane adds the crossing point, computed from the inside end as
/// In + t*(Out - In), t = dIn / (dIn - dOut).
std::vector<ClipVertex> clipAgainstPlane(const std::vector<ClipVertex>& polygon, double zSign) {
    std::vector<ClipVertex> out;
    const std::size_t n = polygon.size();
    for (std::size_t i = 0; i < n; ++i) {
        const ClipVertex& a = polygon[i];
        const ClipVertex& b = polygon[(i + 1) % n];
        const double da = planeDistance(a, zSign);
        const double db = planeDistance(b, zSign);
        const bool aInside = da >= 0.0;
        const bool bInside = db >= 0.0;
        if (aInside) out.push_back(a);
        if (aInside && !bInside) out.push_back(lerp(a, b, da / (da - db)));
        if (!aInside && bInside) out.push_back(lerp(b, a, db / (db - da)));
    }
    return out;
}

// ------------------------------------------------------------------------------------------------
// Rasterization
// ------------------------------------------------------------------------------------------------

// Edge functions are computed exactly in integer units of 1/256 pixel. The products of two
// coordinate differences need twice the bits of a coordinate: a 128-bit integer where the compiler
// has one (GCC, Clang), else 64 bits with a much smaller coordinate range.
#if defined(__SIZEOF_INT128__)
__extension__ typedef __int128 EdgeInt;
constexpr double kMaxGrid = 0x1p60; // |coordinate| limit in 1/256 units (2^52 pixels)
#else
typedef std::int64_t EdgeInt;
constexpr double kMaxGrid = 0x1p29; // |coordinate| limit in 1/256 units (2^21 pixels)
#endif

/// A vertex in screen space: snapped position on the 1/256 grid plus what is interpolated.
struct ScreenVertex {
    std::int64_t X, Y; ///< snapped position, in units of 1/256 pixel
    double depth;      ///< d = -z/w
    double w;          ///< clip w (for perspective-correct interpolation)
    ClipVertex attr;   ///< eye position, normal, color
};

/// Snap a screen coordinate to the 1/256 grid (round half to even), in grid units.
std::int64_t snapToGrid(double screenCoord) {
    const double grid = std::nearbyint(screenCoord * 256.0);
    if (!(std::fabs(grid) <= kMaxGrid))
        throw std::range_error("gzref: vertex too far outside the frame for exact edge functions");
    return static_cast<std::int64_t>(grid);
}

/// Edge function of edge i->j at point p (all in grid units):
/// E_ij(p) = (Xj-Xi)*(py-Yi) - (Yj-Yi)*(px-Xi).
EdgeInt edgeFunction(std::int64_t Xi, std::int64_t Yi, std::int64_t Xj, std::int64_t Yj,
                     std::int64_t px, std::int64_t py) {
    return EdgeInt(Xj - Xi) * EdgeInt(py - Yi) - EdgeInt(Yj - Yi) * EdgeInt(px - Xi);
}

/// Top-left rule for edge i->j (with the triangle oriented so that its area E_01(v2) > 0).
bool isTopLeft(std::int64_t Xi, std::int64_t Yi, std::int64_t Xj, std::int64_t Yj) {
    return (Yi - Yj > 0) || (Yi == Yj && Xj - Xi > 0);
}

/// A sample on edge i->j is covered iff E > 0, or E == 0 on a top-left edge.
bool insideEdge(EdgeInt e, bool topLeft) { return e > 0 || (e == 0 && topLeft); }

/// Clamp a (possibly huge) double pixel index into [lo, hi] and convert it to int.
int clampToInt(double v, int lo, int hi) {
    if (v < lo) return lo;
    if (v > hi) return hi;
    return static_cast<int>(v);
}

/// Shade one fragment and write it (depth test and depth write as the draw says).
void writeFragment(const DrawState& state, Image& image, int px, int py, double depth,
                   const ClipVertex& f) {
    const Draw& draw = state.draw;
    const std::size_t index = static_cast<std::size_t>(py) * image.width + px;

    // Depth test: strictly nearer (larger d) wins; only then is depth written.
    if (draw.depthTest) {
        if (std::fabs(depth - image.depth[index]) <= kCloseInDepth) image.close[index] = 1;
        if (!(depth > image.depth[index])) return;
        image.depth[index] = depth;
    }

    // Color: Phong lights here with the renormalized normal; otherwise it is already final.
    Vec4 color = f.color;
    if (draw.lighting && draw.phong && !draw.points) {
        const Vec3 v = viewDirection(draw.perspective, f.eye);
        const Vec3 lit =
            shade(f.normal, v, {color[0], color[1], color[2]}, state.lightsEye, draw.material);
        color = {lit[0], lit[1], lit[2], color[3]}; // alpha is not lit
    }
    for (int k = 0; k < 4; ++k) image.rgba[index * 4 + k] = color[k];
}

/// Rasterize one clipped triangle (clip-space vertices a, b, c).
void drawTriangle(const DrawState& state, Image& image, const ClipVertex& a, const ClipVertex& b,
                  const ClipVertex& c) {
    const ClipVertex* in[3] = {&a, &b, &c};

    // 1. Anything with w <= 0 cannot be projected: drop it.
    for (const ClipVertex* v : in)
        if (!(v->clip[3] > 0.0)) return;

    // 2. Perspective divide, viewport mapping (y down) and snapping to the 1/256 grid.
    const double W = image.width, H = image.height;
    ScreenVertex sv[3];
    for (int i = 0; i < 3; ++i) {
        const Vec4& p = in[i]->clip;
        const double xs = (p[0] / p[3] + 1.0) * W / 2.0;
        const double ys = (1.0 - p[1] / p[3]) * H / 2.0;
        sv[i].X = snapToGrid(xs);
        sv[i].Y = snapToGrid(ys);
        sv[i].depth = -p[2] / p[3];
        sv[i].w = p[3];
        sv[i].attr = *in[i];
    }

    // 3. Orientation: make area = E_01(v2) positive by swapping vertices 1 and 2 if needed.
    EdgeInt area = edgeFunction(sv[0].X, sv[0].Y, sv[1].X, sv[1].Y, sv[2].X, sv[2].Y);
    if (area == 0) return; // degenerate: nothing to draw
    if (area < 0) {
        std::swap(sv[1], sv[2]);
        area = -area;
    }

    // 4. Top-left flags of the edges 1->2, 2->0, 0->1 (edge k is the one opposite vertex k).
    bool topLeft[3];
    for (int k = 0; k < 3; ++k) {
        const ScreenVertex& i = sv[(k + 1) % 3];
        const ScreenVertex& j = sv[(k + 2) % 3];
        topLeft[k] = isTopLeft(i.X, i.Y, j.X, j.Y);
    }

    // 5. Bounding box of the snapped triangle, in pixels whose center (p + 0.5) may be inside,
    //    clamped to the frame. Center of pixel p in grid units: 256*p + 128.
    std::int64_t minX = sv[0].X, maxX = sv[0].X, minY = sv[0].Y, maxY = sv[0].Y;
    for (const ScreenVertex& v : sv) {
        minX = std::min(minX, v.X);
        maxX = std::max(maxX, v.X);
        minY = std::min(minY, v.Y);
        maxY = std::max(maxY, v.Y);
    }
    const int x0 = clampToInt(std::ceil((double(minX) - 128.0) / 256.0), 0, image.width - 1);
    const int x1 = clampToInt(std::floor((double(maxX) - 128.0) / 256.0), 0, image.width - 1);
    const int y0 = clampToInt(std::ceil((double(minY) - 128.0) / 256.0), 0, image.height - 1);
    const int y1 = clampToInt(std::floor((double(maxY) - 128.0) / 256.0), 0, image.height - 1);

    // Edge lengths in grid units: E / length is the distance to the edge in grid units.
    double edgeLength[3];
    for (int k = 0; k < 3; ++k) {
        const ScreenVertex& i = sv[(k + 1) % 3];
        const ScreenVertex& j = sv[(k + 2) % 3];
        edgeLength[k] = std::hypot(double(j.X - i.X), double(j.Y - i.Y));
    }

    // 6. Visit every pixel center of the box (and one pixel around it, for closeness).
    for (int py = std::max(y0 - 1, 0); py <= std::min(y1 + 1, image.height - 1); ++py) {
        for (int px = std::max(x0 - 1, 0); px <= std::min(x1 + 1, image.width - 1); ++px) {
            const std::int64_t sx = std::int64_t(px) * 256 + 128;
            const std::int64_t sy = std::int64_t(py) * 256 + 128;

            // Edge functions: e[k] for the edge opposite vertex k.
            EdgeInt e[3];
            bool covered = true;
            double inside = 1e300; // the signed distance in pixels to the nearest edge
            for (int k = 0; k < 3; ++k) {
                const ScreenVertex& i = sv[(k + 1) % 3];
                const ScreenVertex& j = sv[(k + 2) % 3];
                e[k] = edgeFunction(i.X, i.Y, j.X, j.Y, sx, sy);
                covered = covered && insideEdge(e[k], topLeft[k]);
                inside = std::min(inside, double(e[k]) / edgeLength[k] / 256.0);
            }
            if (std::fabs(inside) <= kCloseToEdge)
                image.close[static_cast<std::size_t>(py) * image.width + px] = 1;
            if (!covered) continue;

            // Screen-space barycentrics.
            double lambda[3];
            for (int k = 0; k < 3; ++k) lambda[k] = double(e[k]) / double(area);

            // Depth: linear in screen space.
            double depth = 0.0;
            for (int k = 0; k < 3; ++k) depth += lambda[k] * sv[k].depth;

            // Everything else: perspective-correct weights b_k = (lambda_k/w_k) / sum.
            double sum = 0.0;
            for (int k = 0; k < 3; ++k) sum += lambda[k] / sv[k].w;
            ClipVertex f{};
            for (int k = 0; k < 3; ++k) {
                const double bk = (lambda[k] / sv[k].w) / sum;
                for (int n = 0; n < 3; ++n) f.eye[n] += bk * sv[k].attr.eye[n];
                for (int n = 0; n < 3; ++n) f.normal[n] += bk * sv[k].attr.normal[n];
                for (int n = 0; n < 4; ++n) f.color[n] += bk * sv[k].attr.color[n];
            }

            writeFragment(state, image, px, py, depth, f);
        }
    }
}

/// Vertex stage, clipping and triangle setup for one draw.
void drawOne(const Draw& draw, Image& image) {
    // Transforms: model-view, and the normal matrix inverse(transpose(upper 3x3 of model-view)).
    const Mat4 modelView = mul(draw.view, draw.model);
    Mat3 normalMatrix{};
    const bool normalsDefined = inverse(transpose(upper3x3(modelView)), normalMatrix);

    // Lights to eye space: L = -normalize(upper3x3(view) * dir), the unit vector toward the light.
    DrawState state{draw, {}};
    const Mat3 view3 = upper3x3(draw.view);
    for (const Light& light : draw.lights)
        state.lightsEye.push_back({scale(normalize(mul(view3, light.dir)), -1.0), light.color});

    // Vertex stage.
    std::vector<ClipVertex> processed;
    for (const Vertex& in : draw.vertices) {
        ClipVertex v{};
        const Vec4 eye = mul(modelView, Vec4{in.pos[0], in.pos[1], in.pos[2], 1.0});
        v.eye = {eye[0], eye[1], eye[2]};
        v.clip = mul(draw.proj, eye);
        // Normal to eye space, normalized (zero stays zero; a singular model-view gives zero).
        v.normal = normalsDefined ? normalize(mul(normalMatrix, in.normal)) : Vec3{0.0, 0.0, 0.0};
        v.color = in.color;
        // Gouraud (and points): light the vertex now; the unclamped result is what gets
        // interpolated.
        if (draw.lighting && (!draw.phong || draw.points)) {
            const Vec3 lit =
                shade(v.normal, viewDirection(draw.perspective, v.eye),
                      {in.color[0], in.color[1], in.color[2]}, state.lightsEye, draw.material);
            v.color = {lit[0], lit[1], lit[2], in.color[3]};
        }
        processed.push_back(v);
    }

    // Points in order: inside the view volume, the pixel whose square holds the window position.
    if (draw.points) {
        for (const ClipVertex& v : processed) {
            const double x = v.clip[0], y = v.clip[1], z = v.clip[2], w = v.clip[3];
            if (!(w > 0.0) || std::abs(x) > w || std::abs(y) > w || std::abs(z) > w) continue;
            const double px = std::floor((x / w + 1.0) * image.width / 2.0);
            const double py = std::floor((1.0 - y / w) * image.height / 2.0);
            if (px < 0 || px >= image.width || py < 0 || py >= image.height) continue;
            writeFragment(state, image, int(px), int(py), -z / w, v);
        }
        return;
    }

    // Triangles in order: clip against near then far, fan-triangulate, rasterize.
    for (std::size_t t = 0; t + 2 < processed.size(); t += 3) {
        std::vector<ClipVertex> polygon = {processed[t], processed[t + 1], processed[t + 2]};
        polygon = clipAgainstPlane(polygon, +1.0); // near: z >= -w
        polygon = clipAgainstPlane(polygon, -1.0); // far:  z <= w
        for (std::size_t k = 1; k + 1 < polygon.size(); ++k)
            drawTriangle(state, image, polygon[0], polygon[k], polygon[k + 1]);
    }
}

} // namespace

std::array<double, 3> shade(std::array<double, 3> n, std::array<double, 3> v,
                            std::array<double, 3> rgb, const std::vector<Light>& lightsEye,
                            const Material& m) {
    const Vec3 N = normalize(n); // zero stays zero: then N.L = 0 and only ambient remains

    // Ambient: kA * c.
    Vec3 color = scale(rgb, m.kA);

    for (const Light& light : lightsEye) {
        const Vec3& L = light.dir;
        const double NdotL = dot(N, L);
        const Vec3 R = sub(scale(N, 2.0 * NdotL), L); // reflection of L about N
        const double RdotV = dot(R, v);
        for (int ch = 0; ch < 3; ++ch) {
            const double I = light.color[ch];
            // Diffuse, clamped to [0, 1] on its own.
            const double diffuse = std::clamp(m.kD * I * std::max(NdotL, 0.0), 0.0, 1.0);
            // Specular, only when the light is in front of the surface, clamped on its own.
            double specular = 0.0;
            if (NdotL > 0.0)
                specular = std::clamp(m.kS * I * std::pow(std::max(RdotV, 0.0), m.s), 0.0, 1.0);
            color[ch] += diffuse + specular;
        }
    }
    return color;
}

namespace {
Mat4 identity() {
    Mat4 m{};
    m[0] = m[5] = m[10] = m[15] = 1.0;
    return m;
}
Vec3 cross(const Vec3& a, const Vec3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
// Element (row r, column c).
double& at(Mat4& m, int r, int c) { return m[c * 4 + r]; }
constexpr double kPi = 3.14159265358979323846;
} // namespace

// gluLookAt: f = normalize(center - eye), s = normalize(f x up), u = s x f; the rows are s, u
// and -f, the last column -(s.eye), -(u.eye), f.eye.
Mat4 lookAt(const std::array<double, 3>& eye, const std::array<double, 3>& center,
            const std::array<double, 3>& up) {
    const Vec3 f = normalize(sub(center, eye));
    const Vec3 s = normalize(cross(f, up));
    const Vec3 u = cross(s, f);
    Mat4 m = identity();
    for (int c = 0; c < 3; ++c) {
        at(m, 0, c) = s[c];
        at(m, 1, c) = u[c];
        at(m, 2, c) = -f[c];
    }
    at(m, 0, 3) = -dot(s, eye);
    at(m, 1, 3) = -dot(u, eye);
    at(m, 2, 3) = dot(f, eye);
    return m;
}

// glOrtho: diagonal 2/(r-l), 2/(t-b), -2/(f-n); last column -(r+l)/(r-l), -(t+b)/(t-b),
// -(f+n)/(f-n).
Mat4 orthographic(double l, double r, double b, double t, double n, double f) {
    Mat4 m = identity();
    at(m, 0, 0) = 2.0 / (r - l);
    at(m, 1, 1) = 2.0 / (t - b);
    at(m, 2, 2) = -2.0 / (f - n);
    at(m, 0, 3) = -(r + l) / (r - l);
    at(m, 1, 3) = -(t + b) / (t - b);
    at(m, 2, 3) = -(f + n) / (f - n);
    return m;
}

// gluPerspective: c = cot(fovy/2); c/aspect, c, (f+n)/(n-f), 2fn/(n-f), and -1 at row 3,
// column 2.
Mat4 perspective(double fovyDegrees, double aspect, double n, double f) {
    const double c = 1.0 / std::tan(fovyDegrees * kPi / 360.0);
    Mat4 m{};
    at(m, 0, 0) = c / aspect;
    at(m, 1, 1) = c;
    at(m, 2, 2) = (f + n) / (n - f);
    at(m, 2, 3) = 2.0 * f * n / (n - f);
    at(m, 3, 2) = -1.0;
    return m;
}

// glRotate (Rodrigues' formula): about the unit axis (x, y, z), counterclockwise seen from its tip,
// R = c I + (1 - c) a a^T + s [a]x.
Mat4 rotate(double degrees, const std::array<double, 3>& axis) {
    const Vec3 a = normalize(axis);
    const double rad = degrees * kPi / 180.0, c = std::cos(rad), s = std::sin(rad);
    const double x = a[0], y = a[1], z = a[2];
    Mat4 m = identity();
    at(m, 0, 0) = c + x * x * (1 - c);
    at(m, 0, 1) = x * y * (1 - c) - z * s;
    at(m, 0, 2) = x * z * (1 - c) + y * s;
    at(m, 1, 0) = y * x * (1 - c) + z * s;
    at(m, 1, 1) = c + y * y * (1 - c);
    at(m, 1, 2) = y * z * (1 - c) - x * s;
    at(m, 2, 0) = z * x * (1 - c) - y * s;
    at(m, 2, 1) = z * y * (1 - c) + x * s;
    at(m, 2, 2) = c + z * z * (1 - c);
    return m;
}

Mat4 translate(const std::array<double, 3>& t) {
    Mat4 m = identity();
    for (int r = 0; r < 3; ++r) at(m, r, 3) = t[r];
    return m;
}

Mat4 scale(const std::array<double, 3>& s) {
    Mat4 m = identity();
    for (int r = 0; r < 3; ++r) at(m, r, r) = s[r];
    return m;
}

Mat4 multiply(const Mat4& a, const Mat4& b) { return mul(a, b); }

Image render(const Frame& frame) {
    Image image;
    image.width = std::max(frame.width, 0);
    image.height = std::max(frame.height, 0);
    const std::size_t pixels = static_cast<std::size_t>(image.width) * image.height;

    // Clear.
    image.rgba.resize(pixels * 4);
    image.depth.assign(pixels, frame.clearDepth);
    image.close.assign(pixels, 0);
    for (std::size_t i = 0; i < pixels; ++i)
        for (int k = 0; k < 4; ++k) image.rgba[i * 4 + k] = frame.clearColor[k];
    if (pixels == 0) return image;

    // Draws in order.
    for (const Draw& draw : frame.draws) drawOne(draw, image);
    return image;
}

} // namespace gzref
