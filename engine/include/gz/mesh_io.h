// gz/mesh_io.h — mesh files into gz::Mesh (part of Gz::io; assimp runs in the gz_import program).
//
// Consumes: a path. Produces: an indexed or (seed format) unindexed gz::Mesh in object space.
#pragma once

#include <gz/mesh.h>

#include <cstdint>
#include <string>

#include <glm/glm.hpp>

namespace gz::io {

// Which reader a path goes to: files named *.tris, *.tri or *.txt, without an extension, or
// with one assimp has no importer for are the seed's triangle format (gz::loadTris); every
// other file goes to assimp. Case-insensitive.
bool isSeedFormat(const std::string& path);

// Reads a mesh file. Through assimp the scene is triangulated (points and lines dropped), node
// transforms are applied, identical vertices joined (the mesh stays indexed) and smooth normals
// generated where the file has none; degenerate normals become zero (ambient only). Colors:
// the file's per-vertex colors, else its material's diffuse color (alpha from its opacity),
// else defaultColor (for the seed format, whose vertices always carry a color, it is unused).
// Materials assimp makes up for files without any (for glTF the last one, which assimp always
// appends; elsewhere those named "" or "DefaultMaterial") count as no material. Smooth normals
// are the normalized sum of the unit normals of the triangles around each position. Every
// failure (unreadable file, importer error, no triangles, out-of-range indices, non-finite
// positions or colors, counts the file cannot hold) is a gz::Error naming the file, one line.
//
// assimp reads the file in a process of its own, the gz_import program (installed by Gz::io's
// package), so that a file on which it crashes, hangs or allocates without bound costs an error
// ("cannot import: the importer crashed on this file (SIGSEGV)", "... took longer than 40 s",
// "... ran out of memory (limit 1088 MB ...)"), never the calling process. Before that the file
// is checked for what is known to throw assimp off (PLY headers and face lists, element counts
// the file cannot hold), which then gets an error saying what is wrong. Safe to call from
// several threads at once (each call runs its own gz_import); seed-format files are read here,
// in this process. Only regular files are read (a FIFO would block). The importer gets none of
// the caller's descriptors, no core dumps, and dies with the calling thread; it is waited for
// by its pidfd, so a caller that reaps children itself (SIGCHLD ignored) still gets an error for
// a crash, only a vaguer one ("the importer's reply is cut short"). In a build with
// AddressSanitizer a crash can end the importer through the sanitizer's report instead
// ("the importer failed on this file (exit status 1)", or SIGABRT).
Mesh loadMesh(const std::string& path, const glm::vec4& defaultColor);

// Where and within which limits loadMesh runs the importer.
struct ImportOptions {
    // The gz_import program. Empty: $GZ_IMPORTER when set, else gz_import in the running
    // program's folder, else ../libexec/gz/gz_import from there, else the one `cmake --install`
    // puts in CMAKE_INSTALL_PREFIX/libexec/gz as configured when Gz was built. A program that
    // ships should install gz_import with itself (e.g. `install(PROGRAMS
    // $<TARGET_FILE:Gz::import> DESTINATION libexec/gz)` beside bin/); a program run where it
    // is built may pass $<TARGET_FILE:Gz::import> itself (the package's imported target).
    std::string importer;
    // Wall-clock limit on one import, in seconds; 0: 30 s plus 1 s per MB of file. The importer
    // is killed when it passes.
    double seconds = 0;
    // Limit on the importer's address space in bytes (its resident memory, in a build with
    // AddressSanitizer); 0: 1 GiB plus 64 bytes per byte of file.
    uint64_t memoryBytes = 0;
};

Mesh loadMesh(const std::string& path, const glm::vec4& defaultColor, const ImportOptions& options);

// The gz_import program loadMesh would run with these options (an explicit importer or
// $GZ_IMPORTER that is not a program: none, no search), or "" when there is none; loadMesh then
// fails with an error saying how to point it at one.
std::string importerPath(const ImportOptions& options = {});

} // namespace gz::io
