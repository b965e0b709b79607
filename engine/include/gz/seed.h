// gz/seed.h — the seed library's vocabulary, opt-in: a program written against the seed's Gz
// (COSC 6372, "Assignment 4: Shading") compiles against this engine with only its include line
// changed.
//
// It declares, in the global namespace as the seed does:
// - the types GzReal (double), GzInt, GzBool, GzFunctional, GzPrimitiveType, GzImage;
// - GzVertex and GzVector (three components, X Y Z) and GzColor (R G B A; three components
//   given mean opaque, A = 1), each indexable with operator[];
// - the component indices X, Y, Z and R, G, B, A (constants: a program that includes this
//   header cannot use those names for anything else at global scope);
// - the enumerators GZ_TRIANGLES, GZ_POINTS, GZ_DEPTH_TEST, GZ_LIGHTING, GZ_COLOR_BUFFER,
//   GZ_DEPTH_BUFFER, GZ_GOURAUD, GZ_PHONG;
// - class Gz: gz::Gz with the seed's call forms added, e.g. lookAt with nine numbers,
//   translate(x, y, z), rotate(angle, x, y, z), scale(x, y, z), addLight(GzVector, GzColor),
//   clearColor(GzColor), addVertex(GzVertex), addNormal(GzVector), addColor(GzColor). GzReal
//   arguments are rounded to float, as the engine keeps them. toImage().save(file) writes a file
//   (Image::save is part of Gz::io: link Gz::io for it).
//
// Everything else is gz::Gz's, with its conventions (gz/gz.h); in particular begin()/end() keep
// the seed's three attribute queues, so the seed's addVertex, addNormal, addColor order per
// vertex pairs each vertex with its own normal and color.
#pragma once

#include <gz/gz.h>
#include <gz/image.h>

#include <cmath>

using GzReal = double;
using GzInt = int;
using GzBool = bool;
using GzFunctional = unsigned;
using GzPrimitiveType = gz::GzPrimitive;
using GzImage = gz::Image;

inline constexpr int X = 0, Y = 1, Z = 2;
inline constexpr int R = 0, G = 1, B = 2, A = 3;

using gz::GZ_COLOR_BUFFER;
using gz::GZ_DEPTH_BUFFER;
using gz::GZ_DEPTH_TEST;
using gz::GZ_GOURAUD;
using gz::GZ_LIGHTING;
using gz::GZ_PHONG;
using gz::GZ_POINTS;
using gz::GZ_TRIANGLES;

// Three coordinates: a position (GzVertex) or a direction (GzVector).
struct GzVertex {
    GzReal v[3] = {0, 0, 0};
    GzVertex() = default;
    GzVertex(GzReal x, GzReal y, GzReal z) : v{x, y, z} {}
    GzReal& operator[](int i) { return v[i]; }
    const GzReal& operator[](int i) const { return v[i]; }
    glm::vec3 toGlm() const { return {float(v[0]), float(v[1]), float(v[2])}; }
};

struct GzVector : GzVertex {
    using GzVertex::GzVertex;
    GzReal length() const { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }
    // To unit length; a zero vector stays zero.
    void normalize() {
        const GzReal len = length();
        if (len > 0)
            for (GzReal& c : v) c /= len;
    }
};

inline GzReal dotProduct(const GzVector& a, const GzVector& b) {
    return a[X] * b[X] + a[Y] * b[Y] + a[Z] * b[Z];
}

// Linear RGBA; three components mean opaque.
struct GzColor {
    GzReal v[4] = {0, 0, 0, 1};
    GzColor() = default;
    GzColor(GzReal r, GzReal g, GzReal b, GzReal a = 1) : v{r, g, b, a} {}
    GzReal& operator[](int i) { return v[i]; }
    const GzReal& operator[](int i) const { return v[i]; }
    glm::vec4 toGlm() const { return {float(v[0]), float(v[1]), float(v[2]), float(v[3])}; }
};

class Gz : public gz::Gz {
  public:
    using gz::Gz::addColor;
    using gz::Gz::addLight;
    using gz::Gz::addNormal;
    using gz::Gz::addVertex;
    using gz::Gz::clearColor;
    using gz::Gz::Gz;
    using gz::Gz::lookAt;
    using gz::Gz::rotate;
    using gz::Gz::scale;
    using gz::Gz::shadeModel;
    using gz::Gz::translate;

    void lookAt(GzReal eyeX, GzReal eyeY, GzReal eyeZ, GzReal centerX, GzReal centerY,
                GzReal centerZ, GzReal upX, GzReal upY, GzReal upZ) {
        gz::Gz::lookAt(GzVertex(eyeX, eyeY, eyeZ).toGlm(),
                       GzVertex(centerX, centerY, centerZ).toGlm(),
                       GzVertex(upX, upY, upZ).toGlm());
    }
    void translate(GzReal x, GzReal y, GzReal z) { gz::Gz::translate(GzVertex(x, y, z).toGlm()); }
    void rotate(GzReal degrees, GzReal x, GzReal y, GzReal z) {
        gz::Gz::rotate(float(degrees), GzVertex(x, y, z).toGlm());
    }
    void scale(GzReal x, GzReal y, GzReal z) { gz::Gz::scale(GzVertex(x, y, z).toGlm()); }
    void shadeModel(GzInt model) { gz::Gz::shadeModel(gz::GzShadeModel(model)); }
    void clearColor(const GzColor& c) { gz::Gz::clearColor(c.toGlm()); }
    void addLight(const GzVector& direction, const GzColor& c) {
        gz::Gz::addLight(direction.toGlm(), {float(c[R]), float(c[G]), float(c[B])});
    }
    void addVertex(const GzVertex& v) { gz::Gz::addVertex(v.toGlm()); }
    void addNormal(const GzVector& n) { gz::Gz::addNormal(n.toGlm()); }
    void addColor(const GzColor& c) { gz::Gz::addColor(c.toGlm()); }
};
