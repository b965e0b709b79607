// mesh_import.cpp — mesh files through the seed's reader or assimp (part of Gz::io).
#include "mesh_import.h"

#include "tris.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace gz::io {
namespace {

std::string lowerExtension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

// Importer messages may span lines; gz::Error messages are one line.
std::string oneLine(std::string s) {
    std::replace_if(
        s.begin(), s.end(), [](char c) { return c == '\n' || c == '\r'; }, ' ');
    while (!s.empty() && s.back() == ' ') s.pop_back();
    return s;
}

bool finite(const aiVector3D& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// The material's diffuse color, unless assimp made the material up.
bool materialColor(const aiMaterial& material, glm::vec4& color) {
    aiString name;
    material.Get(AI_MATKEY_NAME, name);
    if (name.length == 0 || std::strcmp(name.C_Str(), AI_DEFAULT_MATERIAL_NAME) == 0) return false;
    aiColor4D diffuse;
    if (material.Get(AI_MATKEY_COLOR_DIFFUSE, diffuse) != AI_SUCCESS) return false;
    float opacity = diffuse.a;
    material.Get(AI_MATKEY_OPACITY, opacity);
    color = {diffuse.r, diffuse.g, diffuse.b, opacity};
    return true;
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
        materialColor(*scene.mMaterials[in.mMaterialIndex], color);
    }
    const aiColor4D* colors = in.HasVertexColors(0) ? in.mColors[0] : nullptr;
    const size_t base = out.vertexCount();
    for (unsigned v = 0; v < in.mNumVertices; ++v) {
        const aiVector3D& p = in.mVertices[v];
        if (!finite(p)) {
            fail("finite positions, found a non-finite one at vertex " + std::to_string(v));
        }
        aiVector3D n = in.HasNormals() ? in.mNormals[v] : aiVector3D(0, 0, 0);
        if (!finite(n)) n = aiVector3D(0, 0, 0); // degenerate faces give NaN smooth normals
        glm::vec4 c = color;
        if (colors) c = {colors[v].r, colors[v].g, colors[v].b, colors[v].a};
        if (!std::isfinite(c.r) || !std::isfinite(c.g) || !std::isfinite(c.b) ||
            !std::isfinite(c.a)) {
            fail("finite colors, found a non-finite one at vertex " + std::to_string(v));
        }
        out.addVertex(p.x, p.y, p.z, n.x, n.y, n.z, c.r, c.g, c.b, c.a);
    }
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
            out.indices.push_back(uint32_t(base + face.mIndices[k]));
        }
    }
}

Mesh loadWithAssimp(const std::string& path, const glm::vec4& defaultColor) {
    // Check readability first so a missing file reads the same as for the seed format.
    if (std::FILE* f = std::fopen(path.c_str(), "rb")) {
        std::fclose(f);
    } else {
        throw Error(path + ": cannot read: " + std::strerror(errno));
    }

    Assimp::Importer importer;
    // Points and lines are dropped: the engine draws triangles only.
    importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                                aiPrimitiveType_POINT | aiPrimitiveType_LINE);
    const aiScene* scene =
        importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                    aiProcess_GenSmoothNormals | aiProcess_PreTransformVertices |
                                    aiProcess_SortByPType | aiProcess_ValidateDataStructure);
    if (!scene) {
        throw Error(path + ": cannot import (assimp: " + oneLine(importer.GetErrorString()) + ")");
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

} // namespace

bool isSeedFormat(const std::string& path) {
    const std::string ext = lowerExtension(path);
    if (ext.empty() || ext == ".tris" || ext == ".tri" || ext == ".txt") return true;
    return !Assimp::Importer().IsExtensionSupported(ext);
}

Mesh loadMesh(const std::string& path, const glm::vec4& defaultColor) {
    return isSeedFormat(path) ? loadTris(path) : loadWithAssimp(path, defaultColor);
}

} // namespace gz::io
