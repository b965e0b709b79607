// gz_import — reads one mesh file with assimp and writes it to stdout for gz::io::loadMesh.
//
// Not a program for people: loadMesh starts it for each mesh file assimp reads, so that a file on
// which assimp crashes, hangs or runs out of memory ends this process, not the caller's. The
// command line and the reply are described in engine/src/io/import_process.h.
//
// Exit status: 0 after a reply (a mesh and its warnings, or an error), 3 out of memory, 2 a command
// line it does not take (another protocol version, or not run by loadMesh).
#include "io/assimp_import.h"
#include "io/import_process.h"

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>

#include <unistd.h>

int main(int argc, char** argv) {
    namespace importer = gz::io::importer;
    importer::Request request;
    if (!importer::parseRequest(argc, argv, request)) {
        std::fprintf(stderr,
                     "usage: gz_import %s MEMORY_BYTES SECONDS R G B A PATH (run by "
                     "gz::io::loadMesh)\n",
                     importer::kProtocol);
        return importer::kExitUsage;
    }
    const int reply = importer::takeReplyChannel();
    importer::limitThisProcess(request);
    try {
        const importer::Imported imported = gz::io::importWithAssimp(request.path, request.color);
        importer::writeMesh(reply, imported.mesh, imported.warnings);
    } catch (const std::bad_alloc&) {
        std::_Exit(importer::kExitOutOfMemory);
    } catch (const std::exception& e) {
        importer::writeError(reply, e.what());
    }
    // No teardown: the scene is freed with the process (and a sanitized build's leak check,
    // which assimp's error paths would fail, does not run).
    std::_Exit(0);
}
