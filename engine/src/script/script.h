// script.h — scene scripts: one Gz call per line, parsed whole before anything runs.
//
// Consumes: script text (see README "Scene scripts"). Produces: a list of commands, then runs
// them against a Gz. Mesh loading and image saving come from the host (the CLI wires Gz::io), so
// this file needs neither OpenImageIO nor assimp.
#pragma once

#include <gz/gz.h>

#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace gz::script {

enum class Op {
    InitFrameSize,
    ClearColor,
    ClearDepth,
    Enable,
    Disable,
    ShadeModel,
    AddLight,
    ClearLights,
    Material,
    LookAt,
    Orthographic,
    Perspective,
    LoadIdentity,
    PushMatrix,
    PopMatrix,
    Translate,
    Rotate,
    Scale,
    Color,
    Clear,
    Draw,
    Save
};

struct Command {
    Op op;
    int line = 0;        // 1-based line in the script
    float args[10] = {}; // numeric arguments, in order; clearColor and color always have 4
    int argCount = 0;    // (a missing alpha is 1)
    unsigned flags = 0;  // Enable/Disable: GzCapability bits; Clear: GzBuffer bits;
                         // ShadeModel: GzShadeModel; InitFrameSize: PixelFormat
    std::string path;    // Draw: resolved against the script's folder; Save: as written
};

struct Script {
    std::string file; // as given, for error messages
    std::string dir;  // the script's folder ("." when none)
    std::vector<Command> commands;
};

// Throws gz::Error "file:line: what was expected" on the first malformed line.
Script parse(std::string_view text, const std::string& file);
Script load(const std::string& path); // reads the file, then parse(); a missing file is an Error

struct SaveReport {
    std::string image; // the path written
    int width = 0, height = 0;
    uint64_t triangles = 0, points = 0, fragments = 0, lit = 0;
    double msBest = 0, msMedian = 0; // over 1 + repeat renderings of the frame
};

struct Host {
    // Reads a mesh file; vertices without colors in the file get defaultColor (the script's
    // `color` in effect at the draw). Called once per distinct (path, color). Throws gz::Error.
    std::function<Mesh(const std::string& path, const glm::vec4& defaultColor)> loadMesh;
    std::function<void(const Image& image, const std::string& path)> save; // throws gz::Error
    std::function<void(const SaveReport&)> onSave;                         // optional
    // Optional: after each rendering of a frame, `frame` of `frames` saves (1-based) and
    // `rendering` of `renderings` (1 + repeat) done.
    std::function<void(size_t frame, size_t frames, int rendering, int renderings)> onProgress;
};

struct RunOptions {
    std::string outDir; // empty: the script's folder
    int repeat = 0;     // render each saved frame this many more times (for timing)
};

// Runs the script. All meshes are loaded first (loading is not part of frame times). A frame is
// the commands since the previous save; its time covers those commands (clears, draws, state)
// and finishing the rendering, not loading, saving, or the frame's initFrameSize (allocating
// the frame) and what comes before it. Errors from Gz calls are rethrown as
// gz::Error prefixed with "file:line: ".
void run(const Script& script, Gz& gz, const RunOptions& options, const Host& host);

} // namespace gz::script
