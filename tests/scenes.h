// scenes.h — test scenes described once and rendered by both the engine and the reference.
#pragma once

#include "reference/reference.h"

#include <gz/gz.h>

#include <glm/gtc/type_ptr.hpp>

#include <cmath>
#include <cstring>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace gztest {

struct LightSpec {
    glm::vec3 direction, color;
};

// One transform call of the facade, as data: the engine gets the call, the reference builds
// its own matrix from the same numbers (reference.h's textbook formulas).
struct Transform {
    enum Op { LookAt, Orthographic, Perspective, Translate, Rotate, Scale } op;
    std::vector<float> a;
};
inline Transform lookAt(glm::vec3 eye, glm::vec3 center, glm::vec3 up) {
    return {Transform::LookAt,
            {eye.x, eye.y, eye.z, center.x, center.y, center.z, up.x, up.y, up.z}};
}
inline Transform orthographic(float l, float r, float b, float t, float n, float f) {
    return {Transform::Orthographic, {l, r, b, t, n, f}};
}
inline Transform perspective(float fovy, float aspect, float n, float f) {
    return {Transform::Perspective, {fovy, aspect, n, f}};
}
inline Transform translate(glm::vec3 t) { return {Transform::Translate, {t.x, t.y, t.z}}; }
inline Transform rotate(float degrees, glm::vec3 axis) {
    return {Transform::Rotate, {degrees, axis.x, axis.y, axis.z}};
}
inline Transform scale(glm::vec3 s) { return {Transform::Scale, {s.x, s.y, s.z}}; }

inline void apply(gz::Gz& gz, const Transform& t) {
    const std::vector<float>& a = t.a;
    switch (t.op) {
    case Transform::LookAt:
        return gz.lookAt({a[0], a[1], a[2]}, {a[3], a[4], a[5]}, {a[6], a[7], a[8]});
    case Transform::Orthographic:
        return gz.orthographic(a[0], a[1], a[2], a[3], a[4], a[5]);
    case Transform::Perspective:
        return gz.perspective(a[0], a[1], a[2], a[3]);
    case Transform::Translate:
        return gz.translate({a[0], a[1], a[2]});
    case Transform::Rotate:
        return gz.rotate(a[0], {a[1], a[2], a[3]});
    case Transform::Scale:
        return gz.scale({a[0], a[1], a[2]});
    }
}

// One draw: the mesh, the transform calls (applied to a Gz after the projection), and state.
struct DrawSpec {
    gz::Mesh mesh;
    std::vector<Transform> transforms; // lookAt, projection, model calls, in order
    bool perspective = false;          // must match the projection the calls set
    bool lighting = true, phong = false, depthTest = true;
    std::vector<LightSpec> lights;
    float kA = 0.1f, kD = 0.3f, kS = 0.6f, s = 3.f;
};

struct SceneSpec {
    int width = 0, height = 0;
    // The frame's format. Tests compare the shading's floats bit for bit, so RGBA32F unless a
    // test asks for the API's default, RGBA8.
    gz::PixelFormat format = gz::PixelFormat::Rgba32F;
    glm::vec4 clearColor{0, 0, 0, 1};
    float clearDepth = -1;
    std::vector<DrawSpec> draws;
    bool finishEachDraw = false; // render each draw before the next is submitted (Gz::finish)
};

inline gzref::Mat4 toRef(const glm::dmat4& m) {
    gzref::Mat4 r;
    std::memcpy(r.data(), glm::value_ptr(m), sizeof(r));
    return r;
}

// Renders the scene with a Gz (from initFrameSize on) and finishes the rendering.
inline void drawScene(gz::Gz& gz, const SceneSpec& s) {
    gz.initFrameSize(s.width, s.height, s.format);
    gz.clearColor(s.clearColor);
    gz.clearDepth(s.clearDepth);
    gz.clear();
    for (const DrawSpec& d : s.draws) {
        for (const Transform& t : d.transforms) apply(gz, t);
        gz.clearLights();
        for (const LightSpec& l : d.lights) gz.addLight(l.direction, l.color);
        gz.material(d.kA, d.kD, d.kS, d.s);
        gz.shadeModel(d.phong ? gz::GZ_PHONG : gz::GZ_GOURAUD);
        d.lighting ? gz.enable(gz::GZ_LIGHTING) : gz.disable(gz::GZ_LIGHTING);
        d.depthTest ? gz.enable(gz::GZ_DEPTH_TEST) : gz.disable(gz::GZ_DEPTH_TEST);
        gz.drawMesh(d.mesh);
        if (s.finishEachDraw) gz.finish();
    }
    gz.finish();
}

// Renders with the engine through the facade; the image is in the scene's format.
inline gz::Image renderGz(const SceneSpec& s, const gz::Options& o,
                          std::vector<float>* depth = nullptr, gz::FrameStats* stats = nullptr) {
    gz::Gz gz(o);
    drawScene(gz, s);
    if (depth) *depth = gz.depthImage();
    if (stats) *stats = gz.stats();
    return gz.toImage();
}

// The reference's view, projection and model matrices for the calls: its own double-precision
// formulas (reference.h), from the calls' float arguments; lookAt resets the model matrix, as
// the facade's does, and the model calls post-multiply it.
struct RefMatrices {
    gzref::Mat4 view, projection, model;
};
inline RefMatrices refMatrices(const std::vector<Transform>& calls) {
    const gzref::Mat4 identity = gzref::scale({1, 1, 1});
    RefMatrices m{identity, identity, identity};
    for (const Transform& t : calls) {
        std::vector<double> a(t.a.begin(), t.a.end());
        switch (t.op) {
        case Transform::LookAt:
            m.view = gzref::lookAt({a[0], a[1], a[2]}, {a[3], a[4], a[5]}, {a[6], a[7], a[8]});
            m.model = identity;
            break;
        case Transform::Orthographic:
            m.projection = gzref::orthographic(a[0], a[1], a[2], a[3], a[4], a[5]);
            break;
        case Transform::Perspective:
            m.projection = gzref::perspective(a[0], a[1], a[2], a[3]);
            break;
        case Transform::Translate:
            m.model = gzref::multiply(m.model, gzref::translate({a[0], a[1], a[2]}));
            break;
        case Transform::Rotate:
            m.model = gzref::multiply(m.model, gzref::rotate(a[0], {a[1], a[2], a[3]}));
            break;
        case Transform::Scale:
            m.model = gzref::multiply(m.model, gzref::scale({a[0], a[1], a[2]}));
            break;
        }
    }
    return m;
}

// A mesh's vertices as the reference takes them: indices expanded.
inline std::vector<gzref::Vertex> refVertices(const gz::Mesh& m) {
    const size_t n = m.indices.empty() ? m.vertexCount() : m.indices.size();
    std::vector<gzref::Vertex> vertices;
    vertices.reserve(n);
    for (size_t i = 0; i < n; ++i) {
        const size_t v = m.indices.empty() ? i : m.indices[i];
        vertices.push_back({{m.x[v], m.y[v], m.z[v]},
                            {m.nx[v], m.ny[v], m.nz[v]},
                            {m.r[v], m.g[v], m.b[v], m.a[v]}});
    }
    return vertices;
}

// Renders with the reference; its matrices are its own (refMatrices), not the engine's.
inline gzref::Image renderReference(const SceneSpec& s) {
    gzref::Frame f;
    f.width = s.width;
    f.height = s.height;
    f.clearColor = {s.clearColor.r, s.clearColor.g, s.clearColor.b, s.clearColor.a};
    f.clearDepth = s.clearDepth;
    for (const DrawSpec& d : s.draws) {
        const RefMatrices matrices = refMatrices(d.transforms);
        gzref::Draw r;
        r.model = matrices.model;
        r.view = matrices.view;
        r.proj = matrices.projection;
        r.perspective = d.perspective;
        r.lighting = d.lighting;
        r.phong = d.phong;
        r.depthTest = d.depthTest;
        r.points = d.mesh.primitive == gz::Primitive::Points;
        for (const LightSpec& l : d.lights)
            r.lights.push_back(
                {{l.direction.x, l.direction.y, l.direction.z}, {l.color.r, l.color.g, l.color.b}});
        r.material = {d.kA, d.kD, d.kS, d.s};
        r.vertices = refVertices(d.mesh);
        f.draws.push_back(std::move(r));
    }
    return gzref::render(f);
}

// How an engine image differs from the reference, both quantized to 8 bits as saved.
struct Agreement {
    size_t pixels = 0;
    size_t differ = 0;           // pixels with some channel different
    size_t offByMoreThanOne = 0; // pixels with some channel more than 1/255 away
    size_t offAndNotClose = 0;   // of those, pixels the reference does not mark `close`
    size_t close = 0;            // pixels the reference marks `close`
    int maxDifference = 0;       // in 1/255 steps, over all channels
    double psnr = 0;             // over RGB; 99 when nothing differs
};

// `bytes`: an image as 8-bit RGBA (toRgba8, or a file as stored).
inline Agreement compareBytes(const std::vector<uint8_t>& bytes, const gzref::Image& ref) {
    Agreement a;
    a.pixels = size_t(ref.width) * ref.height;
    double sq = 0;
    for (size_t p = 0; p < a.pixels; ++p) {
        int worst = 0;
        for (int c = 0; c < 4; ++c) {
            const int x = bytes[p * 4 + c];
            const int y = gz::toUnorm8(float(ref.rgba[p * 4 + c]));
            worst = std::max(worst, std::abs(x - y));
            if (c < 3) sq += double(x - y) * (x - y);
        }
        a.maxDifference = std::max(a.maxDifference, worst);
        a.differ += worst > 0;
        if (worst > 1) ++a.offByMoreThanOne, a.offAndNotClose += !ref.close[p];
        a.close += ref.close[p];
    }
    const double mse = sq / (3.0 * a.pixels);
    a.psnr = mse == 0 ? 99.0 : 10 * std::log10(255.0 * 255.0 / mse);
    return a;
}

inline Agreement compare(const gz::Image& img, const gzref::Image& ref) {
    return compareBytes(img.toRgba8(), ref); // either format
}

// The same format, size and values, bit for bit (floats by their bits: -0 is not 0, a NaN equals
// itself).
inline bool sameBits(const gz::Image& a, const gz::Image& b) {
    if (a.format() != b.format() || a.width() != b.width() || a.height() != b.height())
        return false;
    if (a.format() == gz::PixelFormat::Rgba8) return a.bytes() == b.bytes();
    return std::memcmp(a.data().data(), b.data().data(), a.data().size() * sizeof(float)) == 0;
}

// The seed's application (data/seed.scene): image 1 orthographic, image 2 perspective.
inline SceneSpec seedScene(const gz::Mesh& teapot, bool phong, int image) {
    SceneSpec s;
    s.width = 320;
    s.height = 240;
    s.clearDepth = -100;
    DrawSpec d;
    d.mesh = teapot;
    d.phong = phong;
    d.lights = {{{0, -1, 0}, {1, 0.1f, 0.1f}},
                {{-1, 0, 0}, {0.1f, 1, 0.1f}},
                {{0, 0, -1}, {0.1f, 0.1f, 1}}};
    d.kA = 0.1f, d.kD = 0.3f, d.kS = 0.6f, d.s = 3;
    d.perspective = image == 2;
    if (image == 1)
        d.transforms = {lookAt({10, 10, 10}, {0, 0, 0}, {0, 1, 0}),
                        orthographic(-2.4f, 2.4f, -1.8f, 1.8f, 1, 30), translate({0, -1, 0})};
    else
        d.transforms = {lookAt({3, 3, 3}, {0, 0, 0}, {0, 1, 0}), perspective(50, 1.3333f, 1, 10),
                        rotate(45, {1, 0, 0}), translate({0, -1, 0})};
    s.draws.push_back(std::move(d));
    return s;
}

// Random triangles around the origin with random normals (some zero) and colors.
inline gz::Mesh randomMesh(uint32_t seed, int triangles, float spread) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.f, 1.f), c(0.f, 1.f);
    gz::Mesh m;
    for (int t = 0; t < triangles; ++t) {
        const float cx = spread * u(rng), cy = spread * u(rng), cz = spread * u(rng);
        for (int k = 0; k < 3; ++k) {
            float nx = u(rng), ny = u(rng), nz = u(rng);
            if (t % 37 == 0) nx = ny = nz = 0; // zero normal: ambient only
            m.addVertex(cx + u(rng), cy + u(rng), cz + u(rng), nx, ny, nz, c(rng), c(rng), c(rng),
                        c(rng));
        }
    }
    return m;
}

inline std::vector<gz::Options> allBackends() {
    std::vector<gz::Options> v;
    for (gz::Isa isa : {gz::Isa::Baseline, gz::Isa::Avx2, gz::Isa::Avx512, gz::Isa::Avx2x16}) {
        if (!gz::isaSupported(isa)) continue;
        for (gz::Backend b : {gz::Backend::Simd, gz::Backend::Scalar}) {
            gz::Options o;
            o.isa = isa;
            o.backend = b;
            v.push_back(o);
        }
    }
    return v;
}

inline std::string describe(const gz::Options& o) {
    return std::string(gz::isaName(o.isa)) + "/" + gz::backendName(o.backend);
}

} // namespace gztest
