// fuzz_common.h — what the three fuzz targets share: failing loudly, the checks on gz::Error
// messages, and rendering one input on every backend to check that they agree bit for bit.
//
// A fuzz target reports a bug by aborting (libFuzzer saves the input as crash-*). Besides
// crashes and sanitizer reports, the targets treat these as bugs:
// - an exception other than gz::Error escaping a Gz call;
// - a gz::Error message that is not one printable line, or (for file errors) does not start
//   with the file name;
// - a mesh that parses but fails Mesh::validate();
// - the SIMD kernels and their scalar twin (for one ISA level) producing different images or
//   depth buffers, or one failing where the other does not (gz/backend.h promises bit-identical
//   results across backends and thread counts).
#pragma once

#include <gz/gz.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

namespace gzfuzz {

// GZ_FUZZ_VERBOSE=1 in the environment: print what each input did (to check a corpus).
inline void note(const std::string& what) {
    static const bool verbose = std::getenv("GZ_FUZZ_VERBOSE") != nullptr;
    if (verbose) std::fprintf(stderr, "gz fuzz: %s\n", what.c_str());
}

[[noreturn]] inline void bug(const std::string& what) {
    std::fprintf(stderr, "\n*** gz fuzz: %s\n", what.c_str());
    std::abort();
}

// What the headers promise of gz::Error messages: one line, starting with `prefix` when it is
// not empty. The parsers' own messages are also printable ASCII (they escape the tokens they
// quote); messages that pass on a library's text (assimp's) need only be one line.
enum class Text { Printable, OneLine };
inline void checkMessage(const gz::Error& e, std::string_view prefix, Text text) {
    const std::string_view message = e.what();
    if (message.empty()) bug("empty gz::Error message");
    for (const unsigned char c : message) {
        const bool ok = text == Text::Printable ? c >= 0x20 && c < 0x7f : c != '\n' && c != '\r';
        if (!ok)
            bug("gz::Error message with byte " + std::to_string(c) + ": " + std::string(message));
    }
    if (!message.starts_with(prefix)) {
        bug("gz::Error message not starting with '" + std::string(prefix) +
            "': " + std::string(message));
    }
}

// The buffers one rendering produced (images and depth buffers, in order), and the error that
// stopped it, if any.
struct Outcome {
    std::vector<std::vector<float>> buffers;
    std::string error;
};

// An image's values as floats: an RGBA32F image's own, an RGBA8 image's bytes (0..255, exact).
inline std::vector<float> values(const gz::Image& image) {
    if (image.format() == gz::PixelFormat::Rgba32F) return image.data();
    const std::vector<uint8_t>& bytes = image.bytes();
    return std::vector<float>(bytes.begin(), bytes.end());
}

inline void addImage(gz::Gz& gz, Outcome& out) { out.buffers.push_back(values(gz.toImage())); }
inline void addDepth(gz::Gz& gz, Outcome& out) { out.buffers.push_back(gz.depthImage()); }

// Runs `render(gz, outcome)` on a fresh Gz. A gz::Error ends the rendering and is recorded;
// any other exception escapes (and so is reported by libFuzzer).
template <class Render> Outcome renderOn(const gz::Options& options, Render&& render) {
    Outcome out;
    gz::Gz gz(options);
    try {
        render(gz, out);
    } catch (const gz::Error& e) {
        out.error = e.what();
        if (out.error.empty()) out.error = "(empty gz::Error)";
    }
    return out;
}

// Bit for bit, except that every NaN counts as equal to every other NaN.
inline bool sameBits(const std::vector<float>& a, const std::vector<float>& b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i) {
        if (std::isnan(a[i]) && std::isnan(b[i])) continue;
        if (std::memcmp(&a[i], &b[i], sizeof(float)) != 0) return false;
    }
    return true;
}

inline void checkSame(const Outcome& wide, const Outcome& scalar, const char* isa) {
    const std::string where = std::string(" (") + isa + ")";
    if (wide.error != scalar.error) {
        bug("simd and scalar disagree" + where + ": error '" + wide.error + "' vs '" +
            scalar.error + "'");
    }
    if (wide.buffers.size() != scalar.buffers.size()) {
        bug("simd and scalar disagree" + where + ": " + std::to_string(wide.buffers.size()) +
            " vs " + std::to_string(scalar.buffers.size()) + " buffers");
    }
    for (size_t i = 0; i < wide.buffers.size(); ++i) {
        if (!sameBits(wide.buffers[i], scalar.buffers[i])) {
            const auto& a = wide.buffers[i];
            const auto& b = scalar.buffers[i];
            size_t k = 0;
            while (k < a.size() && k < b.size() && sameBits({a[k]}, {b[k]})) ++k;
            const std::string values =
                k < a.size() && k < b.size()
                    ? ": " + std::to_string(a[k]) + " vs " + std::to_string(b[k])
                    : ": sizes " + std::to_string(a.size()) + " vs " + std::to_string(b.size());
            bug("simd and scalar disagree" + where + " in buffer " + std::to_string(i) +
                " at float " + std::to_string(k) + values);
        }
    }
}

// Renders on both ISA levels this CPU runs, each with the SIMD kernels on every thread and with
// the scalar twin on one thread, and checks that each pair agrees. Returns the error they
// agreed on ("" for none).
template <class Render> std::string checkBackendsAgree(Render&& render) {
    std::string error;
    for (const gz::Isa isa : {gz::Isa::Baseline, gz::Isa::Avx2, gz::Isa::Avx512}) {
        if (!gz::isaSupported(isa)) continue;
        const Outcome wide = renderOn(gz::Options{gz::Backend::Simd, isa, 0}, render);
        const Outcome scalar = renderOn(gz::Options{gz::Backend::Scalar, isa, 1}, render);
        checkSame(wide, scalar, gz::isaName(isa));
        error = wide.error;
    }
    return error;
}

// A small scene around any mesh: one RGBA32F frame in perspective with depth test and lighting,
// drawn Gouraud then Phong (rotated), and one orthographic frame without lighting (drawn through
// begin/addVertex/end when the mesh has no indices) in RGBA8, the default. Mesh coordinates
// are whatever the input says, so clipping, the guard band and huge values all get exercised.
inline void renderMesh(gz::Gz& gz, const gz::Mesh& mesh, Outcome& out) {
    gz.initFrameSize(40, 24, gz::PixelFormat::Rgba32F);
    gz.clearColor({0.1f, 0.2f, 0.3f, 1.f});
    gz.clearDepth(-100.f);
    gz.enable(gz::GZ_DEPTH_TEST | gz::GZ_LIGHTING);
    gz.addLight({0, -1, 0}, {1, 0.2f, 0.2f});
    gz.addLight({-1, 0, -1}, {0.2f, 1, 0.2f});
    gz.material(0.1f, 0.5f, 0.4f, 8.f);
    gz.clear();
    gz.lookAt({3, 2, 4}, {0, 0, 0}, {0, 1, 0});
    gz.perspective(60.f, 40.f / 24.f, 0.5f, 20.f);
    gz.shadeModel(gz::GZ_GOURAUD);
    gz.drawMesh(mesh);
    gz.shadeModel(gz::GZ_PHONG);
    gz.rotate(30.f, {0, 1, 0});
    gz.drawMesh(mesh);
    addImage(gz, out);
    addDepth(gz, out);

    gz.disable(gz::GZ_LIGHTING);
    gz.initFrameSize(40, 24); // RGBA8; the same size keeps the state, and clears
    gz.lookAt({0, 0, 5}, {0, 0, 0}, {0, 1, 0});
    gz.orthographic(-2, 2, -1.5f, 1.5f, 1, 10);
    if (mesh.indices.empty()) {
        // Unindexed meshes go through the immediate-mode calls here.
        gz.begin(gz::GZ_TRIANGLES);
        for (size_t v = 0; v < mesh.vertexCount(); ++v) {
            gz.addNormal({mesh.nx[v], mesh.ny[v], mesh.nz[v]});
            gz.addColor({mesh.r[v], mesh.g[v], mesh.b[v], mesh.a[v]});
            gz.addVertex({mesh.x[v], mesh.y[v], mesh.z[v]});
        }
        gz.end();
    } else {
        gz.drawMesh(mesh);
    }
    addImage(gz, out);
    addDepth(gz, out);
}

} // namespace gzfuzz
