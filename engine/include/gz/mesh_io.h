// gz/mesh_io.h — mesh files into gz::Mesh (part of Gz::io, the only part of Gz that links assimp).
//
// Consumes: a path. Produces: an indexed or (seed format) unindexed gz::Mesh in object space.
#pragma once

#include <gz/mesh.h>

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
Mesh loadMesh(const std::string& path, const glm::vec4& defaultColor);

} // namespace gz::io
