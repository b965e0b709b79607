// gz_llvmpipe — races Gz against Mesa's llvmpipe on a scene script.
//
// Every saved frame is rendered twice: by Gz in-process (gz::script::run), and by OpenGL 3.3
// core through OSMesa, which interprets the script's commands itself with the same state and
// the same equations (README "Conventions") in GLSL. Per frame it prints both times, the
// speed-up and the PSNR between the two images, as a table and as JSON lines.
//
// Exit codes: 0 success, 1 bad input, I/O or OpenGL failure, 2 usage error.
#define GL_GLEXT_PROTOTYPES // libOSMesa exports every GL entry point: no loader needed
#include <GL/osmesa.h>

#include "script/json_string.h"
#include "script/script.h"
#include <gz/mesh_io.h>

#include <gz/gz.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

namespace {

using gz::script::Command;
using gz::script::Op;
using Clock = std::chrono::steady_clock;

constexpr const char* kUsage =
    "usage: gz_llvmpipe SCRIPT [--repeat N] [--threads N] [--llvmpipe-threads N] [--isa ISA]\n"
    "                   [--out-dir DIR]\n"
    "  --isa ISA     Gz's kernels: auto (default), avx512, avx2, avx2x16 or baseline\n"
    "  --repeat N    render each saved frame N more times, for timing (default 0)\n"
    "  --threads N   threads for Gz and llvmpipe (LP_NUM_THREADS); 0 = all cores (default)\n"
    "  --llvmpipe-threads N\n"
    "                LP_NUM_THREADS=N for llvmpipe whatever --threads says; 0 rasterizes on the\n"
    "                calling thread (one thread in all), 1 on one thread besides it\n"
    "  --out-dir DIR also write each frame's images, DIR/gz/NAME and DIR/llvmpipe/NAME\n";

struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct Cli {
    bool help = false;
    std::string script;
    int repeat = 0;
    int threads = 0;
    int llvmpipeThreads = -1; // LP_NUM_THREADS when >= 0, else from `threads`
    gz::Isa isa = gz::Isa::Auto;
    std::string outDir;
};

int parseInt(const std::string& flag, const std::string& value, int lo, int hi) {
    int n = 0;
    const char* end = value.data() + value.size();
    const auto [ptr, ec] = std::from_chars(value.data(), end, n);
    if (value.empty() || ptr != end || ec != std::errc() || n < lo || n > hi) {
        throw UsageError(flag + " expects an integer " + std::to_string(lo) + ".." +
                         std::to_string(hi) + ", found '" + value + "'");
    }
    return n;
}

Cli parseArgs(int argc, char** argv) {
    Cli cli;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--help" || arg == "-h") {
            cli.help = true;
            continue;
        }
        if (arg.empty() || arg[0] != '-') {
            if (!cli.script.empty()) throw UsageError("one script expected, found '" + arg + "'");
            cli.script = arg;
            continue;
        }
        if (i + 1 >= argc) throw UsageError(arg + " expects a value");
        const std::string value = argv[++i];
        if (arg == "--repeat")
            cli.repeat = parseInt(arg, value, 0, 100000);
        else if (arg == "--threads")
            cli.threads = parseInt(arg, value, 0, 1024);
        else if (arg == "--llvmpipe-threads")
            cli.llvmpipeThreads = parseInt(arg, value, 0, 1024);
        else if (arg == "--out-dir")
            cli.outDir = value;
        else if (arg == "--isa") {
            bool known = false;
            for (gz::Isa isa : {gz::Isa::Auto, gz::Isa::Avx512, gz::Isa::Avx2, gz::Isa::Baseline,
                                gz::Isa::Avx2x16})
                if (value == gz::isaName(isa)) cli.isa = isa, known = true;
            if (!known) throw UsageError("--isa expects auto, avx512, avx2, avx2x16 or baseline");
        } else
            throw UsageError("unknown option '" + arg + "'");
    }
    if (!cli.help && cli.script.empty()) throw UsageError("a script expected");
    return cli;
}

// Each distinct (path, default color) is read once, and Gz and the GL peer draw the same data.
class MeshCache {
  public:
    const gz::Mesh& get(const std::string& path, const glm::vec4& color) {
        const Key key{path, {color.r, color.g, color.b, color.a}};
        auto it = meshes_.find(key);
        if (it == meshes_.end()) it = meshes_.emplace(key, gz::io::loadMesh(path, color)).first;
        return it->second;
    }

  private:
    using Key = std::pair<std::string, std::array<float, 4>>;
    std::map<Key, gz::Mesh> meshes_; // nodes are stable: references stay valid
};

// --- Gz -----------------------------------------------------------------------------------------

struct GzFrame {
    gz::script::SaveReport report;
    gz::Image image;
};

struct GzRun {
    std::vector<GzFrame> frames;
    int threads = 0;
    std::string isa;
};

// Runs the whole script with Gz, keeping its images in memory instead of writing them. It runs
// before the OSMesa context exists, so llvmpipe's idle threads are not around during its times.
GzRun renderWithGz(const gz::script::Script& script, const Cli& cli, MeshCache& meshes) {
    gz::Options options;
    options.threads = cli.threads;
    options.isa = cli.isa;
    gz::Gz gz(options);
    GzRun run;
    run.threads = gz.threads();
    run.isa = gz::isaName(gz.isa());

    gz::script::Host host;
    host.loadMesh = [&](const std::string& path, const glm::vec4& color) {
        return meshes.get(path, color);
    };
    host.save = [&](const gz::Image& image, const std::string&) {
        run.frames.emplace_back().image = image;
    };
    host.onSave = [&](const gz::script::SaveReport& r) { run.frames.back().report = r; };
    gz::script::RunOptions runOptions;
    runOptions.repeat = cli.repeat;
    gz::script::run(script, gz, runOptions, host);
    return run;
}

// --- OpenGL through OSMesa ----------------------------------------------------------------------

// An OpenGL 3.3 core context. llvmpipe reads LP_NUM_THREADS when the context is created.
class GlContext {
  public:
    GlContext() {
        const int attribs[] = {OSMESA_FORMAT,
                               OSMESA_RGBA,
                               OSMESA_DEPTH_BITS,
                               0,
                               OSMESA_STENCIL_BITS,
                               0,
                               OSMESA_PROFILE,
                               OSMESA_CORE_PROFILE,
                               OSMESA_CONTEXT_MAJOR_VERSION,
                               3,
                               OSMESA_CONTEXT_MINOR_VERSION,
                               3,
                               0};
        ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
        if (!ctx_) throw std::runtime_error("OSMesa: cannot create an OpenGL 3.3 core context");
        // Frames render into framebuffer objects; OSMesa only wants some buffer made current.
        if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, 1, 1)) {
            OSMesaDestroyContext(ctx_);
            throw std::runtime_error("OSMesa: cannot make the context current");
        }
    }
    ~GlContext() { OSMesaDestroyContext(ctx_); }
    GlContext(const GlContext&) = delete;
    GlContext& operator=(const GlContext&) = delete;

  private:
    OSMesaContext ctx_;
    std::array<uint32_t, 1> buffer_{};
};

void checkGl(const char* what) {
    if (const GLenum e = glGetError(); e != GL_NO_ERROR) {
        char code[16];
        std::snprintf(code, sizeof code, "0x%04x", e);
        throw std::runtime_error(std::string("OpenGL error ") + code + " in " + what);
    }
}

// A framebuffer object: RGBA8 color, stored the way Gz stores 8-bit images, and float depth, as
// Gz keeps depth.
class Target {
  public:
    Target() {
        glGenFramebuffers(1, &fbo_);
        glGenRenderbuffers(2, rb_);
    }
    ~Target() {
        glDeleteRenderbuffers(2, rb_);
        glDeleteFramebuffers(1, &fbo_);
    }
    Target(const Target&) = delete;
    Target& operator=(const Target&) = delete;

    int width() const { return w_; }
    int height() const { return h_; }
    GLuint fbo() const { return fbo_; }

    void resize(int w, int h) {
        if (w == w_ && h == h_) return;
        glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
        glBindRenderbuffer(GL_RENDERBUFFER, rb_[0]);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
        glBindRenderbuffer(GL_RENDERBUFFER, rb_[1]);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, w, h);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb_[0]);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, rb_[1]);
        if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
            throw std::runtime_error("OpenGL: incomplete framebuffer");
        w_ = w;
        h_ = h;
    }

  private:
    GLuint fbo_ = 0, rb_[2] = {};
    int w_ = 0, h_ = 0;
};

// Color and depth from one target into another of the same size.
void copyTarget(const Target& from, const Target& to) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, from.fbo());
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, to.fbo());
    glBlitFramebuffer(0, 0, from.width(), from.height(), 0, 0, to.width(), to.height(),
                      GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT, GL_NEAREST);
}

// One mesh in GPU memory: interleaved position, normal, color (attributes 0, 1, 2), indices.
struct GpuMesh {
    GLuint vao = 0, vbo = 0, ebo = 0;
    GLsizei count = 0; // indices, or vertices when not indexed
};

GpuMesh upload(const gz::Mesh& m) {
    constexpr int kFloats = 10;
    std::vector<float> interleaved(m.vertexCount() * kFloats);
    for (size_t i = 0; i < m.vertexCount(); ++i) {
        float* v = &interleaved[i * kFloats];
        for (const auto* p : {&m.x, &m.y, &m.z, &m.nx, &m.ny, &m.nz, &m.r, &m.g, &m.b, &m.a})
            *v++ = (*p)[i];
    }
    GpuMesh g;
    glGenVertexArrays(1, &g.vao);
    glBindVertexArray(g.vao);
    glGenBuffers(1, &g.vbo);
    glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(interleaved.size() * sizeof(float)),
                 interleaved.data(), GL_STATIC_DRAW);
    const GLsizei stride = kFloats * sizeof(float);
    const int sizes[3] = {3, 3, 4}, offsets[3] = {0, 3, 6};
    for (GLuint a = 0; a < 3; ++a) {
        glEnableVertexAttribArray(a);
        glVertexAttribPointer(a, sizes[a], GL_FLOAT, GL_FALSE, stride,
                              reinterpret_cast<const void*>(offsets[a] * sizeof(float)));
    }
    g.count = GLsizei(m.triangleCount() * 3);
    if (!m.indices.empty()) {
        glGenBuffers(1, &g.ebo);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ebo);
        glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(m.indices.size() * sizeof(uint32_t)),
                     m.indices.data(), GL_STATIC_DRAW);
    }
    glBindVertexArray(0);
    checkGl("mesh upload");
    return g;
}

// --- Shaders ------------------------------------------------------------------------------------

enum class Shading { Colors, Gouraud, Phong };

// One program per (light count, projection, shading): the light count is a compile-time constant
// so llvmpipe's compiler can unroll the light loop.
struct ProgramKey {
    int lights;
    bool perspective;
    Shading shading;
    auto operator<=>(const ProgramKey&) const = default;
};

struct Program {
    GLuint id = 0;
    GLint mvp, mv, normalMatrix, kA, s, lightL, lightKd, lightKs; // -1 where unused
};

// Shared by both stages: the Gz lighting equation (gz/gz.h), in eye space.
constexpr const char* kLighting = R"(
uniform float kA;
uniform float s;
#if LIGHTS > 0
uniform vec3 lightL[LIGHTS];  // unit direction to each light
uniform vec3 lightKd[LIGHTS]; // kD * I
uniform vec3 lightKs[LIGHTS]; // kS * I
#endif

// A zero vector stays zero (a zero normal gets ambient light only).
vec3 unit(vec3 v) {
    return dot(v, v) > 0.0 ? normalize(v) : vec3(0.0);
}

// The unit direction to the eye from eye-space position p.
vec3 toEye(vec3 p) {
#if PERSPECTIVE
    return -unit(p);
#else
    return vec3(0.0, 0.0, 1.0); // the eye is at infinity along +z
#endif
}

vec3 light(vec3 n, vec3 v, vec3 c) {
    vec3 lit = kA * c;
#if LIGHTS > 0
    for (int i = 0; i < LIGHTS; ++i) {
        float ndl = dot(n, lightL[i]);
        vec3 r = 2.0 * ndl * n - lightL[i];
        float rdv = dot(r, v);
        // GLSL leaves pow(0, s) undefined; Gz takes 0^0 = 1, as std::pow.
        float spec = rdv > 0.0 ? pow(rdv, s) : (s == 0.0 ? 1.0 : 0.0);
        lit += clamp(lightKd[i] * max(ndl, 0.0), 0.0, 1.0);
        if (ndl > 0.0) lit += clamp(lightKs[i] * spec, 0.0, 1.0);
    }
#endif
    return lit;
}
)";

constexpr const char* kVertex = R"(
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec4 color;
uniform mat4 mvp;
uniform mat4 mv;
uniform mat3 normalMatrix; // inverse transpose of mat3(mv)
out vec4 vColor;
#if SHADING == 2
out vec3 vNormal;
out vec3 vEye;
#endif

void main() {
    gl_Position = mvp * vec4(position, 1.0);
#if SHADING == 0
    vColor = color;
#else
    vec3 n = unit(normalMatrix * normal);
    vec3 eye = (mv * vec4(position, 1.0)).xyz;
#if SHADING == 1
    vColor = vec4(light(n, toEye(eye), color.rgb), color.a); // unclamped, interpolated
#else
    vColor = color;
    vNormal = n;
    vEye = eye;
#endif
#endif
}
)";

constexpr const char* kFragment = R"(
in vec4 vColor;
#if SHADING == 2
in vec3 vNormal;
in vec3 vEye;
#endif
out vec4 fragColor;

void main() {
#if SHADING == 2
    fragColor = vec4(light(unit(vNormal), toEye(vEye), vColor.rgb), vColor.a);
#else
    fragColor = vColor;
#endif
}
)";

GLuint compile(GLenum stage, const std::string& source) {
    const GLuint shader = glCreateShader(stage);
    const char* text = source.c_str();
    glShaderSource(shader, 1, &text, nullptr);
    glCompileShader(shader);
    GLint ok = 0;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[4096] = {};
        glGetShaderInfoLog(shader, sizeof log, nullptr, log);
        throw std::runtime_error(std::string("GLSL compile error: ") + log);
    }
    return shader;
}

Program buildProgram(const ProgramKey& key) {
    const std::string header = "#version 330 core\n#define LIGHTS " + std::to_string(key.lights) +
                               "\n#define PERSPECTIVE " + (key.perspective ? "1" : "0") +
                               "\n#define SHADING " + std::to_string(int(key.shading)) + "\n";
    const GLuint vs = compile(GL_VERTEX_SHADER, header + kLighting + kVertex);
    const GLuint fs = compile(GL_FRAGMENT_SHADER, header + kLighting + kFragment);
    Program p;
    p.id = glCreateProgram();
    glAttachShader(p.id, vs);
    glAttachShader(p.id, fs);
    glLinkProgram(p.id);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = 0;
    glGetProgramiv(p.id, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[4096] = {};
        glGetProgramInfoLog(p.id, sizeof log, nullptr, log);
        throw std::runtime_error(std::string("GLSL link error: ") + log);
    }
    const auto at = [&](const char* name) { return glGetUniformLocation(p.id, name); };
    p.mvp = at("mvp");
    p.mv = at("mv");
    p.normalMatrix = at("normalMatrix");
    p.kA = at("kA");
    p.s = at("s");
    p.lightL = at("lightL");
    p.lightKd = at("lightKd");
    p.lightKs = at("lightKs");
    return p;
}

// --- The peer: the script's commands on OpenGL --------------------------------------------------

struct LightSource {
    glm::dvec3 direction; // world space, the way the light travels
    glm::dvec3 color;
};

// The Gz context state (gz.cpp's State), with its defaults.
struct State {
    glm::vec4 clearColor{0.f, 0.f, 0.f, 1.f};
    float clearDepth = -1.f;
    unsigned caps = 0;
    gz::GzShadeModel shadeModel = gz::GZ_GOURAUD;
    std::vector<LightSource> lights;
    float kA = 0.1f, kD = 0.5f, kS = 0.4f, s = 8.f;
    glm::dmat4 view{1.0}, projection{1.0};
    bool perspective = false;
    std::vector<glm::dmat4> modelStack{glm::dmat4(1.0)}; // back() is the model matrix
};

struct PeerFrame {
    int width = 0, height = 0;
    std::vector<uint8_t> rgba; // row 0 at the top
    double msBest = 0, msMedian = 0;
    // The median over the renderings of the process's CPU time over the wall time (only
    // llvmpipe's threads run then): how many cores it kept busy.
    double coresBusy = 0;
};

class GlPeer {
  public:
    GlPeer(const gz::script::Script& script, MeshCache& meshes)
        : script_(script), meshOf_(script.commands.size()) {
        // The same (path, color) per draw as gz::script::run, each mesh uploaded once.
        std::map<const gz::Mesh*, size_t> uploaded;
        glm::vec4 color(1.f);
        for (size_t i = 0; i < script.commands.size(); ++i) {
            const Command& c = script.commands[i];
            if (c.op == Op::Color) color = {c.args[0], c.args[1], c.args[2], c.args[3]};
            if (c.op != Op::Draw) continue;
            const gz::Mesh& mesh = meshes.get(c.path, color);
            const auto [it, isNew] = uploaded.try_emplace(&mesh, gpu_.size());
            if (isNew) gpu_.push_back(upload(mesh));
            meshOf_[i] = it->second;
        }
        glDisable(GL_DITHER); // 8-bit stores are plain rounding, as Gz's
        glDepthFunc(GL_LESS);
    }

    ~GlPeer() {
        for (const GpuMesh& g : gpu_) {
            glDeleteBuffers(1, &g.vbo);
            glDeleteBuffers(1, &g.ebo);
            glDeleteVertexArrays(1, &g.vao);
        }
        for (const auto& [key, p] : programs_) glDeleteProgram(p.id);
    }
    GlPeer(const GlPeer&) = delete;
    GlPeer& operator=(const GlPeer&) = delete;

    // Runs the whole script once, untimed, so that GLSL compiling and llvmpipe's JIT of its
    // shader and state variants stay out of the frame times (Gz compiles nothing at run time).
    void warmUp() {
        execute(0, script_.commands.size());
        glFinish();
        checkGl("the warm-up run");
        st_ = State{};
    }

    // Renders each saved frame 1 + repeat times, as gz::script::run does: a frame is the
    // commands since the previous save; repeats start again from the state and the buffers
    // before the frame.
    std::vector<PeerFrame> render(int repeat) {
        std::vector<PeerFrame> frames;
        size_t begin = 0;
        for (size_t i = 0; i < script_.commands.size(); ++i) {
            if (script_.commands[i].op != Op::Save) continue;
            frames.push_back(renderFrame(begin, i, repeat));
            begin = i + 1;
        }
        return frames;
    }

  private:
    PeerFrame renderFrame(size_t begin, size_t end, int repeat) {
        const State before = st_;
        if (repeat > 0) {
            saved_.resize(frame_.width(), frame_.height());
            copyTarget(frame_, saved_);
            useFrame();
        }
        std::vector<double> ms, busy;
        const auto time = [&] {
            const Timing t = timed(begin, end);
            ms.push_back(t.wallMs);
            busy.push_back(t.cpuMs / t.wallMs);
        };
        time();
        PeerFrame f = readPixels();
        for (int r = 0; r < repeat; ++r) {
            st_ = before;
            frame_.resize(saved_.width(), saved_.height());
            copyTarget(saved_, frame_);
            useFrame();
            time();
        }
        checkGl("a frame");
        f.msBest = *std::min_element(ms.begin(), ms.end());
        f.msMedian = median(ms);
        f.coresBusy = median(busy);
        return f;
    }

    // Draws, clears and reads go to frame_.
    void useFrame() {
        glBindFramebuffer(GL_FRAMEBUFFER, frame_.fbo());
        glViewport(0, 0, frame_.width(), frame_.height());
    }

    static double median(std::vector<double> v) {
        std::sort(v.begin(), v.end());
        const size_t mid = v.size() / 2;
        return v.size() % 2 ? v[mid] : (v[mid - 1] + v[mid]) / 2;
    }

    // CPU time of all of the process's threads. Linux counts a thread running on another core
    // up to its last scheduler tick or switch; after glFinish llvmpipe's threads go to sleep,
    // so the figure is close (a few percent on short frames at most).
    static double cpuMs() {
        timespec t{};
        clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
        return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
    }

    struct Timing {
        double wallMs, cpuMs;
    };
    // Wall and CPU milliseconds to run commands [begin, end) until llvmpipe has finished them.
    Timing timed(size_t begin, size_t end) {
        glFinish(); // nothing earlier (uploads, restores) is still in flight
        const double cpu0 = cpuMs();
        const auto start = Clock::now();
        execute(begin, end);
        glFinish();
        const double wall = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
        return {wall, cpuMs() - cpu0};
    }

    PeerFrame readPixels() const {
        PeerFrame f;
        f.width = frame_.width();
        f.height = frame_.height();
        const size_t row = size_t(f.width) * 4;
        std::vector<uint8_t> gl(row * f.height);
        glReadPixels(0, 0, f.width, f.height, GL_RGBA, GL_UNSIGNED_BYTE, gl.data());
        // GL's row 0 is the bottom one, Gz's the top one.
        f.rgba.resize(gl.size());
        for (int y = 0; y < f.height; ++y)
            std::copy_n(&gl[(f.height - 1 - y) * row], row, &f.rgba[y * row]);
        return f;
    }

    void execute(size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) apply(i);
    }

    void apply(size_t i) {
        const Command& c = script_.commands[i];
        const float* a = c.args;
        const auto vec3 = [](const float* v) { return glm::dvec3(v[0], v[1], v[2]); };
        glm::dmat4& model = st_.modelStack.back();
        switch (c.op) {
        case Op::InitFrameSize: // llvmpipe renders RGBA8 whatever format Gz's frame has
            frame_.resize(int(a[0]), int(a[1]));
            useFrame();
            clear(gz::GZ_COLOR_BUFFER | gz::GZ_DEPTH_BUFFER);
            break;
        case Op::ClearColor:
            st_.clearColor = {a[0], a[1], a[2], a[3]};
            break;
        case Op::ClearDepth:
            st_.clearDepth = a[0];
            break;
        case Op::Enable:
            st_.caps |= c.flags;
            break;
        case Op::Disable:
            st_.caps &= ~c.flags;
            break;
        case Op::ShadeModel:
            st_.shadeModel = gz::GzShadeModel(c.flags);
            break;
        case Op::AddLight:
            st_.lights.push_back({vec3(a), vec3(a + 3)});
            break;
        case Op::ClearLights:
            st_.lights.clear();
            break;
        case Op::Material:
            st_.kA = a[0];
            st_.kD = a[1];
            st_.kS = a[2];
            st_.s = a[3];
            break;
        case Op::LookAt:
            st_.view = glm::lookAt(vec3(a), vec3(a + 3), vec3(a + 6));
            model = glm::dmat4(1.0);
            break;
        case Op::Orthographic:
            st_.projection = glm::ortho(double(a[0]), double(a[1]), double(a[2]), double(a[3]),
                                        double(a[4]), double(a[5]));
            st_.perspective = false;
            break;
        case Op::Perspective:
            st_.projection = glm::perspective(glm::radians(double(a[0])), double(a[1]),
                                              double(a[2]), double(a[3]));
            st_.perspective = true;
            break;
        case Op::LoadIdentity:
            model = glm::dmat4(1.0);
            break;
        case Op::PushMatrix:
            st_.modelStack.push_back(model);
            break;
        case Op::PopMatrix:
            st_.modelStack.pop_back(); // Gz has already rejected a pop of the last matrix
            break;
        case Op::Translate:
            model = glm::translate(model, vec3(a));
            break;
        case Op::Rotate:
            model = glm::rotate(model, glm::radians(double(a[0])), vec3(a + 1));
            break;
        case Op::Scale:
            model = glm::scale(model, vec3(a));
            break;
        case Op::Clear:
            clear(c.flags);
            break;
        case Op::Draw:
            draw(gpu_[meshOf_[i]]);
            break;
        case Op::Color: // applied when the meshes were uploaded
        case Op::Save:  // the frame loop reads the pixels
            break;
        }
    }

    void clear(unsigned buffers) {
        GLbitfield bits = 0;
        if (buffers & gz::GZ_COLOR_BUFFER) {
            const glm::vec4& c = st_.clearColor;
            glClearColor(c.r, c.g, c.b, c.a);
            bits |= GL_COLOR_BUFFER_BIT;
        }
        if (buffers & gz::GZ_DEPTH_BUFFER) {
            // Gz's depth d is -z_ndc; GL's window depth is (z_ndc + 1) / 2 = (1 - d) / 2.
            glClearDepth(std::clamp((1.0 - st_.clearDepth) / 2.0, 0.0, 1.0));
            bits |= GL_DEPTH_BUFFER_BIT;
        }
        glClear(bits);
    }

    const Program& program(const ProgramKey& key) {
        auto it = programs_.find(key);
        if (it == programs_.end()) it = programs_.emplace(key, buildProgram(key)).first;
        return it->second;
    }

    void draw(const GpuMesh& mesh) {
        if (mesh.count == 0) return;
        const bool lighting = (st_.caps & gz::GZ_LIGHTING) != 0;
        const Shading shading = !lighting                        ? Shading::Colors
                                : st_.shadeModel == gz::GZ_PHONG ? Shading::Phong
                                                                 : Shading::Gouraud;
        const Program& p =
            program({lighting ? int(st_.lights.size()) : 0, lighting && st_.perspective, shading});
        glUseProgram(p.id);

        // Matrices in double, then float, as Gz does.
        const glm::dmat4 mv = st_.view * st_.modelStack.back();
        const glm::mat4 mvp(st_.projection * mv), mvf(mv);
        const glm::mat3 normalMatrix(glm::inverseTranspose(glm::dmat3(mv)));
        glUniformMatrix4fv(p.mvp, 1, GL_FALSE, glm::value_ptr(mvp));
        glUniformMatrix4fv(p.mv, 1, GL_FALSE, glm::value_ptr(mvf));
        glUniformMatrix3fv(p.normalMatrix, 1, GL_FALSE, glm::value_ptr(normalMatrix));
        if (lighting) setLights(p);

        if (st_.caps & gz::GZ_DEPTH_TEST)
            glEnable(GL_DEPTH_TEST);
        else
            glDisable(GL_DEPTH_TEST); // as in Gz, fragments then land without writing depth

        glBindVertexArray(mesh.vao);
        if (mesh.ebo)
            glDrawElements(GL_TRIANGLES, mesh.count, GL_UNSIGNED_INT, nullptr);
        else
            glDrawArrays(GL_TRIANGLES, 0, mesh.count);
    }

    // Lights into eye space on the CPU, in double (gz.cpp's eyeLights): L = -normalize(mat3(view)
    // * direction), zero for a zero direction.
    void setLights(const Program& p) {
        glUniform1f(p.kA, st_.kA);
        glUniform1f(p.s, st_.s);
        if (st_.lights.empty()) return;
        const glm::dmat3 view3(st_.view);
        std::vector<glm::vec3> L, kd, ks;
        for (const LightSource& l : st_.lights) {
            const glm::dvec3 dir = view3 * l.direction;
            const double len = glm::length(dir);
            L.emplace_back(len > 0 ? -dir / len : glm::dvec3(0.0));
            kd.emplace_back(double(st_.kD) * l.color);
            ks.emplace_back(double(st_.kS) * l.color);
        }
        const GLsizei n = GLsizei(L.size());
        glUniform3fv(p.lightL, n, glm::value_ptr(L[0]));
        glUniform3fv(p.lightKd, n, glm::value_ptr(kd[0]));
        glUniform3fv(p.lightKs, n, glm::value_ptr(ks[0]));
    }

    const gz::script::Script& script_;
    std::vector<GpuMesh> gpu_;
    std::vector<size_t> meshOf_; // per command: its mesh in gpu_ (draws only)
    std::map<ProgramKey, Program> programs_;
    Target frame_, saved_; // saved_: the buffers before the frame, for repeats
    State st_;
};

// --- Report -------------------------------------------------------------------------------------

// PSNR of the RGB channels of two 8-bit RGBA images; infinite when they are equal.
double psnrRgb(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
    double sum = 0;
    for (size_t i = 0; i < a.size(); i += 4) {
        for (size_t c = 0; c < 3; ++c) {
            const double d = double(a[i + c]) - double(b[i + c]);
            sum += d * d;
        }
    }
    if (sum == 0) return std::numeric_limits<double>::infinity();
    const double mse = sum / double(a.size() / 4 * 3);
    return 10 * std::log10(255.0 * 255.0 / mse);
}

// llvmpipe's frame as an RGBA8 image: its bytes, saved as they are.
gz::Image toImage(const PeerFrame& f) {
    gz::Image image(f.width, f.height, gz::PixelFormat::Rgba8);
    for (int y = 0; y < f.height; ++y) {
        for (int x = 0; x < f.width; ++x) {
            const uint8_t* in = &f.rgba[(size_t(y) * f.width + x) * 4];
            std::copy(in, in + 4, image.pixel8(x, y));
        }
    }
    return image;
}

void saveInto(const gz::Image& image, const std::filesystem::path& path) {
    std::filesystem::create_directories(path.parent_path());
    image.save(path.string());
}

int run(const Cli& cli) {
    const gz::script::Script script = gz::script::load(cli.script);
    MeshCache meshes;
    const GzRun gzRun = renderWithGz(script, cli, meshes);

    // llvmpipe's rasterizer threads: LP_NUM_THREADS, or by default one per core (0: none, the
    // calling thread rasterizes).
    const int cores = int(std::max(1u, std::thread::hardware_concurrency()));
    const int lpThreads = cli.llvmpipeThreads >= 0 ? cli.llvmpipeThreads
                          : cli.threads > 0        ? cli.threads
                                                   : cores;
    if (cli.llvmpipeThreads >= 0 || cli.threads > 0)
        setenv("LP_NUM_THREADS", std::to_string(lpThreads).c_str(), 1);
    else
        unsetenv("LP_NUM_THREADS"); // a value inherited from the shell would not be the default
    const GlContext context;
    GlPeer peer(script, meshes);
    peer.warmUp();
    const std::vector<PeerFrame> frames = peer.render(cli.repeat);
    if (frames.size() != gzRun.frames.size())
        throw std::runtime_error("Gz and llvmpipe saved different numbers of frames");

    std::vector<std::string> names;
    for (const Command& c : script.commands)
        if (c.op == Op::Save) names.push_back(c.path);
    int nameWidth = 5;
    for (const std::string& n : names) nameWidth = std::max(nameWidth, int(n.size()));

    std::printf("%s: %d renders per frame (1 + repeat %d), times in ms (best / median)\n",
                cli.script.c_str(), 1 + cli.repeat, cli.repeat);
    std::printf("Gz:       %d thread%s, %s kernels\n", gzRun.threads, gzRun.threads == 1 ? "" : "s",
                gzRun.isa.c_str());
    const std::string lpSetting = cli.llvmpipeThreads >= 0 || cli.threads > 0
                                      ? "LP_NUM_THREADS=" + std::to_string(lpThreads)
                                      : std::string("LP_NUM_THREADS unset: one per core");
    // Besides them, the calling thread runs the vertex shaders and bins the triangles.
    std::printf("llvmpipe: %d rasterizer thread%s besides the calling one (%s), %s, %s\n",
                lpThreads, lpThreads == 1 ? "" : "s", lpSetting.c_str(),
                reinterpret_cast<const char*>(glGetString(GL_RENDERER)),
                reinterpret_cast<const char*>(glGetString(GL_VERSION)));
    std::printf("%-*s  %9s  %9s  %17s  %17s  %8s  %8s  %7s\n", nameWidth, "image", "size",
                "triangles", "Gz ms", "llvmpipe ms", "lp cores", "speed-up", "PSNR dB");

    std::vector<std::string> json;
    for (size_t i = 0; i < frames.size(); ++i) {
        const GzFrame& g = gzRun.frames[i];
        const PeerFrame& l = frames[i];
        if (g.image.width() != l.width || g.image.height() != l.height)
            throw std::runtime_error(names[i] + ": Gz and llvmpipe frame sizes differ");
        // Gz's image as its 8-bit file holds it, in either frame format (an RGBA8 frame's own
        // bytes; an RGBA32F frame's floats quantized as saved), against llvmpipe's RGBA8 buffer.
        const double psnr = psnrRgb(g.image.toRgba8(), l.rgba);
        const double speedup = l.msMedian / g.report.msMedian;
        const std::string size = std::to_string(l.width) + "x" + std::to_string(l.height);
        char psnrJson[32] = "null"; // JSON has no infinity
        if (!std::isinf(psnr)) std::snprintf(psnrJson, sizeof psnrJson, "%.3f", psnr);
        std::printf("%-*s  %9s  %9llu  %7.3f / %7.3f  %7.3f / %7.3f  %8.2f  %7.2fx  %7.2f\n",
                    nameWidth, names[i].c_str(), size.c_str(),
                    (unsigned long long)g.report.triangles, g.report.msBest, g.report.msMedian,
                    l.msBest, l.msMedian, l.coresBusy, speedup, psnr);

        char fields[512];
        std::snprintf(fields, sizeof fields,
                      ",\"width\":%d,\"height\":%d,\"triangles\":%llu,\"repeat\":%d,"
                      "\"gz_threads\":%d,\"gz_isa\":\"%s\",\"llvmpipe_threads\":%d,"
                      "\"gz_ms_best\":%.4f,"
                      "\"gz_ms_median\":%.4f,\"llvmpipe_ms_best\":%.4f,\"llvmpipe_ms_median\":%.4f,"
                      "\"llvmpipe_cores_busy\":%.3f,\"speedup\":%.4f,\"psnr_db\":%s}",
                      l.width, l.height, (unsigned long long)g.report.triangles, cli.repeat,
                      gzRun.threads, gzRun.isa.c_str(), lpThreads, g.report.msBest,
                      g.report.msMedian, l.msBest, l.msMedian, l.coresBusy, speedup, psnrJson);
        json.push_back("{\"peer\":\"llvmpipe\",\"image\":" + gz::jsonString(names[i]) + fields);

        if (!cli.outDir.empty()) {
            const std::filesystem::path dir(cli.outDir);
            saveInto(g.image, dir / "gz" / names[i]);
            saveInto(toImage(l), dir / "llvmpipe" / names[i]);
        }
    }
    for (const std::string& line : json) std::printf("%s\n", line.c_str());
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    Cli cli;
    try {
        cli = parseArgs(argc, argv);
    } catch (const UsageError& e) {
        std::cerr << "gz_llvmpipe: " << e.what() << '\n' << kUsage;
        return 2;
    }
    if (cli.help) {
        std::cout << kUsage;
        return 0;
    }
    try {
        return run(cli);
    } catch (const std::exception& e) {
        std::string message = e.what();
        std::replace(message.begin(), message.end(), '\n', ' ');
        std::cerr << message << '\n';
    }
    return 1;
}
