// assimp_import.cpp — a mesh file read by assimp in this process (the gz_import program).
#include "assimp_import.h"

#include "import_process.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <new>
#include <numeric>
#include <vector>

#include <glm/geometric.hpp>

namespace gz::io {

namespace {

bool finite(const aiVector3D& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool isGltf(const std::string& ext) { return ext == ".gltf" || ext == ".glb"; }

// The diffuse color of material `index`, unless assimp made the material up. Most importers name
// the material they make up AI_DEFAULT_MATERIAL_NAME or leave it unnamed. glTF materials need no
// name, so there the made-up one is recognized by its place instead: assimp's glTF 2 importer
// always appends it after the file's materials.
bool materialColor(const aiScene& scene, unsigned index, const std::string& ext, glm::vec4& color) {
    const aiMaterial& material = *scene.mMaterials[index];
    if (isGltf(ext)) {
        if (index + 1 == scene.mNumMaterials) return false;
    } else {
        aiString name;
        material.Get(AI_MATKEY_NAME, name);
        if (name.length == 0 || std::strcmp(name.C_Str(), AI_DEFAULT_MATERIAL_NAME) == 0)
            return false;
    }
    aiColor4D diffuse;
    if (material.Get(AI_MATKEY_COLOR_DIFFUSE, diffuse) != AI_SUCCESS) return false;
    float opacity = diffuse.a;
    material.Get(AI_MATKEY_OPACITY, opacity);
    color = {diffuse.r, diffuse.g, diffuse.b, opacity};
    return true;
}

// Smooth normals for a triangle mesh without any: at each position, the normalized sum of the
// unit normals of the triangles touching it (at any vertex there, so seams of texture
// coordinates or colors do not show). Zero where that sum is zero or the triangles are
// degenerate. (assimp's GenSmoothNormals step is not used: on a mesh whose faces already share
// vertices, as the PLY, OFF and glTF importers deliver them, it keeps only one face's normal
// per vertex.) Indices must be in range.
std::vector<glm::vec3> smoothNormals(const aiMesh& in) {
    const unsigned n = in.mNumVertices;
    // Number the distinct positions: sort the vertices by position, equal ones get one id.
    const auto key = [&](unsigned v) {
        const aiVector3D& p = in.mVertices[v];
        return std::array<float, 3>{p.x + 0.f, p.y + 0.f, p.z + 0.f}; // -0 and +0 alike
    };
    std::vector<unsigned> order(n);
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](unsigned a, unsigned b) { return key(a) < key(b); });
    std::vector<unsigned> group(n);
    unsigned groups = 0;
    for (unsigned i = 0; i < n; ++i) {
        if (i > 0 && key(order[i]) != key(order[i - 1])) ++groups;
        group[order[i]] = groups;
    }
    std::vector<glm::vec3> sum(n > 0 ? groups + 1 : 0, glm::vec3(0));
    for (unsigned f = 0; f < in.mNumFaces; ++f) {
        const aiFace& face = in.mFaces[f];
        if (face.mNumIndices != 3) continue;
        const aiVector3D &a = in.mVertices[face.mIndices[0]], &b = in.mVertices[face.mIndices[1]],
                         &c = in.mVertices[face.mIndices[2]];
        const glm::vec3 e1(b.x - a.x, b.y - a.y, b.z - a.z), e2(c.x - a.x, c.y - a.y, c.z - a.z);
        const glm::vec3 cross = glm::cross(e1, e2);
        const float length = glm::length(cross);
        if (!(length > 0.f) || !std::isfinite(length)) continue; // degenerate
        for (unsigned k = 0; k < 3; ++k) sum[group[face.mIndices[k]]] += cross / length;
    }
    std::vector<glm::vec3> normals(n, glm::vec3(0));
    for (unsigned v = 0; v < n; ++v) {
        const glm::vec3& s = sum[group[v]];
        const float length = glm::length(s);
        if (length > 1e-6f && std::isfinite(length)) normals[v] = s / length;
    }
    return normals;
}

// Appends assimp mesh number `index` (triangles only) to `out`, checking what the engine
// relies on.
void append(const std::string& path, const aiScene& scene, unsigned index,
            const glm::vec4& defaultColor, Mesh& out) {
    const aiMesh& in = *scene.mMeshes[index];
    const auto fail = [&](const std::string& what) {
        throw Error(path + ": expected " + what + " in mesh " + std::to_string(index));
    };
    glm::vec4 color = defaultColor;
    if (in.mMaterialIndex < scene.mNumMaterials) {
        materialColor(scene, in.mMaterialIndex, lowerExtension(path), color);
    }
    // Indices first: the smooth normals read positions through them.
    for (unsigned f = 0; f < in.mNumFaces; ++f) {
        const aiFace& face = in.mFaces[f];
        if (face.mNumIndices != 3) {
            fail("triangles, found a face with " + std::to_string(face.mNumIndices) + " vertices");
        }
        for (unsigned k = 0; k < 3; ++k) {
            if (face.mIndices[k] >= in.mNumVertices) {
                fail("vertex indices below " + std::to_string(in.mNumVertices) + ", found " +
                     std::to_string(face.mIndices[k]) + " in face " + std::to_string(f));
            }
        }
    }
    const std::vector<glm::vec3> generated =
        in.HasNormals() ? std::vector<glm::vec3>() : smoothNormals(in);
    const aiColor4D* colors = in.HasVertexColors(0) ? in.mColors[0] : nullptr;
    // OFF colors are floats in [0, 1] or integers 0..255 (Geomview); assimp passes either on as
    // read, so a file with any value above 1 holds the integer kind.
    float colorScale = 1.f;
    if (colors && lowerExtension(path) == ".off") {
        for (unsigned v = 0; v < in.mNumVertices; ++v)
            if (colors[v].r > 1.f || colors[v].g > 1.f || colors[v].b > 1.f || colors[v].a > 1.f)
                colorScale = 1.f / 255.f;
    }
    const size_t base = out.vertexCount();
    for (unsigned v = 0; v < in.mNumVertices; ++v) {
        const aiVector3D& p = in.mVertices[v];
        if (!finite(p)) {
            fail("finite positions, found a non-finite one at vertex " + std::to_string(v));
        }
        aiVector3D n = in.HasNormals() ? in.mNormals[v]
                                       : aiVector3D(generated[v].x, generated[v].y, generated[v].z);
        if (!finite(n)) n = aiVector3D(0, 0, 0); // the file's own may be degenerate
        glm::vec4 c = color;
        if (colors) c = glm::vec4(colors[v].r, colors[v].g, colors[v].b, colors[v].a) * colorScale;
        if (!std::isfinite(c.r) || !std::isfinite(c.g) || !std::isfinite(c.b) ||
            !std::isfinite(c.a)) {
            fail("finite colors, found a non-finite one at vertex " + std::to_string(v));
        }
        out.addVertex(p.x, p.y, p.z, n.x, n.y, n.z, c.r, c.g, c.b, c.a);
    }
    for (unsigned f = 0; f < in.mNumFaces; ++f)
        for (unsigned k = 0; k < 3; ++k)
            out.indices.push_back(uint32_t(base + in.mFaces[f].mIndices[k]));
}

} // namespace

Mesh importWithAssimp(const std::string& path, const glm::vec4& defaultColor) {
    Assimp::Importer importer;
    // Points and lines are dropped: the engine draws triangles only. Smooth normals are made
    // here (smoothNormals), not by assimp.
    importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                                aiPrimitiveType_POINT | aiPrimitiveType_LINE);
    const aiScene* scene =
        importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                    aiProcess_PreTransformVertices | aiProcess_SortByPType |
                                    aiProcess_ValidateDataStructure);
    if (!scene) {
        const std::string error = importer.GetErrorString();
        // assimp catches the exceptions of its readers and keeps only their what().
        if (error.find("bad_alloc") != std::string::npos) throw std::bad_alloc();
        throw Error(path + ": cannot import (assimp: " + oneLine(error) + ")");
    }
    if (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) {
        throw Error(path + ": expected a complete scene, found an incomplete one");
    }

    // After SortByPType every mesh holds one primitive type; the triangle meshes are merged.
    // (Triangulated polygons also carry the NGON encoding flag.)
    const auto isTriangles = [](const aiMesh* m) {
        return (m->mPrimitiveTypes & ~aiPrimitiveType_NGONEncodingFlag) == aiPrimitiveType_TRIANGLE;
    };
    uint64_t vertices = 0, indices = 0;
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        if (!isTriangles(scene->mMeshes[m])) continue;
        vertices += scene->mMeshes[m]->mNumVertices;
        indices += uint64_t(scene->mMeshes[m]->mNumFaces) * 3;
    }
    if (indices == 0) throw Error(path + ": expected triangles, found none");
    if (vertices > UINT32_MAX) {
        throw Error(path + ": expected at most 2^32 - 1 vertices, found " +
                    std::to_string(vertices));
    }

    Mesh mesh;
    mesh.reserve(vertices);
    mesh.indices.reserve(indices);
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        if (isTriangles(scene->mMeshes[m])) append(path, *scene, m, defaultColor, mesh);
    }
    return mesh;
}

} // namespace gz::io
