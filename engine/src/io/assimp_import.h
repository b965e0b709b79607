// assimp_import.h — a mesh file read by assimp in this process.
//
// Only the gz_import program (engine/cli/gz_import.cpp) imports: gz::io::loadMesh runs that
// program (import_process.h), so that a file on which assimp crashes, hangs or runs out of
// memory costs the caller an error instead of its process.
#pragma once

#include "io/import_process.h"

#include <gz/mesh.h>

#include <span>
#include <string>

#include <glm/glm.hpp>

namespace gz::io {

// ".obj" for "dir/Model.OBJ"; "" without an extension.
std::string lowerExtension(const std::string& path);

// Whether assimp has an importer for files with extension `ext` (lower case, with the dot).
// Answered from assimpExtensions(), so that a program asking need not load assimp
// (assimp_extensions.cpp).
bool assimpReadsExtension(const std::string& ext);

// The extensions assimp 5.2 imports, as Assimp::Importer::GetExtensionList() lists them (lower
// case, without its "*."); gz_io_test checks the list against the assimp it links.
std::span<const char* const> assimpExtensions();

// The import gz::io::loadMesh describes (gz/mesh_io.h), minus the checks it makes before
// assimp sees the file, with its warnings. Throws gz::Error; may crash, hang or exhaust memory
// on a hostile file. Uses assimp's global logger while it runs: one import at a time.
importer::Imported importWithAssimp(const std::string& path, const glm::vec4& defaultColor);

} // namespace gz::io
