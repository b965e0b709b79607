// gltf_faces.h — how many faces assimp's glTF 2 importer makes of a file before it drops some.
//
// assimp 5.2's glTF 2 reader drops the faces of an indexed primitive that name a vertex past the
// end of its POSITION accessor, and says only "Some faces had out-of-range indices" (no count).
// The count is the faces it would have made, read from the file's JSON here, less the faces it
// delivered. Only the gz_import program uses this (assimp_import.cpp), after assimp has read the
// file without an error.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace gz::io {

// The faces assimp 5.2 makes of the primitives of the meshes it reads from a glTF 2 document
// (`json`: a .gltf file's bytes, or a .glb file's, whose JSON chunk is read), before any is
// dropped: per primitive, from its `mode` and the count of its `indices` accessor (else of its
// POSITION accessor) — POINTS n, LINES n/2, LINE_LOOP n, LINE_STRIP n-1, TRIANGLES n/3,
// TRIANGLE_STRIP and TRIANGLE_FAN n-2 — summed over the meshes assimp reads: those of the nodes
// reachable from the default scene, the skins' joints and the animations' targets (each mesh
// once). Empty where the document is not one assimp could have read that way (malformed JSON, a
// reference out of range, nesting deeper than 512).
std::optional<uint64_t> gltfFacesBeforeDrops(std::string_view file);

} // namespace gz::io
