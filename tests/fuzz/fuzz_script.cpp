// fuzz_script.cpp — the scene-script parser (gz::script::parse) on arbitrary bytes; a script
// that parses and is cheap enough is then run on every backend against a host whose meshes are
// tiny and fixed and whose saves keep the image (see fuzz_common.h for what counts as a bug).
#include "fuzz_common.h"

#include "script/script.h"

#include <cstddef>
#include <cstdint>

namespace {

// Paths ending in ".tris" draw two unindexed triangles carrying their own colors (the seed
// format); any other path an indexed tetrahedron in the script's color, one normal zero.
gz::Mesh tinyMesh(const std::string& path, const glm::vec4& color) {
    gz::Mesh m;
    if (path.ends_with(".tris")) {
        m.addVertex(-1, -1, 0, 0, 0, 1, 1, 0, 0, 1);
        m.addVertex(1, -1, 0, 0, 0, 1, 0, 1, 0, 1);
        m.addVertex(0, 1, 0, 0, 0, 1, 0, 0, 1, 1);
        m.addVertex(-1, 0, -1, 0, 1, 0, 1, 1, 0, 0.5f);
        m.addVertex(1, 0, -1, 0, 1, 0, 0, 1, 1, 0.5f);
        m.addVertex(0, 0, 1, 0, 1, 0, 1, 0, 1, 0.5f);
        return m;
    }
    const float p[4][3] = {{0, 1, 0}, {-1, -1, 1}, {1, -1, 1}, {0, -1, -1}};
    for (int i = 0; i < 4; ++i) {
        const float n = i == 3 ? 0.f : 1.f;
        m.addVertex(p[i][0], p[i][1], p[i][2], n * p[i][0], n * p[i][1], n * p[i][2], color.r,
                    color.g, color.b, color.a);
    }
    m.indices = {0, 1, 2, 0, 2, 3, 0, 3, 1, 1, 3, 2};
    return m;
}

// A rough cost, in microseconds, of running the script on every backend under the sanitizers,
// so that inputs stay far from the 10 s timeout. Measured per pixel of the frame: a draw that
// covers it ~2.2 us, plus ~0.85 us per light when lit per fragment; a save ~1.25 us (saved
// frames are rendered twice); a clear or a new frame ~0.1 us.
constexpr double kMaxCostMicros = 1e6;

double costMicros(const gz::script::Script& script) {
    double pixels = 0, micros = 0;
    int lights = 0;
    bool lighting = false, phong = false;
    for (const gz::script::Command& c : script.commands) {
        switch (c.op) {
        case gz::script::Op::InitFrameSize:
            pixels = double(c.args[0]) * c.args[1];
            micros += 0.1 * pixels;
            break;
        case gz::script::Op::Enable:
            lighting |= (c.flags & gz::GZ_LIGHTING) != 0;
            break;
        case gz::script::Op::Disable:
            lighting &= (c.flags & gz::GZ_LIGHTING) == 0;
            break;
        case gz::script::Op::ShadeModel:
            phong = c.flags == gz::GZ_PHONG;
            break;
        case gz::script::Op::AddLight:
            ++lights;
            break;
        case gz::script::Op::ClearLights:
            lights = 0;
            break;
        case gz::script::Op::Draw:
            micros += pixels * (2.2 + (lighting && phong ? 0.85 * lights : 0.0));
            break;
        case gz::script::Op::Clear:
            micros += 0.1 * pixels;
            break;
        case gz::script::Op::Save:
            micros += 1.25 * pixels;
            break;
        default:
            break;
        }
    }
    return micros;
}

void runScript(const gz::script::Script& script, gz::Gz& gz, gzfuzz::Outcome& out) {
    gz::script::Host host;
    host.loadMesh = tinyMesh;
    host.save = [&](const gz::Image& image, const std::string&) {
        if (image.width() < 1 || image.height() < 1) gzfuzz::bug("saved an empty image");
        out.buffers.push_back(gzfuzz::values(image)); // in the script's format
    };
    gz::script::RunOptions options;
    options.repeat = 1; // each saved frame is rendered again from a snapshot
    gz::script::run(script, gz, options, host);
    // The depth buffer the script leaves behind, if it made a frame.
    bool hasFrame = false;
    for (const gz::script::Command& c : script.commands)
        hasFrame |= c.op == gz::script::Op::InitFrameSize;
    if (hasFrame) gzfuzz::addDepth(gz, out);
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    const std::string file = "fuzz/input.scene";
    gz::script::Script script;
    try {
        script = gz::script::parse(text, file);
    } catch (const gz::Error& e) {
        gzfuzz::checkMessage(e, file + ":", gzfuzz::Text::Printable);
        gzfuzz::note(e.what());
        return 0;
    }
    if (costMicros(script) > kMaxCostMicros) {
        gzfuzz::note("parsed " + std::to_string(script.commands.size()) +
                     " commands, too costly to run");
        return 0;
    }
    const std::string error = gzfuzz::checkBackendsAgree(
        [&](gz::Gz& gz, gzfuzz::Outcome& out) { runScript(script, gz, out); });
    gzfuzz::note("parsed " + std::to_string(script.commands.size()) +
                 " commands, ran: " + (error.empty() ? "ok" : error));
    if (!error.empty()) {
        // Errors while running name the line, like parse errors.
        gzfuzz::checkMessage(gz::Error(error), file + ":", gzfuzz::Text::Printable);
    }
    return 0;
}
