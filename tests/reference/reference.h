// Gz "textbook reference" renderer: the test oracle.
//
// A deliberately simple, double-precision, one-pixel-at-a-time renderer written straight from the
// Gz rasterization/shading specification. It shares no code with the engine (and uses no GLM):
// when the engine and this file disagree, read this file first, it is meant to be obviously
// right.
#pragma once

#include <array>
#include <vector>

namespace gzref {

/// 4x4 matrix, column-major (OpenGL convention): element (row r, col c) is at [c*4 + r].
using Mat4 = std::array<double, 16>;

/// One vertex of a draw: object-space position and normal, RGBA color.
struct Vertex {
    std::array<double, 3> pos;
    std::array<double, 3> normal;
    std::array<double, 4> color;
};

/// Directional light. `dir` is the world-space direction the light travels (from the light into
/// the scene); `color` is its RGB intensity I.
struct Light {
    std::array<double, 3> dir;
    std::array<double, 3> color;
};

/// Phong material: ambient, diffuse and specular coefficients and the specular exponent s.
struct Material {
    double kA, kD, kS, s;
};

/// One draw call: a triangle list with its transforms and render state.
struct Draw {
    std::vector<Vertex> vertices; ///< triangles are consecutive triples (leftovers are ignored)
    /// Each vertex a point instead: inside the view volume (|x|, |y|, |z| <= w) it covers the
    /// pixel (floor(xs), floor(ys)) of its window position, lit as a vertex in either shade model.
    bool points = false;
    Mat4 model, view, proj;   ///< object->world, world->eye, eye->clip
    bool perspective = false; ///< V = (0,0,1) when false, V = -normalize(P_eye) when true
    bool lighting = false;    ///< light the colors (otherwise colors are only interpolated)
    bool phong = false;       ///< with lighting: per-fragment (Phong) instead of per-vertex
    bool depthTest = false;   ///< strict "nearer wins" test with depth writes; off: no writes
    std::vector<Light> lights;
    Material material{};
};

/// A frame: its size, clear values and the draws rendered in order.
struct Frame {
    int width = 0, height = 0;
    std::array<double, 4> clearColor{};
    double clearDepth = -1; ///< depth d = -z/w: larger is nearer, -1 is the far plane
    std::vector<Draw> draws;
};

/// Render result. Row 0 is the top row; pixel (px, py) is at index py*width + px.
/// `rgba` holds 4 unclamped doubles per pixel, `depth` 1 double per pixel.
/// `close` marks (1) the pixels where a renderer computing in float may decide otherwise: the
/// pixel center lies within kCloseToEdge pixels of an edge of a triangle that (nearly) covers
/// it, or a depth test there compared depths within kCloseInDepth of each other.
struct Image {
    int width = 0, height = 0;
    std::vector<double> rgba;
    std::vector<double> depth;
    std::vector<unsigned char> close;
};

/// Two snapping steps (a vertex within float rounding of a step of the 1/256 grid may snap to
/// either side) and a depth difference far above float rounding of API depths in [-1, 1].
constexpr double kCloseToEdge = 2.0 / 256, kCloseInDepth = 1e-5;

/// The transforms, written out from their textbook definitions (OpenGL's), column-major:
/// lookAt = gluLookAt, orthographic = glOrtho, perspective = gluPerspective (fovy in degrees),
/// rotate = glRotate (degrees about an axis of any non-zero length), translate, scale; and the
/// product a*b.
Mat4 lookAt(const std::array<double, 3>& eye, const std::array<double, 3>& center,
            const std::array<double, 3>& up);
Mat4 orthographic(double l, double r, double b, double t, double n, double f);
Mat4 perspective(double fovyDegrees, double aspect, double n, double f);
Mat4 rotate(double degrees, const std::array<double, 3>& axis);
Mat4 translate(const std::array<double, 3>& t);
Mat4 scale(const std::array<double, 3>& s);
Mat4 multiply(const Mat4& a, const Mat4& b);

/// Renders the frame: clear, then every draw in order, every triangle in order.
Image render(const Frame& frame);

/// The lighting equation alone, in eye space, per RGB channel, with I the light color:
///   color = kA*c + sum_i [ clamp(kD*I*max(N.L,0), 0, 1)
///                          + (N.L > 0 ? clamp(kS*I*max(R.V,0)^s, 0, 1) : 0) ],
///   R = 2(N.L)N - L, pow(0,0) = 1.
/// `n` need not be unit (it is normalized here; a zero n gives ambient only), `v` must be unit,
/// `lightsEye[i].dir` is the unit vector L TOWARD the light in eye space. `rgb` is c.
std::array<double, 3> shade(std::array<double, 3> n, std::array<double, 3> v,
                            std::array<double, 3> rgb, const std::vector<Light>& lightsEye,
                            const Material& m);

} // namespace gzref
