// reference_compare.cpp — gz_reference_compare: how close images Gz wrote are to the textbook
// reference (tests/reference/reference.h) for a scene script.
//
//   gz_reference_compare SCENE.scene IMAGE.png [IMAGE.png ...] [--save N] [--reference OUT.png]
//
// Consumes: a scene script and 8-bit RGB(A) images of one of its frames (the first save, or the
// N-th), as gzrender saved them, or 32-bit float ones (an RGBA32F frame saved as EXR: they are
// compared as the 8 bits an RGBA8 frame would hold, gz::toUnorm8, and as floats). Produces: a
// line about the reference (its frame and how long it took), then one line per image: how many
// pixels differ from the reference quantized as Gz saves (gz::toUnorm8 of the reference's
// doubles converted to float), how many by more than 1/255 in some channel (alpha included)
// and how many of those lie where the reference marks no close call (an edge or a depth tie,
// reference.h), the largest difference in 1/255 steps, and the PSNR over RGB (as
// tests/scenes.h `compare`, which reports 99 dB for no difference at all); for a float image
// also the mean, RMS and largest absolute difference of its RGB from the reference's doubles,
// over the pixels that are no close call.
// --reference also writes the quantized reference image. Errors: one line on stderr, exit 1.
//
// The script is parsed by the engine's parser and walked with the facade's state semantics
// (engine/src/api/gz.cpp); the reference builds its matrices with its own formulas from the
// script's float arguments, as tests/scenes.h `renderReference` does. A frame is what the
// buffers hold at its save: the draws since the last clear of both buffers (or initFrameSize),
// however many saves ago. A clear of one buffer alone after draws cannot be told to the
// reference: it is an error ("unsupported").
#include "reference/reference.h"
#include "scenes.h"
#include "script/script.h"

#include <gz/gz.h>
#include <gz/image.h>
#include <gz/mesh_io.h>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace {

using gz::Error;
using gz::GZ_COLOR_BUFFER;
using gz::GZ_DEPTH_BUFFER;
using gz::GZ_DEPTH_TEST;
using gz::GZ_LIGHTING;
using gz::GZ_PHONG;
using gz::script::Command;
using gz::script::Op;

struct Arguments {
    std::string scene;
    std::vector<std::string> images;
    int save = 1;          // 1-based
    std::string reference; // --reference PATH: also write the quantized reference there
};

Arguments parseArguments(int argc, char** argv) {
    Arguments a;
    std::vector<std::string> positional;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--save") {
            if (i + 1 >= argc) throw Error("--save: expected a number (1 for the first save)");
            const std::string n = argv[++i];
            char* end = nullptr;
            const long v = std::strtol(n.c_str(), &end, 10);
            if (n.empty() || *end != '\0' || v < 1 || v > 1000000)
                throw Error("--save: expected a number >= 1, found \"" + n + "\"");
            a.save = int(v);
        } else if (arg == "--reference") {
            if (i + 1 >= argc) throw Error("--reference: expected an image path");
            a.reference = argv[++i];
        } else if (arg.size() > 1 && arg[0] == '-') {
            throw Error("unknown option " + arg);
        } else {
            positional.push_back(arg);
        }
    }
    if (positional.size() < 2)
        throw Error("usage: gz_reference_compare SCENE.scene IMAGE.png [IMAGE.png ...] [--save N] "
                    "[--reference OUT.png]");
    a.scene = positional[0];
    a.images.assign(positional.begin() + 1, positional.end());
    return a;
}

// A draw before its vertices are expanded: the mesh and the reference's state for it.
struct PendingDraw {
    const gz::Mesh* mesh;
    gzref::Draw state; // no vertices yet
};

// The reference's frame for one save, and what it came from.
struct Scene {
    gzref::Frame frame;
    std::vector<PendingDraw> draws;
    std::string savePath;
    int saveLine = 0;
};

// The facade's state (engine/src/api/gz.cpp), with the reference's double matrices.
class Walker {
  public:
    explicit Walker(const gz::script::Script& script) : script_(script) {}

    Scene walk(int saveNumber) {
        const gzref::Mat4 identity = gzref::scale({1, 1, 1});
        view_ = projection_ = identity;
        modelStack_ = {identity};
        int saves = 0;
        for (const Command& c : script_.commands) {
            if (c.op == Op::Save && ++saves == saveNumber) {
                if (!frameReady_) fail(c, "save before initFrameSize");
                scene_.savePath = c.path;
                scene_.saveLine = c.line;
                return std::move(scene_);
            }
            apply(c);
        }
        throw Error(script_.file + ": --save " + std::to_string(saveNumber) +
                    ", but the script has " + std::to_string(saves) +
                    (saves == 1 ? " save" : " saves"));
    }

  private:
    [[noreturn]] void fail(const Command& c, const std::string& what) const {
        throw Error(script_.file + ":" + std::to_string(c.line) + ": " + what);
    }

    static std::array<double, 3> vec3(const float* a) { return {a[0], a[1], a[2]}; }

    void apply(const Command& c) {
        const float* a = c.args;
        gzref::Mat4& model = modelStack_.back();
        switch (c.op) {
        case Op::InitFrameSize: // allocates the frame and clears both buffers
            frameReady_ = true;
            scene_.frame.width = int(a[0]);
            scene_.frame.height = int(a[1]);
            clear(c, GZ_COLOR_BUFFER | GZ_DEPTH_BUFFER);
            break;
        case Op::ClearColor:
            clearColor_ = {a[0], a[1], a[2], a[3]};
            break;
        case Op::ClearDepth:
            clearDepth_ = a[0];
            break;
        case Op::Enable:
            caps_ |= c.flags;
            break;
        case Op::Disable:
            caps_ &= ~c.flags;
            break;
        case Op::ShadeModel:
            phong_ = c.flags == GZ_PHONG;
            break;
        case Op::AddLight:
            lights_.push_back({vec3(a), vec3(a + 3)});
            break;
        case Op::ClearLights:
            lights_.clear();
            break;
        case Op::Material:
            material_ = {a[0], a[1], a[2], a[3]};
            break;
        case Op::LookAt: // also resets the model matrix
            view_ = gzref::lookAt(vec3(a), vec3(a + 3), vec3(a + 6));
            model = gzref::scale({1, 1, 1});
            break;
        case Op::Orthographic:
            projection_ = gzref::orthographic(a[0], a[1], a[2], a[3], a[4], a[5]);
            perspective_ = false;
            break;
        case Op::Perspective:
            projection_ = gzref::perspective(a[0], a[1], a[2], a[3]);
            perspective_ = true;
            break;
        case Op::LoadIdentity:
            model = gzref::scale({1, 1, 1});
            break;
        case Op::PushMatrix:
            modelStack_.push_back(model);
            break;
        case Op::PopMatrix:
            if (modelStack_.size() <= 1) fail(c, "popMatrix on an empty matrix stack");
            modelStack_.pop_back();
            break;
        case Op::Translate:
            model = gzref::multiply(model, gzref::translate(vec3(a)));
            break;
        case Op::Rotate:
            model = gzref::multiply(model, gzref::rotate(a[0], vec3(a + 1)));
            break;
        case Op::Scale:
            model = gzref::multiply(model, gzref::scale(vec3(a)));
            break;
        case Op::Color: // the color of drawn vertices whose file gives none
            color_ = {a[0], a[1], a[2], a[3]};
            break;
        case Op::Clear:
            if (!frameReady_) fail(c, "clear before initFrameSize");
            clear(c, c.flags);
            break;
        case Op::Draw:
            if (!frameReady_) fail(c, "draw before initFrameSize");
            draw(c);
            break;
        case Op::Save: // an earlier frame's: the buffers stay as they are
            break;
        }
    }

    // Clearing both buffers drops what was drawn; one buffer alone only before any draw.
    void clear(const Command& c, unsigned buffers) {
        const bool color = buffers & GZ_COLOR_BUFFER, depth = buffers & GZ_DEPTH_BUFFER;
        if (color && depth) scene_.draws.clear();
        if (!scene_.draws.empty() && (color || depth))
            fail(c, std::string("unsupported: a clear of the ") + (color ? "color" : "depth") +
                        " buffer alone after draws in the frame (the reference clears both, "
                        "before its draws)");
        if (color) scene_.frame.clearColor = clearColor_;
        if (depth) scene_.frame.clearDepth = clearDepth_;
    }

    void draw(const Command& c) {
        auto [it, isNew] = meshes_.try_emplace({c.path, color_});
        if (isNew) {
            try {
                it->second =
                    gz::io::loadMesh(c.path, glm::vec4(float(color_[0]), float(color_[1]),
                                                       float(color_[2]), float(color_[3])));
                it->second.validate();
            } catch (const std::exception& e) {
                meshes_.erase(it);
                fail(c, e.what());
            }
        }
        PendingDraw d{&it->second, {}};
        d.state.points = it->second.primitive == gz::Primitive::Points;
        d.state.model = modelStack_.back();
        d.state.view = view_;
        d.state.proj = projection_;
        d.state.perspective = perspective_;
        d.state.lighting = (caps_ & GZ_LIGHTING) != 0;
        d.state.phong = phong_;
        d.state.depthTest = (caps_ & GZ_DEPTH_TEST) != 0;
        d.state.lights = lights_;
        d.state.material = material_;
        scene_.draws.push_back(std::move(d));
    }

    const gz::script::Script& script_;
    Scene scene_;
    bool frameReady_ = false;
    std::array<double, 4> clearColor_{0, 0, 0, 1};
    double clearDepth_ = -1;
    unsigned caps_ = 0;
    bool phong_ = false, perspective_ = false;
    std::vector<gzref::Light> lights_;
    gzref::Material material_{0.1f, 0.5f, 0.4f, 8.f}; // the facade's defaults, as floats
    gzref::Mat4 view_{}, projection_{};
    std::vector<gzref::Mat4> modelStack_;
    std::array<double, 4> color_{1, 1, 1, 1};
    std::map<std::pair<std::string, std::array<double, 4>>, gz::Mesh> meshes_;
};

// The draws' vertices: indices expanded, as the reference takes them.
void expand(Scene& scene, uint64_t& primitives) {
    primitives = 0;
    for (PendingDraw& p : scene.draws) {
        p.state.vertices = gztest::refVertices(*p.mesh);
        const size_t n = p.state.vertices.size();
        primitives += p.state.points ? n : n / 3;
        scene.frame.draws.push_back(std::move(p.state));
    }
    scene.draws.clear();
}

// An image file as stored (OpenImageIO would premultiply by alpha): 8-bit RGBA, or, from a file of
// 32-bit floats (an RGBA32F frame saved as EXR), its values as floats and as the 8 bits an
// RGBA8 frame would hold (gz::toUnorm8). A file of 3 channels gets alpha 255 (1).
struct ImageFile {
    std::vector<uint8_t> rgba8;
    std::vector<float> rgbaF; // empty for an 8-bit file
};

ImageFile readImage(const std::string& path, int width, int height) {
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(path, &config);
    if (!in) throw Error(path + ": cannot read: " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width != width || spec.height != height)
        throw Error(path + ": the image is " + std::to_string(spec.width) + "x" +
                    std::to_string(spec.height) + ", the frame " + std::to_string(width) + "x" +
                    std::to_string(height));
    const bool floats = spec.format == OIIO::TypeDesc::FLOAT;
    if (spec.format != OIIO::TypeDesc::UINT8 && !floats)
        throw Error(path + ": expected 8 bits or 32-bit floats per channel, found " +
                    std::string(spec.format.c_str()));
    if (spec.nchannels != 3 && spec.nchannels != 4)
        throw Error(path + ": expected RGB or RGBA, found " + std::to_string(spec.nchannels) +
                    " channels");
    const size_t pixels = size_t(width) * height;
    const int channels = spec.nchannels;
    ImageFile image;
    image.rgba8.assign(pixels * 4, 255);
    if (floats) {
        std::vector<float> in32(pixels * channels);
        if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, in32.data()))
            throw Error(path + ": cannot read: " + in->geterror());
        image.rgbaF.assign(pixels * 4, 1.f);
        for (size_t p = 0; p < pixels; ++p)
            for (int c = 0; c < channels; ++c) image.rgbaF[p * 4 + c] = in32[p * channels + c];
        for (size_t i = 0; i < image.rgbaF.size(); ++i)
            image.rgba8[i] = gz::toUnorm8(image.rgbaF[i]);
    } else {
        std::vector<uint8_t> in8(pixels * channels);
        if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT8, in8.data()))
            throw Error(path + ": cannot read: " + in->geterror());
        for (size_t p = 0; p < pixels; ++p)
            for (int c = 0; c < channels; ++c) image.rgba8[p * 4 + c] = in8[p * channels + c];
    }
    in->close();
    return image;
}

// How far a float image is from the reference's doubles, over RGB, at the pixels the reference
// does not mark as close calls (an edge or a depth tie: there either triangle is right).
struct FloatError {
    double mean = 0, rms = 0, max = 0; // absolute
    size_t pixels = 0;
};
FloatError floatError(const std::vector<float>& rgba, const gzref::Image& ref) {
    FloatError e;
    double sum = 0, squares = 0;
    for (size_t p = 0; p < size_t(ref.width) * ref.height; ++p) {
        if (ref.close[p]) continue;
        ++e.pixels;
        for (int c = 0; c < 3; ++c) {
            const double d = std::fabs(double(rgba[p * 4 + c]) - ref.rgba[p * 4 + c]);
            sum += d;
            squares += d * d;
            e.max = std::max(e.max, d);
        }
    }
    if (e.pixels != 0) {
        e.mean = sum / (3.0 * double(e.pixels));
        e.rms = std::sqrt(squares / (3.0 * double(e.pixels)));
    }
    return e;
}

void writeImage(const std::string& path, int width, int height, const std::vector<uint8_t>& rgba) {
    auto out = OIIO::ImageOutput::create(path);
    if (!out) throw Error(path + ": cannot write: " + OIIO::geterror());
    OIIO::ImageSpec spec(width, height, 4, OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:UnassociatedAlpha", 1); // as Gz saves: the colors are not premultiplied
    if (!out->open(path, spec) || !out->write_image(OIIO::TypeDesc::UINT8, rgba.data()) ||
        !out->close())
        throw Error(path + ": cannot write: " + out->geterror());
}

int run(int argc, char** argv) {
    const Arguments args = parseArguments(argc, argv);
    const gz::script::Script script = gz::script::load(args.scene);
    Walker walker(script); // holds the meshes the scene's draws point to
    Scene scene = walker.walk(args.save);
    uint64_t primitives = 0;
    expand(scene, primitives);

    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    const gzref::Image ref = gzref::render(scene.frame);
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    std::vector<uint8_t> ref8(ref.rgba.size());
    for (size_t i = 0; i < ref.rgba.size(); ++i) ref8[i] = gz::toUnorm8(float(ref.rgba[i]));

    if (!args.reference.empty()) writeImage(args.reference, ref.width, ref.height, ref8);

    // Read every image before printing anything: a bad one is an error, not a half report.
    std::vector<ImageFile> images;
    for (const std::string& path : args.images)
        images.push_back(readImage(path, ref.width, ref.height));

    std::printf("reference: %s:%d save %d (%s), %dx%d, %zu draws, %llu primitives, %.2f s\n",
                script.file.c_str(), scene.saveLine, args.save, scene.savePath.c_str(), ref.width,
                ref.height, scene.frame.draws.size(), (unsigned long long)primitives, seconds);
    for (size_t i = 0; i < images.size(); ++i) {
        const gztest::Agreement a = gztest::compareBytes(images[i].rgba8, ref);
        std::printf("%s: %zu pixels, %zu differ, %zu off by more than 1/255 (%zu not close), max "
                    "%d/255, PSNR %.2f dB",
                    args.images[i].c_str(), a.pixels, a.differ, a.offByMoreThanOne,
                    a.offAndNotClose, a.maxDifference, a.psnr);
        if (!images[i].rgbaF.empty()) { // a float image: those of its 8 bits, then its floats
            const FloatError e = floatError(images[i].rgbaF, ref);
            std::printf("; floats, over the %zu pixels not close: mean |error| %.6e, RMS %.6e, "
                        "max %.3g",
                        e.pixels, e.mean, e.rms, e.max);
        }
        std::printf("\n");
    }
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    try {
        return run(argc, argv);
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "gz_reference_compare: out of memory\n");
    } catch (const std::exception& e) {
        std::string what = e.what(); // one line, whatever OpenImageIO says
        std::replace(what.begin(), what.end(), '\n', ' ');
        std::fprintf(stderr, "gz_reference_compare: %s\n", what.c_str());
    }
    return 1;
}
