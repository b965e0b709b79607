// gz_import_misbehave — stands in for gz_import in tests of gz::io::loadMesh's side of the import
// process: it speaks the same command line (engine/src/io/import_process.h) and misbehaves as the
// first word of the mesh file says, the ways a crashing, hanging or broken importer could.
#include "io/import_process.h"

#include <gz/mesh.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <new>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <unistd.h>

namespace {

namespace importer = gz::io::importer;

// One triangle in the request's color.
gz::Mesh triangle(const importer::Request& request) {
    gz::Mesh m;
    const glm::vec4 c = request.color;
    m.addVertex(0, 0, 0, 0, 0, 1, c.r, c.g, c.b, c.a);
    m.addVertex(1, 0, 0, 0, 0, 1, c.r, c.g, c.b, c.a);
    m.addVertex(0, 1, 0, 0, 0, 1, c.r, c.g, c.b, c.a);
    m.indices = {0, 1, 2};
    return m;
}

void writeRaw(int fd, const void* data, size_t size) {
    if (::write(fd, data, size) != ssize_t(size)) std::_Exit(9);
}

// The first `n` bytes of the reply writeMesh would send (a reply header is
// importer::kReplyHeaderBytes: magic, status, message length, then the vertex count at byte 16
// and the index count at byte 24, ...).
std::vector<unsigned char> replyStart(const gz::Mesh& mesh, size_t n) {
    int fds[2];
    if (::pipe(fds) != 0) std::_Exit(9);
    importer::writeMesh(fds[1], mesh); // fits in the pipe's buffer
    std::vector<unsigned char> bytes(n);
    if (::read(fds[0], bytes.data(), n) != ssize_t(n)) std::_Exit(9);
    return bytes;
}

} // namespace

int main(int argc, char** argv) {
    importer::Request request;
    if (!importer::parseRequest(argc, argv, request)) return importer::kExitUsage;
    const int reply = importer::takeReplyChannel();
    importer::limitThisProcess(request);
    std::string mode;
    std::ifstream(request.path) >> mode;

    if (mode == "ok") {
        importer::writeMesh(reply, triangle(request));
    } else if (mode == "noise") { // prints on stdout, then replies
        std::printf("noise on stdout\n");
        std::fflush(stdout);
        importer::writeMesh(reply, triangle(request));
    } else if (mode == "limits") { // the limits it was given, as the triangle's x coordinates
        gz::Mesh m = triangle(request);
        m.x[1] = float(request.memoryBytes >> 20);
        m.x[2] = float(request.seconds);
        importer::writeMesh(reply, m);
    } else if (mode == "error") {
        importer::writeError(reply, request.path + ": expected\nsomething else");
    } else if (mode == "abort") {
        std::abort();
    } else if (mode == "segv") {
        std::signal(SIGSEGV, SIG_DFL); // not a sanitizer's handler: the plain crash
        std::raise(SIGSEGV);
    } else if (mode == "exit7") {
        std::_Exit(7);
    } else if (mode == "hang") {
        for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
    } else if (mode == "closed") { // no reply: the pipe closed, the process still running
        ::close(reply);
        for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
    } else if (mode == "usage") { // what a gz_import of another protocol version does
        std::_Exit(importer::kExitUsage);
    } else if (mode == "fd200") { // whether descriptor 200 is open, as the triangle's x[1]
        gz::Mesh m = triangle(request);
        m.x[1] = ::fcntl(200, F_GETFD) != -1 ? 1.f : 0.f;
        importer::writeMesh(reply, m);
    } else if (mode == "linger") { // a whole reply, then no exit
        importer::writeMesh(reply, triangle(request));
        for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
    } else if (mode == "stall") { // a header, then nothing
        const std::vector<unsigned char> head =
            replyStart(triangle(request), importer::kReplyHeaderBytes);
        writeRaw(reply, head.data(), head.size());
        for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
    } else if (mode == "alloc") { // touches memory until the limit ends it (or 4 GiB: exit 8)
        std::vector<char*> blocks;
        try {
            while (blocks.size() < 4096) {
                blocks.push_back(new char[1 << 20]);
                std::memset(blocks.back(), 1, 1 << 20);
            }
        } catch (const std::bad_alloc&) {
            std::_Exit(importer::kExitOutOfMemory);
        }
        std::_Exit(8);
    } else if (mode == "garbage") {
        const std::string text(64, 'x');
        writeRaw(reply, text.data(), text.size());
    } else if (mode == "short") {
        writeRaw(reply, "GZ", 2);
    } else if (mode == "truncated") { // the reply's first 60 bytes
        const std::vector<unsigned char> head = replyStart(triangle(request), 60);
        writeRaw(reply, head.data(), head.size());
    } else if (mode == "extra") {
        importer::writeMesh(reply, triangle(request));
        writeRaw(reply, "!", 1);
    } else if (mode == "badindex") {
        gz::Mesh m = triangle(request);
        m.indices[2] = 3;
        importer::writeMesh(reply, m);
    } else if (mode == "nan") {
        gz::Mesh m = triangle(request);
        m.y[1] = std::numeric_limits<float>::quiet_NaN();
        importer::writeMesh(reply, m);
    } else if (mode == "nannormal") {
        gz::Mesh m = triangle(request);
        m.nx[0] = std::numeric_limits<float>::infinity();
        importer::writeMesh(reply, m);
    } else if (mode == "huge") { // a header claiming 2^31 vertices (80 GiB of them)
        std::vector<unsigned char> head =
            replyStart(triangle(request), importer::kReplyHeaderBytes);
        const uint64_t vertices = uint64_t(1) << 31;
        std::memcpy(head.data() + 16, &vertices, sizeof vertices);
        writeRaw(reply, head.data(), head.size());
    } else if (mode.rfind("warnings", 0) == 0) { // a triangle with the warnings the mode names
        using Kind = gz::io::ImportWarning::Kind;
        std::vector<gz::io::ImportWarning> warnings = {{Kind::DegenerateFaces, 2},
                                                       {Kind::NormalsGenerated, 3}};
        if (mode == "warnings_unordered") std::swap(warnings[0], warnings[1]);
        if (mode == "warnings_twice") warnings[1].kind = warnings[0].kind;
        if (mode == "warnings_zero") warnings[1].count = 0;
        if (mode == "warnings_unknown") warnings[1].kind = Kind(99);
        importer::writeMesh(reply, triangle(request), warnings);
    } else if (mode == "points" || mode == "nopoints") { // two points (or none), indexed
        gz::Mesh m = triangle(request);
        m.primitive = gz::Primitive::Points;
        m.indices = {2, 0};
        if (mode == "nopoints") m.indices.clear();
        importer::writeMesh(reply, m);
    } else if (mode == "badprimitive") {
        std::vector<unsigned char> head =
            replyStart(triangle(request), importer::kReplyHeaderBytes);
        head[32] = 7; // the primitive
        writeRaw(reply, head.data(), head.size());
    } else {
        importer::writeError(reply, request.path + ": unknown mode '" + mode + "'");
    }
    std::_Exit(0);
}
