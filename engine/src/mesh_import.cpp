// mesh_import.cpp — mesh files through the seed's reader or assimp (part of Gz::io).
#include <gz/mesh_io.h>

#include "tris.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>
#include <vector>

#include <glm/geometric.hpp>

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

// --- Checks before assimp ------------------------------------------------------------------
// Where assimp (5.2) trusts a file too far, the file is checked first: a PLY header without
// end_header makes its reader loop forever; element counts in PLY, OFF and Collada headers are
// allocated before the data is read, so a tiny file can ask for gigabytes; and the OFF reader
// clamps out-of-range vertex indices into range instead of failing. Each check rejects only
// files that cannot be valid; anything it does not understand it leaves to assimp.

// Counts a file of `bytes` bytes cannot hold, at `perElement` bytes at least per element.
bool tooMany(uint64_t count, uint64_t perElement, uint64_t bytes) {
    return perElement > 0 && count > bytes / perElement;
}

std::string countError(const std::string& path, uint64_t count, const std::string& what,
                       uint64_t bytes) {
    return path + ": expected counts the file can hold, found " + std::to_string(count) + " " +
           what + " in " + std::to_string(bytes) + " bytes";
}

bool parseCount(const std::string& token, uint64_t& value) {
    if (token.empty() || token.size() > 20 ||
        !std::all_of(token.begin(), token.end(), [](char c) { return c >= '0' && c <= '9'; }))
        return false;
    errno = 0;
    value = std::strtoull(token.c_str(), nullptr, 10);
    return errno == 0;
}

uint64_t plyTypeSize(const std::string& t) {
    if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
    if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
    if (t == "double" || t == "float64") return 8;
    return 4; // int, uint, float, int32, uint32, float32 (unknown types: assimp decides)
}

// PLY: the header must end in end_header (within the first MiB), and the elements it declares
// must fit in the rest of the file: in ASCII every value takes a digit and a separator, in
// binary every scalar property its size and every list at least its count.
void checkPly(const std::string& path, std::istream& file, uint64_t size) {
    constexpr uint64_t kMaxHeader = 1 << 20;
    std::string head(size_t(std::min(size, kMaxHeader)), '\0');
    file.read(head.data(), std::streamsize(head.size()));
    head.resize(size_t(file.gcount()));
    std::istringstream in(head);
    std::string line;
    uint64_t at = 0;
    bool ascii = true, first = true;
    struct Element {
        std::string name;
        uint64_t count = 0, ascii = 0, binary = 0;
    };
    std::vector<Element> elements;
    for (;;) {
        if (!std::getline(in, line) || in.eof()) { // a line must end in a newline
            if (first) return;                     // not a PLY header: assimp decides
            throw Error(path + ": expected a PLY header ending in end_header, found " +
                        (size > kMaxHeader ? "none in the first MiB" : "the end of the file"));
        }
        at += line.size() + 1;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        std::istringstream words(line);
        std::string word;
        words >> word;
        if (first) {
            first = false; // the caller saw assimp's PLY magic: "ply", any case, any suffix
            continue;
        }
        if (word == "end_header") break;
        if (word == "format") {
            std::string f;
            words >> f;
            ascii = f == "ascii";
        } else if (word == "element") {
            Element e;
            std::string count;
            words >> e.name >> count;
            if (!parseCount(count, e.count)) // assimp's reader would read on forever
                throw Error(path + ": expected an element count in the PLY header, found '" +
                            count.substr(0, 20) + "'");
            elements.push_back(e);
        } else if (word == "property" && !elements.empty()) {
            std::string type;
            words >> type;
            if (type == "list") words >> type; // the count's type
            elements.back().ascii += 2;
            elements.back().binary += plyTypeSize(type);
        }
    }
    const uint64_t body = size > at ? size - at : 0;
    uint64_t need = 0;
    for (const Element& e : elements) {
        const uint64_t per = ascii ? e.ascii : e.binary;
        // ASCII: the last value of the file needs no separator.
        const uint64_t room = body - std::min(need, body) + (ascii ? 1 : 0);
        if (tooMany(e.count, per, room)) {
            throw Error(countError(path, e.count, "'" + e.name + "' elements", body));
        }
        need += e.count * per;
    }
}

// OFF: "[C|N|CN|ST]OFF", then vertex, face (and edge) counts, the vertices one per line, then per
// face line its vertex count and vertex indices. Checks that the counts fit in the file (every
// vertex and face takes two bytes at least) and that every index names a vertex.
void checkOff(const std::string& path, std::istream& in, uint64_t size) {
    std::vector<std::string> line;
    const auto next = [&]() {
        std::string text;
        while (std::getline(in, text)) {
            const size_t hash = text.find('#');
            if (hash != std::string::npos) text.erase(hash);
            std::istringstream words(text);
            line.clear();
            for (std::string w; words >> w;) line.push_back(w);
            if (!line.empty()) return true;
        }
        return false;
    };
    if (!next()) return;
    static const char* kKeywords[] = {"OFF", "COFF", "NOFF", "CNOFF", "NCOFF", "STOFF"};
    if (std::any_of(std::begin(kKeywords), std::end(kKeywords),
                    [&](const char* k) { return line[0] == k; })) {
        line.erase(line.begin());
        if (line.empty() && !next()) return;
    }
    uint64_t vertices = 0, faces = 0;
    if (line.size() < 2 || !parseCount(line[0], vertices) || !parseCount(line[1], faces)) return;
    if (tooMany(vertices, 2, size)) throw Error(countError(path, vertices, "vertices", size));
    if (tooMany(faces, 2, size)) throw Error(countError(path, faces, "faces", size));
    for (uint64_t v = 0; v < vertices; ++v)
        if (!next()) return;
    for (uint64_t f = 0; f < faces; ++f) {
        if (!next()) return;
        uint64_t n = 0, index = 0;
        if (!parseCount(line[0], n) || n + 1 > line.size()) return; // assimp decides
        for (uint64_t k = 1; k <= n; ++k) {
            if (!parseCount(line[k], index)) return;
            if (index >= vertices) {
                throw Error(path + ": expected vertex indices below " + std::to_string(vertices) +
                            ", found " + std::to_string(index) + " in face " + std::to_string(f));
            }
        }
    }
}

// Collada: every count="N" (arrays, accessors, primitives) counts things written out in the
// file, each a byte at least.
void checkCollada(const std::string& path, std::istream& in, uint64_t size) {
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    const std::string key = "count=\"";
    for (size_t at = text.find(key); at != std::string::npos; at = text.find(key, at + 1)) {
        const size_t begin = at + key.size(), end = text.find('"', begin);
        uint64_t count = 0;
        if (end == std::string::npos || !parseCount(text.substr(begin, end - begin), count))
            continue;
        if (count > size) throw Error(countError(path, count, "items", size));
    }
}

// assimp takes a file as PLY when its first three bytes are "ply" in any case, whatever the
// extension (a reader that declines a file hands it on to one chosen by content).
bool looksLikePly(std::istream& in) {
    char magic[3] = {};
    in.read(magic, 3);
    const bool ply = in.gcount() == 3 && std::tolower(magic[0]) == 'p' &&
                     std::tolower(magic[1]) == 'l' && std::tolower(magic[2]) == 'y';
    in.clear();
    in.seekg(0);
    return ply;
}

void checkBeforeAssimp(const std::string& path) {
    const std::string ext = lowerExtension(path);
    std::ifstream in(path, std::ios::binary);
    std::error_code ec;
    const uint64_t size = std::filesystem::file_size(path, ec);
    if (!in || ec) return; // assimp reports it
    // (Not for .stl: a binary STL's 80-byte header is free text, and assimp reads it as STL.)
    if (ext != ".stl" && looksLikePly(in)) return checkPly(path, in, size);
    if (ext == ".off") checkOff(path, in, size);
    if (ext == ".dae") checkCollada(path, in, size);
}

Mesh loadWithAssimp(const std::string& path, const glm::vec4& defaultColor) {
    // Check readability first so a missing file reads the same as for the seed format.
    if (std::FILE* f = std::fopen(path.c_str(), "rb")) {
        std::fclose(f);
    } else {
        throw Error(path + ": cannot read: " + std::strerror(errno));
    }
    checkBeforeAssimp(path);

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
