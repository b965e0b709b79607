// fuzz_tris.cpp — the seed's triangle parser (gz::parseTris) on arbitrary bytes; a mesh that
// parses is then validated and rendered on every backend (see fuzz_common.h for what counts as
// a bug).
#include "fuzz_common.h"

#include "tris.h"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    gz::Mesh mesh;
    try {
        mesh = gz::parseTris(text, "fuzz.tris");
    } catch (const gz::Error& e) {
        gzfuzz::checkMessage(e, "fuzz.tris:", gzfuzz::Text::Printable);
        gzfuzz::note(e.what());
        return 0;
    }
    try {
        mesh.validate();
    } catch (const gz::Error& e) {
        gzfuzz::bug(std::string("parsed mesh fails validate(): ") + e.what());
    }
    if (!mesh.indices.empty()) gzfuzz::bug("the seed format produced an indexed mesh");
    gzfuzz::note("parsed " + std::to_string(mesh.triangleCount()) + " triangles");
    const std::string error = gzfuzz::checkBackendsAgree(
        [&](gz::Gz& gz, gzfuzz::Outcome& out) { gzfuzz::renderMesh(gz, mesh, out); });
    if (!error.empty()) gzfuzz::bug("rendering a valid mesh failed: " + error);
    return 0;
}
