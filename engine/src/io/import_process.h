// import_process.h — assimp in a process of its own: the gz_import program and loadMesh's side
// of it.
//
// loadMesh (mesh_import.cpp) starts gz_import (engine/cli/gz_import.cpp) with posix_spawn, which
// is safe in a multi-threaded caller: the child runs nothing of the caller's before exec. The
// child limits itself (address space, CPU time), imports with assimp and writes one reply to
// the pipe on its stdout; the parent reads it under a wall-clock deadline, kills the child when
// the deadline passes, and trusts nothing in the reply it has not checked.
//
// The child's stdin and stderr are /dev/null (stderr is the caller's with GZ_IMPORTER_STDERR=1).
// Command line: gz_import GZIMPORT2 MEMORY_BYTES SECONDS R G B A PATH: the protocol's name and
// version (a gz_import of another version exits 2), a decimal integer, a decimal double
// (%.17g), then hexadecimal floats as printf's %a writes them, so the default color arrives bit
// for bit.
// Reply: a ReplyHeader (kReplyHeaderBytes), then for a mesh `warnings` records (a uint32_t
// ImportWarning::Kind, 4 bytes of zeros, a uint64_t count; kinds in increasing order), its ten
// attribute arrays (x y z nx ny nz r g b a) of `vertices` floats each and `indices` uint32_t
// values (the header's `primitive` says whether three per triangle or one per point); for an
// error `messageBytes` of text. Host byte order: both ends run on one machine.
#pragma once

#include <gz/mesh.h>
#include <gz/mesh_io.h>

#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace gz::io {

// Importer messages may span lines; gz::Error messages are one line (line breaks become
// spaces, trailing spaces go).
std::string oneLine(std::string s);

} // namespace gz::io

namespace gz::io::importer {

constexpr const char* kProtocol = "GZIMPORT2";
// The reply header's size: magic, status, message length, vertex count (at byte 16), index
// count (at byte 24), primitive, warning count.
constexpr size_t kReplyHeaderBytes = 40;

// A mesh as the importer delivers it, with the warnings of its import.
struct Imported {
    Mesh mesh;
    std::vector<ImportWarning> warnings; // at most one per kind, in the order of the kinds
};

struct Request {
    std::string path;
    glm::vec4 color{1.f};
    uint64_t memoryBytes = 0;
    double seconds = 0;
};

// --- The child's side -----------------------------------------------------------------------

// gz_import's exit status when it ran out of memory (there may have been no memory left to
// write a reply), and for a command line it cannot read.
constexpr int kExitOutOfMemory = 3;
constexpr int kExitUsage = 2;

bool parseRequest(int argc, char** argv, Request& request);

// Limits this process: no core dumps, killed with the thread that started it (Linux), address
// space at request.memoryBytes (setrlimit; under AddressSanitizer,
// whose shadow memory needs terabytes of address space, a thread that ends the process when its
// resident memory passes the limit instead) and CPU time at the deadline plus a second, so that
// a child whose parent died cannot spin for ever.
void limitThisProcess(const Request& request);

// The descriptor the reply goes to: stdout moved aside, with stdout itself pointed at stderr so
// that nothing the importer prints can corrupt the reply.
int takeReplyChannel();

// Write a complete reply; false when the pipe is gone (the parent gave up).
bool writeMesh(int fd, const Mesh& mesh, const std::vector<ImportWarning>& warnings = {});
bool writeError(int fd, const std::string& message);

// --- The parent's side ----------------------------------------------------------------------

// Runs `program` on the request and returns the mesh it read and its warnings. Every failure is
// a gz::Error naming request.path: the program's own error, or that it could not start, crashed,
// timed out, ran out of memory or replied something malformed (warnings included: an unknown
// kind, a count of 0, kinds out of order). Never leaves a child running or unreaped.
Imported run(const std::string& program, const Request& request);

} // namespace gz::io::importer
