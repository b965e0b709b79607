// assimp_import.cpp — a mesh file read by assimp in this process (the gz_import program).
#include "io/assimp_import.h"

#include "io/gltf_faces.h"
#include "io/import_process.h"
#include "io/tris.h"

#include <assimp/DefaultLogger.hpp>
#include <assimp/Importer.hpp>
#include <assimp/LogStream.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <new>
#include <numeric>
#include <optional>
#include <utility>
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

// Checks that every face of mesh number `index` has `corners` vertex indices, each in range
// (what the engine relies on, checked again after assimp's steps).
void checkFaces(const std::string& path, const aiMesh& in, unsigned index, unsigned corners) {
    for (unsigned f = 0; f < in.mNumFaces; ++f) {
        const aiFace& face = in.mFaces[f];
        if (face.mNumIndices != corners) {
            throw Error(path + ": expected " + (corners == 3 ? "triangles" : "points") +
                        ", found a face with " + std::to_string(face.mNumIndices) +
                        " vertices in mesh " + std::to_string(index));
        }
        for (unsigned k = 0; k < corners; ++k) {
            if (face.mIndices[k] >= in.mNumVertices) {
                throw Error(path + ": expected vertex indices below " +
                            std::to_string(in.mNumVertices) + ", found " +
                            std::to_string(face.mIndices[k]) + " in face " + std::to_string(f) +
                            " in mesh " + std::to_string(index));
            }
        }
    }
}

// Whether a triangle has no area: its corners on one point or one line (a cross product of
// exactly zero, in double precision, where the products of floats are exact).
bool degenerate(const aiMesh& in, const aiFace& face) {
    const aiVector3D &a = in.mVertices[face.mIndices[0]], &b = in.mVertices[face.mIndices[1]],
                     &c = in.mVertices[face.mIndices[2]];
    const double ux = double(b.x) - a.x, uy = double(b.y) - a.y, uz = double(b.z) - a.z;
    const double vx = double(c.x) - a.x, vy = double(c.y) - a.y, vz = double(c.z) - a.z;
    return uy * vz - uz * vy == 0 && uz * vx - ux * vz == 0 && ux * vy - uy * vx == 0;
}

// What a mesh holds after SortByPType: one primitive type (triangulated polygons also carry the
// NGON encoding flag).
enum class Holds { Triangles, Points, Lines, Other };

Holds holds(const aiMesh& m) {
    switch (m.mPrimitiveTypes & ~aiPrimitiveType_NGONEncodingFlag) {
    case aiPrimitiveType_TRIANGLE:
        return Holds::Triangles;
    case aiPrimitiveType_POINT:
        return Holds::Points;
    case aiPrimitiveType_LINE:
        return Holds::Lines;
    default:
        return Holds::Other;
    }
}

// Appends the vertices of assimp mesh number `index` to `out`, checking what the engine relies
// on. Normals: the file's (zero where not finite), else `generated`, else (0, 0, 1).
void appendVertices(const std::string& path, const aiScene& scene, unsigned index,
                    const glm::vec4& defaultColor, const std::vector<glm::vec3>& generated,
                    Mesh& out) {
    const aiMesh& in = *scene.mMeshes[index];
    const auto fail = [&](const std::string& what) {
        throw Error(path + ": expected " + what + " in mesh " + std::to_string(index));
    };
    glm::vec4 color = defaultColor;
    if (in.mMaterialIndex < scene.mNumMaterials) {
        materialColor(scene, in.mMaterialIndex, lowerExtension(path), color);
    }
    const aiColor4D* colors = in.HasVertexColors(0) ? in.mColors[0] : nullptr;
    // OFF colors are floats in [0, 1] or integers 0..255 (Geomview); assimp passes either on as
    // read, so a file with any value above 1 holds the integer kind.
    float colorScale = 1.f;
    if (colors && lowerExtension(path) == ".off") {
        for (unsigned v = 0; v < in.mNumVertices; ++v)
            if (colors[v].r > 1.f || colors[v].g > 1.f || colors[v].b > 1.f || colors[v].a > 1.f)
                colorScale = 1.f / 255.f;
    }
    for (unsigned v = 0; v < in.mNumVertices; ++v) {
        const aiVector3D& p = in.mVertices[v];
        if (!finite(p)) {
            fail("finite positions, found a non-finite one at vertex " + std::to_string(v));
        }
        aiVector3D n(0, 0, 1);
        if (in.HasNormals()) {
            n = in.mNormals[v];
            if (!finite(n)) n = aiVector3D(0, 0, 0); // the file's own may be degenerate
        } else if (!generated.empty()) {
            n = aiVector3D(generated[v].x, generated[v].y, generated[v].z);
        }
        glm::vec4 c = color;
        if (colors) c = glm::vec4(colors[v].r, colors[v].g, colors[v].b, colors[v].a) * colorScale;
        if (!std::isfinite(c.r) || !std::isfinite(c.g) || !std::isfinite(c.b) ||
            !std::isfinite(c.a)) {
            fail("finite colors, found a non-finite one at vertex " + std::to_string(v));
        }
        out.addVertex(p.x, p.y, p.z, n.x, n.y, n.z, c.r, c.g, c.b, c.a);
    }
}

// Appends the triangles of a mesh that holds them, but the degenerate ones; returns how many of
// its vertices got generated normals.
uint64_t appendTriangles(const std::string& path, const aiScene& scene, unsigned index,
                         const glm::vec4& defaultColor, Mesh& out) {
    const aiMesh& in = *scene.mMeshes[index];
    checkFaces(path, in, index, 3); // smoothNormals reads positions through them
    const std::vector<glm::vec3> generated =
        in.HasNormals() ? std::vector<glm::vec3>() : smoothNormals(in);
    const size_t base = out.vertexCount();
    appendVertices(path, scene, index, defaultColor, generated, out);
    for (unsigned f = 0; f < in.mNumFaces; ++f) {
        if (degenerate(in, in.mFaces[f])) continue;
        for (unsigned k = 0; k < 3; ++k)
            out.indices.push_back(uint32_t(base + in.mFaces[f].mIndices[k]));
    }
    return in.HasNormals() ? 0 : in.mNumVertices;
}

void appendPoints(const std::string& path, const aiScene& scene, unsigned index,
                  const glm::vec4& defaultColor, Mesh& out) {
    const aiMesh& in = *scene.mMeshes[index];
    checkFaces(path, in, index, 1);
    const size_t base = out.vertexCount();
    appendVertices(path, scene, index, defaultColor, {}, out);
    for (unsigned f = 0; f < in.mNumFaces; ++f)
        out.indices.push_back(uint32_t(base + in.mFaces[f].mIndices[0]));
}

// Counts what assimp logs without a count: that a glTF primitive lost faces to out-of-range
// vertex indices.
class WarningStream : public Assimp::LogStream {
  public:
    explicit WarningStream(unsigned& outOfRange) : outOfRange_(outOfRange) {}
    void write(const char* message) override {
        if (std::strstr(message, "Some faces had out-of-range indices")) ++outOfRange_;
    }

  private:
    unsigned& outOfRange_;
};

// assimp's (global) logger for the length of one import, its warnings to a WarningStream.
class ImportLog {
  public:
    ImportLog() {
        Assimp::DefaultLogger::create(nullptr, Assimp::Logger::NORMAL, 0);
        Assimp::DefaultLogger::get()->attachStream(new WarningStream(outOfRange),
                                                   Assimp::Logger::Warn);
    }
    ~ImportLog() { Assimp::DefaultLogger::kill(); } // deletes the stream
    ImportLog(const ImportLog&) = delete;
    ImportLog& operator=(const ImportLog&) = delete;
    unsigned outOfRange = 0; // primitives that lost faces
};

[[noreturn]] void importFailed(const std::string& path, const Assimp::Importer& importer) {
    const std::string error = importer.GetErrorString();
    // assimp catches the exceptions of its readers and keeps only their what().
    if (error.find("bad_alloc") != std::string::npos) throw std::bad_alloc();
    throw Error(path + ": cannot import (assimp: " + oneLine(error) + ")");
}

// assimp's PLY and OBJ readers deliver a file of vertices without faces as a mesh of points
// without faces, which its own validation rejects ("contains no faces"): such a mesh gets one
// point per vertex.
void givePointCloudsFaces(aiScene& scene) {
    for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
        aiMesh* mesh = scene.mMeshes[m];
        if (!mesh || mesh->mNumFaces != 0 || mesh->mFaces || mesh->mNumVertices == 0 ||
            !mesh->mVertices || mesh->mPrimitiveTypes != aiPrimitiveType_POINT)
            continue;
        mesh->mFaces = new aiFace[mesh->mNumVertices];
        for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
            mesh->mFaces[v].mNumIndices = 1;
            mesh->mFaces[v].mIndices = new unsigned[1]{v};
        }
        mesh->mNumFaces = mesh->mNumVertices;
    }
}

// The file read and validated, before any post-processing step.
const aiScene* readValidated(Assimp::Importer& importer, const std::string& path, ImportLog& log) {
    const aiScene* scene = importer.ReadFile(path, aiProcess_ValidateDataStructure);
    if (!scene && std::strstr(importer.GetErrorString(), "contains no faces")) {
        // Perhaps a point cloud: read again without validation, give its points faces and
        // validate then. (Files of other kinds fail validation again, with the same error.)
        log.outOfRange = 0;
        scene = importer.ReadFile(path, 0);
        if (scene) {
            givePointCloudsFaces(const_cast<aiScene&>(*scene)); // assimp's scene, made by new
            scene = importer.ApplyPostProcessing(aiProcess_ValidateDataStructure);
        }
    }
    if (!scene) importFailed(path, importer);
    return scene;
}

// The faces assimp's glTF 2 reader dropped for out-of-range vertex indices (it logged that for
// `primitives` of them): the faces the file makes less those delivered, or one per primitive
// where the file cannot be counted. Before any post-processing step.
uint64_t facesOutOfRange(const std::string& path, const aiScene& scene, unsigned primitives) {
    if (primitives == 0) return 0;
    uint64_t delivered = 0;
    for (unsigned m = 0; m < scene.mNumMeshes; ++m) delivered += scene.mMeshes[m]->mNumFaces;
    uint64_t dropped = primitives;
    try {
        const text::FileBytes bytes(path);
        if (const std::optional<uint64_t> made = gltfFacesBeforeDrops(bytes.view());
            made && *made > delivered)
            dropped = std::max(dropped, *made - delivered);
    } catch (const Error&) {
        // unreadable now: the lower bound
    }
    return dropped;
}

} // namespace

importer::Imported importWithAssimp(const std::string& path, const glm::vec4& defaultColor) {
    ImportLog log;
    Assimp::Importer importer;
    const aiScene* scene = readValidated(importer, path, log);
    if (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) {
        throw Error(path + ": expected a complete scene, found an incomplete one");
    }
    const uint64_t outOfRange = facesOutOfRange(path, *scene, log.outOfRange);
    // Smooth normals are made here (smoothNormals), not by assimp. Points and lines stay (each
    // in meshes of their own) to be counted.
    scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_PreTransformVertices |
                                         aiProcess_SortByPType);
    if (!scene) importFailed(path, importer);

    // What the file holds: triangles win over points, points over lines; the rest is skipped.
    uint64_t triangles = 0, degenerates = 0, points = 0, lines = 0;
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        const aiMesh& in = *scene->mMeshes[m];
        const Holds what = holds(in);
        if (what == Holds::Points) points += in.mNumFaces;
        if (what == Holds::Lines) lines += in.mNumFaces;
        if (what != Holds::Triangles) continue;
        checkFaces(path, in, m, 3);
        for (unsigned f = 0; f < in.mNumFaces; ++f)
            ++(degenerate(in, in.mFaces[f]) ? degenerates : triangles);
    }
    const auto plural = [](uint64_t n, const char* one, const char* many) {
        return std::to_string(n) + " " + (n == 1 ? one : many);
    };
    if (triangles == 0 && points == 0) {
        if (degenerates > 0)
            throw Error(path + ": expected triangles or points, found only " +
                        plural(degenerates, "degenerate triangle", "degenerate triangles") +
                        " (no area)");
        if (lines > 0)
            throw Error(path + ": expected triangles or points, found only " +
                        plural(lines, "line", "lines"));
        throw Error(path + ": expected triangles or points, found none");
    }
    const bool asTriangles = triangles > 0;
    // Triangle meshes stay indexed: identical vertices joined. (Not points: a point's vertex is
    // its own, and joining a large point cloud takes most of its import.)
    if (asTriangles) {
        scene = importer.ApplyPostProcessing(aiProcess_JoinIdenticalVertices);
        if (!scene) importFailed(path, importer);
    }
    const Holds kept = asTriangles ? Holds::Triangles : Holds::Points;
    uint64_t vertices = 0;
    for (unsigned m = 0; m < scene->mNumMeshes; ++m)
        if (holds(*scene->mMeshes[m]) == kept) vertices += scene->mMeshes[m]->mNumVertices;
    if (vertices > UINT32_MAX) {
        throw Error(path + ": expected at most 2^32 - 1 vertices, found " +
                    std::to_string(vertices));
    }

    importer::Imported imported;
    Mesh& mesh = imported.mesh;
    mesh.primitive = asTriangles ? Primitive::Triangles : Primitive::Points;
    mesh.reserve(vertices);
    mesh.indices.reserve(asTriangles ? triangles * 3 : points);
    uint64_t generatedNormals = 0;
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        if (holds(*scene->mMeshes[m]) != kept) continue;
        if (asTriangles)
            generatedNormals += appendTriangles(path, *scene, m, defaultColor, mesh);
        else
            appendPoints(path, *scene, m, defaultColor, mesh);
    }
    using Kind = ImportWarning::Kind;
    for (const auto& [kind, count] : {std::pair{Kind::FacesOutOfRange, outOfRange},
                                      {Kind::DegenerateFaces, degenerates},
                                      {Kind::PointsSkipped, asTriangles ? points : 0},
                                      {Kind::LinesSkipped, lines},
                                      {Kind::NormalsGenerated, generatedNormals}})
        if (count > 0) imported.warnings.push_back({kind, count});
    return imported;
}

} // namespace gz::io
