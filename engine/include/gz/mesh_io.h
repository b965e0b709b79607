// gz/mesh_io.h — mesh files into gz::Mesh (part of Gz::io; assimp runs in the gz_import program).
//
// Consumes: a path. Produces: an indexed or (seed format) unindexed gz::Mesh in object space, of
// triangles or points, and warnings of what the import dropped or changed.
#pragma once

#include <gz/mesh.h>

#include <cstdint>
#include <functional>
#include <string>

#include <glm/glm.hpp>

namespace gz::io {

// Which reader a path goes to: files named *.tris, *.tri or *.txt, without an extension, or
// with one assimp has no importer for are the seed's triangle format (gz::loadTris); every
// other file goes to assimp. Case-insensitive.
bool isSeedFormat(const std::string& path);

// Reads a mesh file. Through assimp the scene is triangulated, node transforms are applied,
// identical vertices of triangle meshes joined (the mesh stays indexed) and smooth normals
// generated where the file has none; degenerate normals become zero (ambient only). Colors: the
// file's per-vertex colors, else its material's diffuse color (alpha from its opacity), else
// defaultColor (for the seed format, whose vertices always carry a color, it is unused).
// Materials assimp makes up for files without any (for glTF the last one, which assimp always
// appends; elsewhere those named "" or "DefaultMaterial") count as no material. Smooth normals
// are the normalized sum of the unit normals of the triangles around each position. Every
// failure (unreadable file, importer error, neither triangles nor points, out-of-range indices
// that the importer does not drop itself, non-finite positions or colors, counts the file cannot
// hold) is a gz::Error naming the file, one line.
//
// Triangles, points and lines. A file with a triangle that has an area gives a triangle mesh
// (Primitive::Triangles); its points and lines are skipped, and so are its degenerate triangles
// (corners on one point or one line: an edge cross product of exactly zero, computed in double
// precision; slivers stay). A file with points but no such triangle (a PLY of vertices without
// faces, an OBJ of `p` elements or of vertices only, glTF POINTS) gives a point mesh
// (Primitive::Points, `indices` one vertex per point, vertices not joined); its lines and
// degenerate triangles are skipped. A point's normal is the file's, else (0, 0, 1) (the
// facade's default normal; points get no generated normals); its color as for triangles. A file
// of lines only, of degenerate triangles only, or of nothing, is an error ("expected triangles or
// points, found only 2 lines"). The seed format holds triangles only, kept as they are.
//
// What the import drops or changes is told as warnings (ImportWarning, through
// ImportOptions::onWarning), one per kind, with a count: faces the importer dropped for an
// out-of-range vertex index (assimp's glTF 2 reader does so without failing; counted per mesh of
// the file, not per node that draws it), degenerate triangles removed, points and line segments
// skipped, vertices given generated normals.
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
//
// This overload drops the warnings; pass ImportOptions with onWarning to get them.
Mesh loadMesh(const std::string& path, const glm::vec4& defaultColor);

// Something an import dropped or changed, and how often.
struct ImportWarning {
    enum class Kind : uint8_t {
        FacesOutOfRange,  // faces the importer dropped: a vertex index out of range
        DegenerateFaces,  // triangles removed: no area (see loadMesh)
        PointsSkipped,    // points not loaded: the file has triangles
        LinesSkipped,     // line segments not loaded: Gz draws no lines
        NormalsGenerated, // vertices given smooth normals: the file has none for them
    };
    Kind kind = Kind::FacesOutOfRange;
    uint64_t count = 0; // 1 or more

    // What happened, for a person, one line: "1 face dropped (index out of range)",
    // "2 degenerate faces removed (no area)", "3 points skipped (the file has triangles)",
    // "4 lines skipped (lines are not drawn)", "8 normals generated (none in the file)".
    // A program prints it after the file's name, e.g. "warning: PATH: " + text().
    std::string text() const;
};

// Where and within which limits loadMesh runs the importer.
struct ImportOptions {
    // The gz_import program. Empty: $GZ_IMPORTER when set, else gz_import in the running
    // program's folder, else ../libexec/gz/gz_import from there, else, in a program built
    // against the installed package (find_package(Gz)), the package's own gz_import wherever its
    // prefix is, else the one `cmake --install` puts in CMAKE_INSTALL_PREFIX/libexec/gz as
    // configured when Gz was built. A program that ships should install gz_import with itself
    // (e.g. `install(PROGRAMS $<TARGET_FILE:Gz::import> DESTINATION libexec/gz)` beside bin/).
    std::string importer;
    // Wall-clock limit on one import, in seconds; 0: 30 s plus 1 s per MB of file. The importer
    // is killed when it passes.
    double seconds = 0;
    // Limit on the importer's address space in bytes (its resident memory, in a build with
    // AddressSanitizer); 0: 1 GiB plus 64 bytes per byte of file.
    uint64_t memoryBytes = 0;
    // Called once for each kind of warning the import has, in the order of ImportWarning::Kind,
    // on loadMesh's thread before it returns the mesh (never for a load that fails). Empty: the
    // warnings are dropped. Seed-format files have none.
    std::function<void(const ImportWarning&)> onWarning;
};

Mesh loadMesh(const std::string& path, const glm::vec4& defaultColor, const ImportOptions& options);

// The gz_import program loadMesh would run with these options (an explicit importer or
// $GZ_IMPORTER that is not a program: none, no search), or "" when there is none; loadMesh then
// fails with an error saying how to point it at one.
std::string importerPath(const ImportOptions& options = {});

} // namespace gz::io
