// gz.cpp — the facade: OpenGL-like state and the matrix stack; its draws go to the draw driver
// (pipeline/draw.h), its reads to the frame (pipeline/frame.h).
#include <gz/gz.h>

#include "pipeline/bin.h"
#include "pipeline/draw.h"
#include "pipeline/frame.h"
#include "pipeline/kernels.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <thread>

#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/task_arena.h>

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

namespace gz {
namespace {

struct LightSource {
    glm::dvec3 direction; // world space, the way the light travels
    glm::dvec3 color;
};

// Everything a snapshot restores besides the frame.
struct State {
    bool frameReady = false;
    glm::vec4 clearColor{0.f, 0.f, 0.f, 1.f};
    float clearDepth = -1.f;
    unsigned caps = 0;
    GzShadeModel shadeModel = GZ_GOURAUD;
    std::vector<LightSource> lights;
    float kA = 0.1f, kD = 0.5f, kS = 0.4f, s = 8.f;
    glm::dmat4 view{1.0}, projection{1.0};
    bool perspective = false;
    std::vector<glm::dmat4> modelStack{glm::dmat4(1.0)}; // back() is the model matrix
    FrameStats stats;
};

void copyMatrix(const glm::dmat4& m, float* out) {
    const double* p = glm::value_ptr(m);
    for (int i = 0; i < 16; ++i) out[i] = float(p[i]);
}

bool finite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

} // namespace

struct Gz::Snapshot {
    State state;
    Frame frame;
};

struct Gz::Impl {
    explicit Impl(const Options& o)
        : options(o), isa(resolveIsa(o.isa)), kernels(&kernelsFor(isa, o.backend)),
          threads(threadCount(o.threads, o.oversubscribe)), parallelism(allowParallelism(threads)),
          arena(threads), driver(*kernels, arena, threads) {}

    static int threadCount(int requested, bool oversubscribe) {
        const int hardware = std::max(1, int(std::thread::hardware_concurrency()));
        if (requested <= 0) return hardware;
        return oversubscribe ? requested : std::min(requested, hardware);
    }
    // oneTBB gives an arena no more threads than its default parallelism (the hardware's)
    // unless a global_control allows more.
    static std::unique_ptr<tbb::global_control> allowParallelism(int threads) {
        if (threads <= tbb::info::default_concurrency()) return nullptr;
        return std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                     size_t(threads));
    }

    Options options;
    Isa isa;
    const Kernels* kernels;
    int threads;
    std::unique_ptr<tbb::global_control> parallelism; // oversubscribed only
    tbb::task_arena arena;
    State st;
    Frame frame;
    Bins bins; // the frame's pending triangles
    DrawDriver driver;

    // Immediate mode: the seed's three queues. Positions go straight into the batch's planes;
    // normals and colors wait in their own queues until end() pairs them with the vertices.
    bool inBegin = false;
    GzPrimitive primitive = GZ_TRIANGLES;
    Mesh batch;
    std::vector<float> normalQueue; // x y z per entry
    std::vector<float> colorQueue;  // r g b a per entry

    void finish() {
        const FragmentCounts counts = frame.render(*kernels, bins, arena);
        st.stats.fragments += counts.written;
        st.stats.lit += counts.lit;
    }
    void draw(const Mesh& mesh);
    std::vector<LightK> eyeLights() const;
};

std::vector<LightK> Gz::Impl::eyeLights() const {
    const glm::dmat3 view3(st.view);
    std::vector<LightK> out;
    for (const LightSource& l : st.lights) {
        glm::dvec3 dir = view3 * l.direction;
        const double len = glm::length(dir);
        const glm::dvec3 L = len > 0 ? -dir / len : glm::dvec3(0.0);
        out.push_back(LightK{float(L.x), float(L.y), float(L.z), float(st.kD * l.color.r),
                             float(st.kD * l.color.g), float(st.kD * l.color.b),
                             float(st.kS * l.color.r), float(st.kS * l.color.g),
                             float(st.kS * l.color.b)});
    }
    return out;
}

void Gz::Impl::draw(const Mesh& mesh) {
    if (!st.frameReady) throw Error("draw before initFrameSize");
    mesh.validate();
    const bool points = mesh.primitive == Primitive::Points;
    const size_t primitives = points ? mesh.pointCount() : mesh.triangleCount();
    (points ? st.stats.points : st.stats.triangles) += primitives;
    if (primitives == 0) return;

    const bool lighting = (st.caps & GZ_LIGHTING) != 0;
    // Points are lit as vertices in either shade model.
    const bool phong = lighting && st.shadeModel == GZ_PHONG && !points;
    DrawJob job{};
    job.mesh = &mesh;
    job.lights = eyeLights();
    job.state.shade = ShadeParams{job.lights.data(), int(job.lights.size()), st.kA, st.s};
    job.state.mode = phong ? FragMode::Phong : FragMode::Color;
    job.state.depthTest = (st.caps & GZ_DEPTH_TEST) != 0;
    job.state.perspective = st.perspective;
    job.lightVertices = lighting && !phong;
    const glm::dmat4 mv = st.view * st.modelStack.back();
    copyMatrix(st.projection * mv, job.mvp);
    copyMatrix(mv, job.mv);
    const glm::dmat3 nrm = glm::inverseTranspose(glm::dmat3(mv));
    const double* np = glm::value_ptr(nrm);
    for (int i = 0; i < 9; ++i) job.nrm[i] = float(np[i]);
    driver.draw(job, frame.width(), frame.height(), bins, [this] { finish(); });
}

Gz::Gz(const Options& options) : impl_(std::make_unique<Impl>(options)) {}
Gz::~Gz() = default;

Isa Gz::isa() const { return impl_->isa; }
Backend Gz::backend() const { return impl_->options.backend; }
int Gz::threads() const { return impl_->threads; }

void Gz::initFrameSize(int width, int height, PixelFormat format) {
    if (width < 1 || height < 1 || width > limits::kMaxFrameSize || height > limits::kMaxFrameSize)
        throw Error("frame size must be 1.." + std::to_string(limits::kMaxFrameSize) +
                    " pixels a side, got " + std::to_string(width) + "x" + std::to_string(height));
    if (format != PixelFormat::Rgba8 && format != PixelFormat::Rgba32F)
        throw Error("initFrameSize: expected the pixel format PixelFormat::Rgba8 or Rgba32F, got " +
                    std::to_string(unsigned(format)));
    impl_->frame.resize(width, height, format);
    impl_->bins.resize(impl_->frame.tilesX(), impl_->frame.tilesY());
    impl_->st.frameReady = true;
    const glm::vec4& c = impl_->st.clearColor;
    const float rgba[4] = {c.r, c.g, c.b, c.a};
    impl_->frame.clear(true, true, rgba, impl_->st.clearDepth);
}

void Gz::clearColor(const glm::vec4& rgba) { impl_->st.clearColor = rgba; }
void Gz::clearDepth(float depth) { impl_->st.clearDepth = depth; }

void Gz::clear(unsigned buffers) {
    if (!impl_->st.frameReady) throw Error("clear before initFrameSize");
    impl_->finish();
    const glm::vec4& c = impl_->st.clearColor;
    const float rgba[4] = {c.r, c.g, c.b, c.a};
    impl_->frame.clear(buffers & GZ_COLOR_BUFFER, buffers & GZ_DEPTH_BUFFER, rgba,
                       impl_->st.clearDepth);
}

void Gz::enable(unsigned caps) { impl_->st.caps |= caps; }
void Gz::disable(unsigned caps) { impl_->st.caps &= ~caps; }
void Gz::shadeModel(GzShadeModel model) { impl_->st.shadeModel = model; }

void Gz::addLight(const glm::vec3& direction, const glm::vec3& color) {
    if (!finite(direction) || !finite(color))
        throw Error("light direction and color must be finite");
    impl_->st.lights.push_back({glm::dvec3(direction), glm::dvec3(color)});
}
void Gz::clearLights() { impl_->st.lights.clear(); }

void Gz::material(float kA, float kD, float kS, float s) {
    for (float v : {kA, kD, kS, s})
        if (!(v >= 0.f) || !std::isfinite(v))
            throw Error("material coefficients must be finite and >= 0");
    impl_->st.kA = kA;
    impl_->st.kD = kD;
    impl_->st.kS = kS;
    impl_->st.s = s;
}

void Gz::lookAt(const glm::vec3& eye, const glm::vec3& center, const glm::vec3& up) {
    impl_->st.view = glm::lookAt(glm::dvec3(eye), glm::dvec3(center), glm::dvec3(up));
    impl_->st.modelStack.back() = glm::dmat4(1.0);
}

void Gz::orthographic(float l, float r, float b, float t, float n, float f) {
    if (l == r || b == t || n == f) throw Error("orthographic: empty view volume");
    impl_->st.projection =
        glm::ortho(double(l), double(r), double(b), double(t), double(n), double(f));
    impl_->st.perspective = false;
}

void Gz::perspective(float fovyDegrees, float aspect, float n, float f) {
    if (!(fovyDegrees > 0.f && fovyDegrees < 180.f) || !(aspect > 0.f) || !(n > 0.f) || !(f > n))
        throw Error("perspective: expected 0 < fovy < 180, aspect > 0 and 0 < near < far");
    impl_->st.projection =
        glm::perspective(glm::radians(double(fovyDegrees)), double(aspect), double(n), double(f));
    impl_->st.perspective = true;
}

void Gz::loadIdentity() { impl_->st.modelStack.back() = glm::dmat4(1.0); }
void Gz::pushMatrix() { impl_->st.modelStack.push_back(impl_->st.modelStack.back()); }
void Gz::popMatrix() {
    if (impl_->st.modelStack.size() <= 1) throw Error("popMatrix on an empty matrix stack");
    impl_->st.modelStack.pop_back();
}
void Gz::translate(const glm::vec3& t) {
    auto& m = impl_->st.modelStack.back();
    m = glm::translate(m, glm::dvec3(t));
}
void Gz::rotate(float degrees, const glm::vec3& axis) {
    if (glm::length(glm::dvec3(axis)) == 0.0) throw Error("rotate: zero axis");
    auto& m = impl_->st.modelStack.back();
    m = glm::rotate(m, glm::radians(double(degrees)), glm::dvec3(axis));
}
void Gz::scale(const glm::vec3& s) {
    auto& m = impl_->st.modelStack.back();
    m = glm::scale(m, glm::dvec3(s));
}

void Gz::begin(GzPrimitive primitive) {
    if (primitive != GZ_TRIANGLES && primitive != GZ_POINTS)
        throw Error("begin: expected GZ_TRIANGLES or GZ_POINTS, got " +
                    std::to_string(unsigned(primitive)));
    if (impl_->inBegin) throw Error("begin inside begin/end");
    impl_->inBegin = true;
    impl_->primitive = primitive;
    impl_->batch = Mesh{};
    impl_->normalQueue.clear();
    impl_->colorQueue.clear();
}
void Gz::addVertex(const glm::vec3& p) {
    if (!impl_->inBegin) throw Error("addVertex outside begin/end");
    Mesh& m = impl_->batch;
    m.x.push_back(p.x);
    m.y.push_back(p.y);
    m.z.push_back(p.z);
}
void Gz::addNormal(const glm::vec3& n) {
    if (!impl_->inBegin) throw Error("addNormal outside begin/end");
    impl_->normalQueue.insert(impl_->normalQueue.end(), {n.x, n.y, n.z});
}
void Gz::addColor(const glm::vec4& c) {
    if (!impl_->inBegin) throw Error("addColor outside begin/end");
    impl_->colorQueue.insert(impl_->colorQueue.end(), {c.r, c.g, c.b, c.a});
}

namespace {
// Fills `planes` (one per component) with one queue's entries for n vertices: entry i for vertex
// i when the queue holds n, its one entry for every vertex, or `fallback` when it is empty.
template <size_t K>
void pairQueue(const std::vector<float>& queue, const char* what, size_t n,
               const std::array<float, K>& fallback,
               const std::array<std::vector<float>*, K>& planes) {
    const size_t entries = queue.size() / K;
    if (entries != n && entries > 1)
        throw Error("end: " + std::to_string(n) + (n == 1 ? " vertex" : " vertices") + " but " +
                    std::to_string(entries) + " " + what + "s (expected " + std::to_string(n) +
                    ", 1 or none)");
    for (size_t k = 0; k < K; ++k) {
        std::vector<float>& plane = *planes[k];
        if (entries == n) {
            plane.resize(n);
            for (size_t i = 0; i < n; ++i) plane[i] = queue[i * K + k];
        } else {
            plane.assign(n, entries == 1 ? queue[k] : fallback[k]);
        }
    }
}
} // namespace

void Gz::end() {
    if (!impl_->inBegin) throw Error("end without begin");
    impl_->inBegin = false;
    Mesh batch = std::move(impl_->batch);
    impl_->batch = Mesh{};
    const size_t n = batch.vertexCount();
    if (impl_->primitive == GZ_TRIANGLES && n % 3 != 0)
        throw Error(
            "end: " + std::to_string(n) +
            (n == 1 ? " vertex is not a whole triangle (" : " vertices are not whole triangles (") +
            std::to_string(n % 3) + " left over)");
    pairQueue<3>(impl_->normalQueue, "normal", n, {0.f, 0.f, 1.f},
                 {&batch.nx, &batch.ny, &batch.nz});
    pairQueue<4>(impl_->colorQueue, "color", n, {1.f, 1.f, 1.f, 1.f},
                 {&batch.r, &batch.g, &batch.b, &batch.a});
    batch.primitive = impl_->primitive == GZ_POINTS ? Primitive::Points : Primitive::Triangles;
    impl_->draw(batch);
}

void Gz::drawMesh(const Mesh& mesh) { impl_->draw(mesh); }

void Gz::finish() { impl_->finish(); }

Image Gz::toImage() {
    if (!impl_->st.frameReady) throw Error("toImage before initFrameSize");
    impl_->finish();
    return impl_->frame.resolve(*impl_->kernels, impl_->arena);
}

std::vector<float> Gz::depthImage() {
    if (!impl_->st.frameReady) throw Error("depthImage before initFrameSize");
    impl_->finish();
    return impl_->frame.resolveDepth(*impl_->kernels, impl_->arena);
}

FrameStats Gz::stats() {
    impl_->finish();
    return impl_->st.stats;
}
void Gz::resetStats() {
    impl_->finish();
    impl_->st.stats = {};
}

std::shared_ptr<const Gz::Snapshot> Gz::snapshot() {
    impl_->finish();
    return std::make_shared<const Snapshot>(Snapshot{impl_->st, impl_->frame});
}

void Gz::restore(const Snapshot& s) {
    impl_->finish();
    impl_->st = s.state;
    impl_->frame = s.frame;
    impl_->bins.resize(impl_->frame.tilesX(), impl_->frame.tilesY());
}

const glm::dmat4& Gz::viewMatrix() const { return impl_->st.view; }
const glm::dmat4& Gz::modelMatrix() const { return impl_->st.modelStack.back(); }
const glm::dmat4& Gz::projectionMatrix() const { return impl_->st.projection; }

} // namespace gz
