// fuzz_mesh.cpp — mesh import (gz::io::loadMesh, through assimp or the seed's reader) on
// arbitrary bytes. loadMesh reads files, so each input is written to a file on tmpfs; its first
// byte picks the file's extension (assimp chooses its importer by extension, then by content)
// and the rest is the file. A mesh that loads (triangles or points) is validated and rendered on
// every backend, and its warnings checked (see fuzz_common.h for what counts as a bug).
//
// assimp runs in loadMesh's import process (the gz_import program next to this one, built with
// the same sanitizers): a crash, hang or runaway allocation there must come back as a gz::Error.
// What this process's coverage sees is Gz's side: the checks before assimp, starting the
// importer, reading and checking its reply, and rendering what loads.
#include "fuzz_common.h"

#include <gz/mesh_io.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <vector>

#include <unistd.h>

namespace {

constexpr const char* kExtensions[] = {".obj",  ".ply", ".stl", ".off",
                                       ".gltf", ".glb", ".dae", ".tris"};
constexpr size_t kExtensionCount = sizeof kExtensions / sizeof kExtensions[0];

// A folder of this process's own in $TMPDIR, else on tmpfs, else in the temp folder; removed at
// a normal exit (a crash or a kill leaves it behind: run.sh points TMPDIR into its scratch
// folder, which it removes).
const std::filesystem::path& scratchDir() {
    static const std::filesystem::path dir = [] {
        std::filesystem::path base = "/dev/shm";
        if (std::getenv("TMPDIR") || !std::filesystem::is_directory(base))
            base = std::filesystem::temp_directory_path();
        std::string name = (base / "gz-fuzz-mesh-XXXXXX").string();
        if (!mkdtemp(name.data()))
            gzfuzz::bug("cannot create a scratch folder in " + base.string());
        return std::filesystem::path(name);
    }();
    return dir;
}

void removeScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(scratchDir(), ignored);
}

// Limits below libFuzzer's (-timeout=10, -rss_limit_mb=2048 for this process), so that the
// importer is stopped by loadMesh, as in use, before the fuzzer calls the input a hang.
gz::io::ImportOptions importOptions() {
    gz::io::ImportOptions options;
    options.seconds = 5;
    options.memoryBytes = uint64_t(1) << 30;
    return options;
}

} // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    scratchDir();
    std::atexit(removeScratchDir);
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size == 0) return 0;
    const std::string path =
        (scratchDir() / (std::string("input") + kExtensions[data[0] % kExtensionCount])).string();
    {
        std::ofstream file(path, std::ios::binary | std::ios::trunc);
        file.write(reinterpret_cast<const char*>(data + 1), std::streamsize(size - 1));
        if (!file) gzfuzz::bug("cannot write " + path);
    }
    gz::Mesh mesh;
    // Warnings (what the import dropped or changed): one per kind, in the order of the kinds,
    // each with a count, and never for a file that fails.
    std::vector<gz::io::ImportWarning> warnings;
    gz::io::ImportOptions options = importOptions();
    options.onWarning = [&](const gz::io::ImportWarning& w) {
        if (w.count == 0) gzfuzz::bug("a warning with a count of 0: " + w.text());
        if (!warnings.empty() && w.kind <= warnings.back().kind)
            gzfuzz::bug("warnings out of order: " + warnings.back().text() + ", then " + w.text());
        if (w.text().find('\n') != std::string::npos) gzfuzz::bug("a warning of two lines");
        warnings.push_back(w);
    };
    try {
        mesh = gz::io::loadMesh(path, {0.8f, 0.7f, 0.6f, 1.f}, options);
    } catch (const gz::Error& e) {
        if (!warnings.empty())
            gzfuzz::bug("warnings for a file that failed: " + warnings[0].text());
        gzfuzz::checkMessage(e, path + ":", gzfuzz::Text::OneLine);
        gzfuzz::note(e.what());
        std::filesystem::remove(path);
        return 0;
    }
    std::filesystem::remove(path);
    try {
        mesh.validate();
    } catch (const gz::Error& e) {
        gzfuzz::bug(std::string("loaded mesh fails validate(): ") + e.what());
    }
    gzfuzz::note("loaded " + std::to_string(mesh.vertexCount()) + " vertices, " +
                 std::to_string(mesh.triangleCount()) + " triangles, " +
                 std::to_string(mesh.pointCount()) + " points");
    for (const gz::io::ImportWarning& w : warnings) gzfuzz::note("warning: " + w.text());
    // An imported file that leaves nothing to draw is an error; the seed format's count of 0
    // is an empty mesh (tests/tris_test.cpp Tris.ZeroTrianglesIsAnEmptyMesh).
    const bool seedFormat = path.ends_with(".tris");
    if (mesh.triangleCount() == 0 && mesh.pointCount() == 0 &&
        !(seedFormat && mesh.vertexCount() == 0))
        gzfuzz::bug("a loaded mesh of neither triangles nor points");
    const std::string error = gzfuzz::checkBackendsAgree(
        [&](gz::Gz& gz, gzfuzz::Outcome& out) { gzfuzz::renderMesh(gz, mesh, out); });
    if (!error.empty()) gzfuzz::bug("rendering a valid mesh failed: " + error);
    return 0;
}
