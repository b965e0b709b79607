// fuzz_tris.cpp — the seed's triangle parser (gz::parseTris) on arbitrary bytes; a mesh that
// parses is then validated and rendered on every backend (see fuzz_common.h for what counts as
// a bug). Each input is also parsed in small chunks (the first byte picks the size), which must
// give the same mesh or the same error as one chunk.
#include "fuzz_common.h"

#include "io/tris.h"

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

namespace {

// The mesh, or the error message (empty if it parsed).
std::string parse(std::string_view text, size_t chunkBytes, gz::Mesh& mesh) {
    gz::TrisParse how;
    how.chunkBytes = chunkBytes;
    try {
        mesh = gz::parseTris(text, "fuzz.tris", how);
    } catch (const gz::Error& e) {
        gzfuzz::checkMessage(e, "fuzz.tris:", gzfuzz::Text::Printable);
        return e.what();
    }
    return {};
}

bool sameMesh(const gz::Mesh& a, const gz::Mesh& b) {
    // Bitwise: -0 and +0 must not compare equal, and the values are all finite.
    const auto same = [](const std::vector<float>& u, const std::vector<float>& v) {
        return u.size() == v.size() && std::memcmp(u.data(), v.data(), u.size() * 4) == 0;
    };
    return same(a.x, b.x) && same(a.y, b.y) && same(a.z, b.z) && same(a.nx, b.nx) &&
           same(a.ny, b.ny) && same(a.nz, b.nz) && same(a.r, b.r) && same(a.g, b.g) &&
           same(a.b, b.b) && same(a.a, b.a) && a.indices == b.indices;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    gz::Mesh mesh, chunked;
    const std::string error = parse(text, gz::TrisParse{}.chunkBytes, mesh);
    const size_t chunkBytes = size > 0 ? 1 + data[0] % 32 : 1;
    const std::string chunkedError = parse(text, chunkBytes, chunked);
    if (chunkedError != error)
        gzfuzz::bug("chunks of " + std::to_string(chunkBytes) + " bytes give '" + chunkedError +
                    "', one chunk '" + error + "'");
    if (!error.empty()) {
        gzfuzz::note(error);
        return 0;
    }
    if (!sameMesh(mesh, chunked))
        gzfuzz::bug("chunks of " + std::to_string(chunkBytes) + " bytes give another mesh");
    try {
        mesh.validate();
    } catch (const gz::Error& e) {
        gzfuzz::bug(std::string("parsed mesh fails validate(): ") + e.what());
    }
    if (!mesh.indices.empty()) gzfuzz::bug("the seed format produced an indexed mesh");
    gzfuzz::note("parsed " + std::to_string(mesh.triangleCount()) + " triangles");
    const std::string renderError = gzfuzz::checkBackendsAgree(
        [&](gz::Gz& gz, gzfuzz::Outcome& out) { gzfuzz::renderMesh(gz, mesh, out); });
    if (!renderError.empty()) gzfuzz::bug("rendering a valid mesh failed: " + renderError);
    return 0;
}
