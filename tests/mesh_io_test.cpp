// Mesh import (assimp) and image files (OpenImageIO).
//
// Expected values come from the fixtures' own text (tests/data/meshes/*, each says what it holds),
// from hand computation written next to the check, or from the other formats of the same model;
// never from running the code under test. loadMesh runs assimp in a process of its own; the
// hostile-file tests load through loadMesh in a forked child as well (under an address-space cap
// and a time limit), so that a crash, hang or huge allocation on Gz's own side fails its test
// instead of the whole binary.
#include "scenes.h"

#include <gz/image.h>
#include <gz/mesh.h>
#include <gz/mesh_io.h>

#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <poll.h>
#include <pwd.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;

const fs::path kMeshes = fs::path(GZ_TEST_DATA_DIR) / "meshes";
const fs::path kModels = "/usr/share/assimp/models"; // Debian's assimp-testmodels
const glm::vec4 kDefault{0.3f, 0.6f, 0.9f, 0.7f};    // the caller's color in these tests

// --- small helpers ------------------------------------------------------------------------------

std::string readBytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

void writeBytes(const fs::path& p, const std::string& bytes) {
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), std::streamsize(bytes.size()));
    ASSERT_TRUE(out.good()) << p;
}

template <class T> void put(std::string& s, T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    s.append(b, sizeof(T));
}

// A fresh directory, removed with everything in it at the end of the test.
class TempDir {
  public:
    TempDir() {
        std::string t = (fs::temp_directory_path() / "gz_io_test_XXXXXX").string();
        if (!mkdtemp(t.data())) throw std::runtime_error("mkdtemp failed");
        path_ = t;
    }
    ~TempDir() {
        std::error_code ec;
        fs::permissions(path_, fs::perms::owner_all, fs::perm_options::add, ec);
        for (const auto& e : fs::recursive_directory_iterator(path_, ec))
            if (e.is_directory(ec)) fs::permissions(e.path(), fs::perms::owner_all, ec);
        fs::remove_all(path_, ec);
    }
    const fs::path& path() const { return path_; }
    fs::path operator/(const std::string& name) const { return path_ / name; }

  private:
    fs::path path_;
};

std::set<std::string> listing(const fs::path& dir) {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
    return names;
}

// What is wrong with a loaded mesh, or "" if it is one the engine can draw: consistent arrays and
// in-range indices (Mesh::validate), at least one triangle or point, every value finite.
std::string meshProblem(const gz::Mesh& m) {
    try {
        m.validate();
    } catch (const gz::Error& e) {
        return std::string("validate: ") + e.what();
    }
    if (m.triangleCount() == 0 && m.pointCount() == 0) return "no triangles or points";
    for (const std::vector<float>* a :
         {&m.x, &m.y, &m.z, &m.nx, &m.ny, &m.nz, &m.r, &m.g, &m.b, &m.a})
        for (float v : *a)
            if (!std::isfinite(v)) return "a non-finite value";
    return "";
}

glm::vec3 position(const gz::Mesh& m, size_t v) { return {m.x[v], m.y[v], m.z[v]}; }
glm::vec3 normal(const gz::Mesh& m, size_t v) { return {m.nx[v], m.ny[v], m.nz[v]}; }
glm::vec4 color(const gz::Mesh& m, size_t v) { return {m.r[v], m.g[v], m.b[v], m.a[v]}; }

std::string str(const glm::vec3& v) {
    std::ostringstream s;
    s << "(" << v.x << ", " << v.y << ", " << v.z << ")";
    return s.str();
}
std::string str(const glm::vec4& v) {
    std::ostringstream s;
    s << "(" << v.x << ", " << v.y << ", " << v.z << ", " << v.w << ")";
    return s.str();
}

bool near(const glm::vec3& a, const glm::vec3& b, float eps) {
    return std::abs(a.x - b.x) <= eps && std::abs(a.y - b.y) <= eps && std::abs(a.z - b.z) <= eps;
}
bool near(const glm::vec4& a, const glm::vec4& b, float eps) {
    return near(glm::vec3(a), glm::vec3(b), eps) && std::abs(a.w - b.w) <= eps;
}

// The mesh's triangles as corner positions, each triangle's corners sorted (so neither the
// winding start nor the vertex numbering matters), the whole list sorted.
using Tri = std::array<std::array<float, 3>, 3>;
std::vector<Tri> triangles(const gz::Mesh& m) {
    std::vector<Tri> out;
    for (size_t t = 0; t < m.triangleCount(); ++t) {
        Tri tri;
        for (int k = 0; k < 3; ++k) {
            const size_t v = m.indices.empty() ? 3 * t + k : m.indices[3 * t + k];
            tri[k] = {m.x[v], m.y[v], m.z[v]};
        }
        std::sort(tri.begin(), tri.end());
        out.push_back(tri);
    }
    std::sort(out.begin(), out.end());
    return out;
}

// Expects `f` to throw a gz::Error whose message is one line starting with "<path>:".
template <class F> std::string expectErrorNaming(const std::string& path, F&& f) {
    try {
        f();
    } catch (const gz::Error& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind(path + ":", 0), 0u)
            << "message does not start with the path: " << what;
        EXPECT_EQ(what.find('\n'), std::string::npos) << "message is not one line: " << what;
        return what;
    } catch (const std::exception& e) {
        ADD_FAILURE() << path << ": threw a non-gz exception: " << e.what();
        return "";
    }
    ADD_FAILURE() << path << ": did not throw";
    return "";
}

// --- the cube of tests/data/meshes/cube.* -------------------------------------------------------

// [-1, 1]^3, corners numbered as in cube.obj (minus one), 12 triangles as in the fixtures.
const std::array<glm::vec3, 8> kCubeCorners = {{{-1, -1, -1},
                                                {1, -1, -1},
                                                {1, 1, -1},
                                                {-1, 1, -1},
                                                {-1, -1, 1},
                                                {1, -1, 1},
                                                {1, 1, 1},
                                                {-1, 1, 1}}};
const std::array<std::array<uint32_t, 3>, 12> kCubeFaces = {{{0, 3, 2},
                                                             {0, 2, 1},
                                                             {4, 5, 6},
                                                             {4, 6, 7},
                                                             {0, 4, 7},
                                                             {0, 7, 3},
                                                             {1, 2, 6},
                                                             {1, 6, 5},
                                                             {0, 1, 5},
                                                             {0, 5, 4},
                                                             {3, 7, 6},
                                                             {3, 6, 2}}};

gz::Mesh expectedCube() {
    gz::Mesh m;
    for (const glm::vec3& p : kCubeCorners) m.addVertex(p.x, p.y, p.z, 0, 0, 0, 1, 1, 1, 1);
    for (const auto& f : kCubeFaces) m.indices.insert(m.indices.end(), f.begin(), f.end());
    return m;
}

// --- glTF 2 files, written by the test ----------------------------------------------------------
// glTF keeps its geometry in binary buffers, so these files are built here from the arrays below
// rather than checked in: a .gltf with the buffer as a base64 data URI, or a .glb (JSON chunk and
// BIN chunk). The JSON is spelled out in the helper; the geometry is the literal arrays.

std::string base64(const std::string& in) {
    static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    size_t i = 0;
    for (; i + 2 < in.size(); i += 3) {
        const uint32_t n =
            uint32_t(uint8_t(in[i])) << 16 | uint32_t(uint8_t(in[i + 1])) << 8 | uint8_t(in[i + 2]);
        for (int s : {18, 12, 6, 0}) out += k[(n >> s) & 63];
    }
    if (i + 1 == in.size()) {
        const uint32_t n = uint32_t(uint8_t(in[i])) << 16;
        out += k[(n >> 18) & 63], out += k[(n >> 12) & 63], out += "==";
    } else if (i + 2 == in.size()) {
        const uint32_t n = uint32_t(uint8_t(in[i])) << 16 | uint32_t(uint8_t(in[i + 1])) << 8;
        out += k[(n >> 18) & 63], out += k[(n >> 12) & 63], out += k[(n >> 6) & 63], out += '=';
    }
    return out;
}

struct Gltf {
    std::vector<float> positions; // x y z per vertex
    std::vector<float> normals;   // empty, or x y z per vertex
    std::vector<uint32_t> indices;
    std::string nodes = R"([{"mesh":0}])"; // the "nodes" array; node 0 is the scene's root
    std::string materials;                 // the "materials" array, or empty
    int material = -1;                     // the primitive's material, or none
    // Hostile variants.
    std::string positionCount; // overrides the POSITION accessor's count
    std::string indexCount;    // overrides the index accessor's count
};

// The JSON without its closing "buffers" entry and the buffer it refers to: positions, then
// indices, then normals. Accessors: 0 positions, 1 indices, 2 normals (if any).
std::string gltfJson(const Gltf& g, std::string& bin) {
    bin.clear();
    for (float v : g.positions) put(bin, v);
    const size_t indicesAt = bin.size();
    for (uint32_t i : g.indices) put(bin, i);
    const size_t normalsAt = bin.size();
    for (float v : g.normals) put(bin, v);
    const size_t vertices = g.positions.size() / 3;
    float lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0}; // the bounds of the finite coordinates
    for (size_t v = 0; v < vertices; ++v)
        for (int c = 0; c < 3; ++c) {
            const float x = g.positions[3 * v + c];
            if (!std::isfinite(x)) continue;
            lo[c] = v == 0 ? x : std::min(lo[c], x);
            hi[c] = v == 0 ? x : std::max(hi[c], x);
        }
    std::ostringstream j;
    j.precision(9);
    j << R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":)" << g.nodes
      << R"(,"meshes":[{"primitives":[{"attributes":{"POSITION":0)";
    if (!g.normals.empty()) j << R"(,"NORMAL":2)";
    j << R"(},"indices":1,"mode":4)";
    if (g.material >= 0) j << R"(,"material":)" << g.material;
    j << "}]}]";
    if (!g.materials.empty()) j << R"(,"materials":)" << g.materials;
    j << R"(,"accessors":[{"bufferView":0,"componentType":5126,"count":)"
      << (g.positionCount.empty() ? std::to_string(vertices) : g.positionCount)
      << R"(,"type":"VEC3","min":[)" << lo[0] << "," << lo[1] << "," << lo[2] << R"(],"max":[)"
      << hi[0] << "," << hi[1] << "," << hi[2] << "]}";
    j << R"(,{"bufferView":1,"componentType":5125,"count":)"
      << (g.indexCount.empty() ? std::to_string(g.indices.size()) : g.indexCount)
      << R"(,"type":"SCALAR"})";
    if (!g.normals.empty())
        j << R"(,{"bufferView":2,"componentType":5126,"count":)" << vertices
          << R"(,"type":"VEC3"})";
    j << R"(],"bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":)" << indicesAt
      << R"(,"target":34962},{"buffer":0,"byteOffset":)" << indicesAt << R"(,"byteLength":)"
      << normalsAt - indicesAt << R"(,"target":34963})";
    if (!g.normals.empty())
        j << R"(,{"buffer":0,"byteOffset":)" << normalsAt << R"(,"byteLength":)"
          << bin.size() - normalsAt << R"(,"target":34962})";
    j << "]";
    return j.str();
}

void writeGltf(const fs::path& path, const Gltf& g) {
    std::string bin;
    std::string json = gltfJson(g, bin);
    if (path.extension() == ".gltf") {
        writeBytes(path, json + R"(,"buffers":[{"byteLength":)" + std::to_string(bin.size()) +
                             R"(,"uri":"data:application/octet-stream;base64,)" + base64(bin) +
                             "\"}]}");
        return;
    }
    json += R"(,"buffers":[{"byteLength":)" + std::to_string(bin.size()) + "}]}";
    while (json.size() % 4) json += ' ';
    while (bin.size() % 4) bin += '\0';
    std::string glb;
    put(glb, uint32_t(0x46546C67)); // "glTF"
    put(glb, uint32_t(2));
    put(glb, uint32_t(12 + 8 + json.size() + 8 + bin.size()));
    put(glb, uint32_t(json.size()));
    put(glb, uint32_t(0x4E4F534A)); // "JSON"
    glb += json;
    put(glb, uint32_t(bin.size()));
    put(glb, uint32_t(0x004E4942)); // "BIN\0"
    glb += bin;
    writeBytes(path, glb);
}

// The cube, stored as [0, 1]^3 under a parent node translating by (-1, -1, -1) and a child node
// scaling by 2: world = T * S, so p -> 2p - 1 gives [-1, 1]^3 again (the reverse order, S * T,
// would give [-2, 0]^3).
Gltf gltfCube() {
    Gltf g;
    for (const glm::vec3& p : kCubeCorners) {
        g.positions.push_back((p.x + 1) / 2);
        g.positions.push_back((p.y + 1) / 2);
        g.positions.push_back((p.z + 1) / 2);
    }
    for (const auto& f : kCubeFaces) g.indices.insert(g.indices.end(), f.begin(), f.end());
    g.nodes = R"([{"translation":[-1,-1,-1],"children":[1]},{"scale":[2,2,2],"mesh":0}])";
    return g;
}

// Every format's cube: the checked-in fixtures and the two glTF files written into `dir`.
std::vector<fs::path> cubeFiles(const TempDir& dir, bool withStl) {
    writeGltf(dir / "cube.gltf", gltfCube());
    writeGltf(dir / "cube.glb", gltfCube());
    std::vector<fs::path> files = {kMeshes / "cube.obj", kMeshes / "cube.ply", kMeshes / "cube.off",
                                   kMeshes / "cube.dae", dir / "cube.gltf",    dir / "cube.glb"};
    if (withStl) files.push_back(kMeshes / "cube.stl");
    return files;
}

// --- 1. formats, node transforms, normals, colors -----------------------------------------------

TEST(MeshFormats, TheCubeLoadsFromEveryFormat) {
    // Same 12 triangles at the same positions from OBJ, PLY, OFF, STL, Collada, .gltf and .glb.
    // Collada and glTF store [0, 1]^3 under node transforms: matching proves those are applied.
    TempDir dir;
    const std::vector<Tri> expected = triangles(expectedCube());
    for (const fs::path& f : cubeFiles(dir, true)) {
        SCOPED_TRACE(f.string());
        gz::Mesh m;
        ASSERT_NO_THROW(m = gz::io::loadMesh(f.string(), kDefault));
        EXPECT_EQ(meshProblem(m), "");
        EXPECT_EQ(triangles(m), expected);
    }
}

TEST(MeshFormats, IndexedMeshesStayIndexed) {
    // 36 triangle corners over 8 distinct positions: joined, the cube has 8 vertices (more where
    // a position carries different normals, e.g. STL's facet normals: 6 faces x 4 = 24).
    TempDir dir;
    for (const fs::path& f : cubeFiles(dir, true)) {
        SCOPED_TRACE(f.string());
        const gz::Mesh m = gz::io::loadMesh(f.string(), kDefault);
        ASSERT_EQ(m.indices.size(), 36u);
        EXPECT_GE(m.vertexCount(), 8u);
        EXPECT_LE(m.vertexCount(), 24u);
    }
    // A real model: spider.obj has 762 positions and 1368 triangles, 56 of them degenerate
    // (removed, as the CLI test counts them); joined, it keeps far fewer vertices than 3 per
    // triangle.
    if (!fs::exists(kModels)) GTEST_SKIP() << "no " << kModels;
    const gz::Mesh spider = gz::io::loadMesh((kModels / "OBJ/spider.obj").string(), kDefault);
    EXPECT_EQ(spider.triangleCount(), 1312u);
    EXPECT_FALSE(spider.indices.empty());
    EXPECT_LT(spider.vertexCount(), 2 * spider.triangleCount());
}

TEST(MeshFormats, VariantsOfTheFormatsLoad) {
    // Spellings the checks before assimp must let through: CRLF line ends and comment / obj_info
    // lines in a PLY header, a big-endian binary PLY, an OFF with its counts on the keyword's
    // line, and COFF with integer RGBA per vertex (0..255, Geomview's convention; here
    // (255, 0, 0, 255), (0, 255, 0, 255), (0, 0, 255, 255) on the corners (0,0,0), (1,0,0),
    // (0,1,0)) and with float RGBA in [0, 1].
    TempDir dir;
    std::string crlf;
    for (char c : readBytes(kMeshes / "cube.ply")) {
        if (c == '\n') crlf += '\r';
        crlf += c;
    }
    writeBytes(dir / "crlf.ply", crlf);
    std::string big =
        "ply\nformat binary_big_endian 1.0\ncomment a comment\nobj_info made by hand\n"
        "element vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 12\nproperty list uchar int vertex_indices\nend_header\n";
    const auto putBig = [&](uint32_t bits) {
        for (int s : {24, 16, 8, 0}) big += char((bits >> s) & 0xFF);
    };
    for (const glm::vec3& p : kCubeCorners)
        for (float v : {p.x, p.y, p.z}) {
            uint32_t bits;
            std::memcpy(&bits, &v, 4);
            putBig(bits);
        }
    for (const auto& f : kCubeFaces) {
        big += char(3);
        for (uint32_t i : f) putBig(i);
    }
    writeBytes(dir / "big_endian.ply", big);
    const std::string off = readBytes(kMeshes / "cube.off");
    writeBytes(dir / "inline.off", "OFF 8 12 0\n" + off.substr(off.find("\n8 12 0\n") + 8));
    for (const char* name : {"crlf.ply", "big_endian.ply", "inline.off"}) {
        SCOPED_TRACE(name);
        gz::Mesh m;
        ASSERT_NO_THROW(m = gz::io::loadMesh((dir / name).string(), kDefault));
        EXPECT_EQ(triangles(m), triangles(expectedCube()));
    }
    writeBytes(dir / "int_colors.off", "COFF\n3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n"
                                       "0 1 0 0 0 255 255\n3 0 1 2\n");
    writeBytes(dir / "float_colors.off", "COFF\n3 1 0\n0 0 0 1 0 0 1\n1 0 0 0 1.0 0 1\n"
                                         "0 1 0 0 0 1 1\n3 0 1 2\n");
    for (const char* name : {"int_colors.off", "float_colors.off"}) {
        SCOPED_TRACE(name);
        const gz::Mesh m = gz::io::loadMesh((dir / name).string(), kDefault);
        ASSERT_EQ(m.triangleCount(), 1u);
        for (size_t v = 0; v < m.vertexCount(); ++v) {
            const glm::vec4 want = m.x[v] == 1   ? glm::vec4(0, 1, 0, 1)
                                   : m.y[v] == 1 ? glm::vec4(0, 0, 1, 1)
                                                 : glm::vec4(1, 0, 0, 1);
            EXPECT_TRUE(near(color(m, v), want, 1e-6f))
                << str(position(m, v)) << " " << str(color(m, v));
        }
    }
}

TEST(MeshTransforms, ColladaNestedNodes) {
    // nested.dae: parent translate (10, 20, 30), child scale (1, 2, 3) then rotate 90 about z;
    // the corners and the normal are worked by hand in the file's comment.
    const gz::Mesh m = gz::io::loadMesh((kMeshes / "nested.dae").string(), kDefault);
    ASSERT_EQ(m.triangleCount(), 1u);
    std::vector<Tri> want = {{{{9, 20, 30}, {10, 20, 33}, {10, 22, 30}}}};
    EXPECT_EQ(triangles(m), want);
    for (size_t v = 0; v < m.vertexCount(); ++v) {
        const glm::vec3 n = glm::normalize(normal(m, v));
        EXPECT_TRUE(near(n, glm::vec3(0, 9, 8) / std::sqrt(145.f), 1e-5f)) << str(n);
    }
}

TEST(MeshTransforms, GltfNestedNodes) {
    // Parent translation (10, 20, 30); child rotation 90 degrees about z (quaternion
    // [0, 0, sqrt(1/2), sqrt(1/2)]) and scale (1, 2, 3): glTF's node matrix is T * R * S, so
    // world = T * R * S. By hand:
    //   (1,0,0) -S-> (1,0,0) -R-> (0,1,0)  -T-> (10,21,30)
    //   (0,1,0) -S-> (0,2,0) -R-> (-2,0,0) -T-> (8,20,30)
    //   (0,0,1) -S-> (0,0,3) -R-> (0,0,3)  -T-> (10,20,33)
    // Normals take the inverse transpose R * S^-1: (0.6,0,0.8) -> (0.6,0,0.8/3) -> (0,0.6,0.8/3),
    // a multiple of (0, 9, 4): normalized (0, 9, 4) / sqrt(97).
    TempDir dir;
    Gltf g;
    g.positions = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    g.normals = {0.6f, 0, 0.8f, 0.6f, 0, 0.8f, 0.6f, 0, 0.8f};
    g.indices = {0, 1, 2};
    g.nodes = R"([{"translation":[10,20,30],"children":[1]},)"
              R"({"rotation":[0,0,0.70710678,0.70710678],"scale":[1,2,3],"mesh":0}])";
    for (const char* name : {"nested.gltf", "nested.glb"}) {
        SCOPED_TRACE(name);
        writeGltf(dir / name, g);
        const gz::Mesh m = gz::io::loadMesh((dir / name).string(), kDefault);
        ASSERT_EQ(m.triangleCount(), 1u);
        const std::array<glm::vec3, 3> want = {{{10, 21, 30}, {8, 20, 30}, {10, 20, 33}}};
        for (const glm::vec3& w : want) {
            bool found = false;
            for (size_t v = 0; v < m.vertexCount(); ++v) found |= near(position(m, v), w, 1e-5f);
            EXPECT_TRUE(found) << "no vertex at " << str(w);
        }
        for (size_t v = 0; v < m.vertexCount(); ++v) {
            const glm::vec3 n = glm::normalize(normal(m, v));
            EXPECT_TRUE(near(n, glm::vec3(0, 9, 4) / std::sqrt(97.f), 1e-5f)) << str(n);
        }
    }
}

TEST(MeshNormals, TheFilesOwnAreKept) {
    // A triangle in z = 0 (face normal (0, 0, 1)) whose file gives the normal (0, 0.6, 0.8).
    TempDir dir;
    Gltf g;
    g.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    g.normals = {0, 0.6f, 0.8f, 0, 0.6f, 0.8f, 0, 0.6f, 0.8f};
    g.indices = {0, 1, 2};
    writeGltf(dir / "tilted.gltf", g);
    for (const fs::path& f : {kMeshes / "tilted.obj", kMeshes / "tilted.ply",
                              kMeshes / "tilted.stl", dir / "tilted.gltf"}) {
        SCOPED_TRACE(f.string());
        const gz::Mesh m = gz::io::loadMesh(f.string(), kDefault);
        ASSERT_EQ(m.triangleCount(), 1u);
        for (size_t v = 0; v < m.vertexCount(); ++v)
            EXPECT_TRUE(near(normal(m, v), {0, 0.6f, 0.8f}, 1e-6f)) << str(normal(m, v));
    }
}

TEST(MeshNormals, SmoothWhereMissingOctahedron) {
    // The octahedron's corners lie on the axes; each touches four faces whose normals
    // (+-1, +-1, +-1)/sqrt(3) sum to a multiple of the corner's direction: the smooth normal of
    // corner p is p itself (unit length already).
    TempDir dir;
    Gltf g;
    g.positions = {1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1};
    g.indices = {0, 2, 4, 1, 4, 2, 0, 4, 3, 1, 3, 4, 0, 5, 2, 1, 2, 5, 0, 3, 5, 1, 5, 3};
    writeGltf(dir / "octahedron.glb", g);
    for (const fs::path& f :
         {kMeshes / "octahedron.off", kMeshes / "octahedron.obj", dir / "octahedron.glb"}) {
        SCOPED_TRACE(f.string());
        const gz::Mesh m = gz::io::loadMesh(f.string(), kDefault);
        ASSERT_EQ(m.triangleCount(), 8u);
        for (size_t v = 0; v < m.vertexCount(); ++v)
            EXPECT_TRUE(near(normal(m, v), position(m, v), 1e-6f))
                << "corner " << str(position(m, v)) << " normal " << str(normal(m, v));
    }
}

TEST(MeshNormals, SmoothWhereMissingCube) {
    // Every cube corner touches the three faces meeting there, each contributing one or two
    // triangles whose normal is +-e_i with the sign of the corner's coordinate i. So the smooth
    // normal is unit length, every component is nonzero with the corner's sign, and it points
    // outward: dot(n, p - centroid) > 0 (the centroid is the origin).
    TempDir dir;
    for (const fs::path& f : cubeFiles(dir, false)) {
        SCOPED_TRACE(f.string());
        const gz::Mesh m = gz::io::loadMesh(f.string(), kDefault);
        ASSERT_GT(m.vertexCount(), 0u);
        for (size_t v = 0; v < m.vertexCount(); ++v) {
            const glm::vec3 p = position(m, v), n = normal(m, v);
            EXPECT_NEAR(glm::length(n), 1.f, 1e-5f) << str(p);
            EXPECT_GT(glm::dot(n, p), 0.f) << str(p) << " " << str(n);
            for (int c = 0; c < 3; ++c)
                EXPECT_GT(n[c] * p[c], 0.f) << "corner " << str(p) << " normal " << str(n);
        }
    }
}

TEST(MeshColors, PerVertexColorsFromTheFile) {
    // cube_colors.ply: 8-bit RGBA per corner; the loaded color is each value / 255.
    const std::map<std::array<float, 3>, std::array<int, 4>> want = {
        {{-1, -1, -1}, {255, 0, 0, 255}},   {{1, -1, -1}, {0, 255, 0, 255}},
        {{1, 1, -1}, {0, 0, 255, 255}},     {{-1, 1, -1}, {255, 255, 0, 255}},
        {{-1, -1, 1}, {51, 102, 153, 204}}, {{1, -1, 1}, {0, 0, 0, 255}},
        {{1, 1, 1}, {255, 255, 255, 255}},  {{-1, 1, 1}, {17, 34, 68, 136}}};
    const gz::Mesh m = gz::io::loadMesh((kMeshes / "cube_colors.ply").string(), kDefault);
    ASSERT_EQ(m.triangleCount(), 12u);
    for (size_t v = 0; v < m.vertexCount(); ++v) {
        const auto it = want.find({m.x[v], m.y[v], m.z[v]});
        ASSERT_NE(it, want.end()) << str(position(m, v));
        const glm::vec4 c =
            glm::vec4(it->second[0], it->second[1], it->second[2], it->second[3]) / 255.f;
        EXPECT_TRUE(near(color(m, v), c, 1e-6f))
            << str(position(m, v)) << ": " << str(color(m, v)) << " want " << str(c);
    }
}

TEST(MeshColors, TheMaterialsDiffuseColor) {
    // cube_materials.obj/.mtl: the x = 1 face is red_half (Kd 0.8 0.2 0.1, d 0.5), the rest blue
    // (Kd 0.1 0.3 0.9, d 1). Colors are per triangle's material, alpha from the opacity.
    const gz::Mesh m = gz::io::loadMesh((kMeshes / "cube_materials.obj").string(), kDefault);
    ASSERT_EQ(m.triangleCount(), 12u);
    int red = 0;
    for (size_t t = 0; t < m.triangleCount(); ++t) {
        bool onPlusX = true;
        for (int k = 0; k < 3; ++k) onPlusX &= m.x[m.indices[3 * t + k]] == 1.f;
        red += onPlusX;
        const glm::vec4 want =
            onPlusX ? glm::vec4(0.8f, 0.2f, 0.1f, 0.5f) : glm::vec4(0.1f, 0.3f, 0.9f, 1.f);
        for (int k = 0; k < 3; ++k) {
            const size_t v = m.indices[3 * t + k];
            EXPECT_TRUE(near(color(m, v), want, 1e-6f))
                << "triangle " << t << ": " << str(color(m, v)) << " want " << str(want);
        }
    }
    EXPECT_EQ(red, 2);
}

TEST(MeshColors, GltfMaterialBaseColor) {
    // glTF's diffuse color is the material's baseColorFactor, named or not.
    TempDir dir;
    Gltf g;
    g.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    g.indices = {0, 1, 2};
    g.material = 0;
    for (const char* materials :
         {R"([{"name":"paint","pbrMetallicRoughness":{"baseColorFactor":[0.2,0.4,0.6,0.8]}}])",
          R"([{"pbrMetallicRoughness":{"baseColorFactor":[0.2,0.4,0.6,0.8]}}])"}) {
        SCOPED_TRACE(materials);
        g.materials = materials;
        writeGltf(dir / "paint.gltf", g);
        const gz::Mesh m = gz::io::loadMesh((dir / "paint.gltf").string(), kDefault);
        for (size_t v = 0; v < m.vertexCount(); ++v)
            EXPECT_TRUE(near(color(m, v), {0.2f, 0.4f, 0.6f, 0.8f}, 1e-6f)) << str(color(m, v));
    }
}

TEST(MeshColors, TheDefaultColorOtherwise) {
    // No vertex colors, no material in the file: every vertex gets the caller's color, whatever
    // material the importer makes up.
    TempDir dir;
    for (const fs::path& f : cubeFiles(dir, true)) {
        SCOPED_TRACE(f.string());
        const gz::Mesh m = gz::io::loadMesh(f.string(), kDefault);
        for (size_t v = 0; v < m.vertexCount(); ++v)
            ASSERT_TRUE(near(color(m, v), kDefault, 0.f)) << str(color(m, v));
    }
}

// --- 3. the same model in several formats renders the same ---------------------------------------

struct Camera {
    glm::vec3 eye, center;
    float fovy, n, f;
};

constexpr int kW = 96, kH = 72;

// A perspective camera looking at the center of the mesh's bounding box from an oblique
// direction, its field of view fitted to the box's eight corners (so the box's projection, and
// the mesh's, fills most of the frame), near and far planes around them.
Camera fitCamera(const gz::Mesh& m) {
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    for (size_t v = 0; v < m.vertexCount(); ++v) {
        lo = glm::min(lo, position(m, v));
        hi = glm::max(hi, position(m, v));
    }
    Camera cam;
    cam.center = (lo + hi) * 0.5f;
    cam.eye = cam.center + glm::normalize(glm::vec3(1.f, 0.7f, 1.6f)) * 1.5f * glm::length(hi - lo);
    const glm::mat4 view = glm::lookAt(cam.eye, cam.center, glm::vec3(0, 1, 0));
    float tanX = 0, tanY = 0, nearest = INFINITY, farthest = 0;
    for (int k = 0; k < 8; ++k) {
        const glm::vec3 corner(k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z);
        const glm::vec4 q = view * glm::vec4(corner, 1);
        const float depth = -q.z; // > 0: the eye is outside the box's bounding sphere
        tanX = std::max(tanX, std::abs(q.x) / depth);
        tanY = std::max(tanY, std::abs(q.y) / depth);
        nearest = std::min(nearest, depth);
        farthest = std::max(farthest, depth);
    }
    const float t = 1.1f * std::max(tanY, tanX * kH / kW);
    cam.fovy = float(2 * std::atan(double(t)) * 180 / std::numbers::pi);
    cam.n = 0.9f * nearest;
    cam.f = 1.1f * farthest;
    return cam;
}

constexpr float kClearDepth = -1.5f; // behind the far plane (-1): never written by a fragment

struct Rendered {
    gz::Image image;
    std::vector<float> depth;
};

Rendered render(const gz::Mesh& m, const Camera& cam) {
    gztest::SceneSpec s;
    s.width = kW;
    s.height = kH;
    s.clearColor = {0, 0, 0, 0};
    s.clearDepth = kClearDepth;
    gztest::DrawSpec d;
    d.mesh = m;
    d.perspective = true;
    d.lighting = true;
    d.phong = true;
    d.lights = {{{-0.4f, -1.f, -0.6f}, {1.f, 0.9f, 0.8f}},
                {{1.f, 0.2f, -0.3f}, {0.3f, 0.4f, 0.6f}}};
    d.kA = 0.2f, d.kD = 0.6f, d.kS = 0.4f, d.s = 12.f;
    d.transforms = {gztest::lookAt(cam.eye, cam.center, {0, 1, 0}),
                    gztest::perspective(cam.fovy, float(kW) / kH, cam.n, cam.f)};
    s.draws.push_back(std::move(d));
    Rendered r;
    r.image = gztest::renderGz(s, gz::Options{}, &r.depth);
    return r;
}

struct Difference {
    int covered = 0;         // pixels the first image covers
    int coverageDiffers = 0; // pixels one image covers and the other does not
    float maxDepth = 0;      // largest depth difference where both cover
    int maxColor = 0;        // largest 8-bit channel difference where both cover
};

Difference differ(const Rendered& a, const Rendered& b) {
    Difference d;
    for (int p = 0; p < kW * kH; ++p) {
        const bool ca = a.depth[p] != kClearDepth, cb = b.depth[p] != kClearDepth;
        d.covered += ca;
        if (ca != cb) {
            ++d.coverageDiffers;
            continue;
        }
        if (!ca) continue;
        d.maxDepth = std::max(d.maxDepth, std::abs(a.depth[p] - b.depth[p]));
        for (int c = 0; c < 4; ++c)
            d.maxColor =
                std::max(d.maxColor, std::abs(int(gz::toUnorm8(a.image.data()[p * 4 + c])) -
                                              int(gz::toUnorm8(b.image.data()[p * 4 + c]))));
    }
    return d;
}

TEST(MeshRender, TheCubeRendersTheSameFromEveryFormat) {
    // The cube's files carry no normals (STL aside), so every format gets the same generated
    // smooth normals and the same default color: coverage, depth and color must agree (color
    // within 2/255). STL always has facet normals (its cube is flat shaded), so for STL only
    // coverage and depth are compared.
    TempDir dir;
    const std::vector<fs::path> files = cubeFiles(dir, false);
    const gz::Mesh first = gz::io::loadMesh(files[0].string(), kDefault);
    const Camera cam = fitCamera(first);
    const Rendered base = render(first, cam);
    for (size_t i = 1; i <= files.size(); ++i) {
        const fs::path f = i < files.size() ? files[i] : kMeshes / "cube.stl";
        SCOPED_TRACE(f.string());
        const Difference d = differ(base, render(gz::io::loadMesh(f.string(), kDefault), cam));
        EXPECT_GT(d.covered, kW * kH / 8);
        EXPECT_EQ(d.coverageDiffers, 0);
        EXPECT_LE(d.maxDepth, 1e-5f);
        if (f.extension() != ".stl") {
            EXPECT_LE(d.maxColor, 2);
        }
    }
}

TEST(MeshRender, RealModelsRenderTheSameFromEveryFormat) {
    // assimp-testmodels' Wuson is one model in OBJ, OFF, PLY and STL (same 3732 triangles, same
    // bounding box); its normals differ by format (OBJ: the file's smooth ones, PLY and STL: flat
    // ones, OFF: generated), so coverage and depth are compared, not color. The spider's two STL
    // files (ASCII and binary) have the same facet normals, so color is compared too.
    // The text formats hold 6 decimals, the binary ones the floats they were printed from, so
    // vertices differ by up to ~1e-6 relative: where a pixel center lies within that of an edge
    // the two may cover it differently; at most 0.5% of the covered pixels may.
    if (!fs::exists(kModels)) GTEST_SKIP() << "no " << kModels;
    const auto check = [](const std::vector<std::string>& names, bool colors) {
        const gz::Mesh first = gz::io::loadMesh((kModels / names[0]).string(), kDefault);
        const Camera cam = fitCamera(first);
        const Rendered base = render(first, cam);
        for (size_t i = 1; i < names.size(); ++i) {
            SCOPED_TRACE(names[0] + " vs " + names[i]);
            const gz::Mesh m = gz::io::loadMesh((kModels / names[i]).string(), kDefault);
            const Difference d = differ(base, render(m, cam));
            EXPECT_GT(d.covered, kW * kH / 20); // long, thin models: a fraction of the frame
            EXPECT_LE(d.coverageDiffers, d.covered / 200);
            EXPECT_LE(d.maxDepth, 1e-4f);
            if (colors) {
                EXPECT_LE(d.maxColor, 2);
            }
            std::printf("%-40s covered %d, coverage differs %d, depth %.2g, color %d\n",
                        (names[0] + " vs " + names[i]).c_str(), d.covered, d.coverageDiffers,
                        double(d.maxDepth), d.maxColor);
        }
    };
    check({"OBJ/WusonOBJ.obj", "OFF/Wuson.off", "PLY/Wuson.ply", "STL/Wuson.stl"}, false);
    check({"STL/Spider_binary.stl", "STL/Spider_ascii.stl"}, true);
}

// --- 4. broken and hostile files ----------------------------------------------------------------

// How loading a file in a child process ended.
struct Outcome {
    enum Kind { Loaded, GzError, OtherException, InvalidMesh, Crashed, TimedOut } kind;
    std::string detail; // the error message, the mesh's problem, or what killed the child
    double seconds = 0;
};

const char* kindName(Outcome::Kind k) {
    switch (k) {
    case Outcome::Loaded:
        return "loaded";
    case Outcome::GzError:
        return "gz::Error";
    case Outcome::OtherException:
        return "a non-gz exception";
    case Outcome::InvalidMesh:
        return "an invalid mesh";
    case Outcome::Crashed:
        return "a crash";
    case Outcome::TimedOut:
        return "a hang";
    }
    return "?";
}

constexpr double kTimeLimit = 10; // seconds per file: a tiny or broken file taking longer hangs
constexpr size_t kHeadroom = size_t(1) << 30; // address space a child may add: 1 GiB

// Loads `path` in a forked child whose address space may grow by at most kHeadroom (so an
// absurd allocation fails there, as std::bad_alloc, instead of succeeding by overcommit) and
// which is killed after kTimeLimit. Under AddressSanitizer (which reserves terabytes of shadow
// memory) the cap is left off.
Outcome loadIsolated(const std::string& path) {
    Outcome out{Outcome::Crashed, "", 0};
    int fds[2];
    if (pipe(fds) != 0) return {Outcome::Crashed, "pipe failed", 0};
    const auto start = std::chrono::steady_clock::now();
    const pid_t pid = fork();
    if (pid < 0) return {Outcome::Crashed, "fork failed", 0};
    if (pid == 0) {
        close(fds[0]);
#if !defined(__SANITIZE_ADDRESS__)
        long pages = 0;
        if (std::FILE* f = std::fopen("/proc/self/statm", "r")) {
            if (std::fscanf(f, "%ld", &pages) != 1) pages = 0;
            std::fclose(f);
        }
        const rlim_t cap = rlim_t(pages) * rlim_t(sysconf(_SC_PAGESIZE)) + kHeadroom;
        const rlimit lim{cap, cap};
        setrlimit(RLIMIT_AS, &lim);
#endif
        std::string msg;
        try {
            const gz::Mesh m = gz::io::loadMesh(path, kDefault);
            const std::string problem = meshProblem(m);
            msg = problem.empty() ? "L" + std::to_string(m.triangleCount()) + " triangles"
                                  : "I" + problem;
        } catch (const gz::Error& e) {
            msg = std::string("E") + e.what();
        } catch (const std::exception& e) {
            msg = std::string("X") + e.what();
        } catch (...) {
            msg = "Xan exception of unknown type";
        }
        for (size_t at = 0; at < msg.size();) {
            const ssize_t n = write(fds[1], msg.data() + at, msg.size() - at);
            if (n <= 0) break;
            at += size_t(n);
        }
        _exit(0);
    }
    close(fds[1]);
    std::string msg;
    bool timedOut = false;
    for (;;) {
        const double left =
            kTimeLimit -
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (left <= 0) {
            timedOut = true;
            break;
        }
        pollfd p{fds[0], POLLIN, 0};
        if (poll(&p, 1, int(left * 1000) + 1) <= 0) continue;
        char buf[4096];
        const ssize_t n = read(fds[0], buf, sizeof buf);
        if (n <= 0) break; // EOF: the child is done
        msg.append(buf, size_t(n));
    }
    close(fds[0]);
    if (timedOut) kill(pid, SIGKILL); // our own child, by its pid
    int status = 0;
    waitpid(pid, &status, 0);
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (timedOut) return {Outcome::TimedOut, "still running after the time limit", out.seconds};
    if (WIFSIGNALED(status) || msg.empty()) {
        out.detail = WIFSIGNALED(status) ? "killed by signal " + std::to_string(WTERMSIG(status))
                                         : "exited without a result";
        return out;
    }
    const std::map<char, Outcome::Kind> kinds = {{'L', Outcome::Loaded},
                                                 {'E', Outcome::GzError},
                                                 {'X', Outcome::OtherException},
                                                 {'I', Outcome::InvalidMesh}};
    out.kind = kinds.count(msg[0]) ? kinds.at(msg[0]) : Outcome::Crashed;
    out.detail = msg.substr(1);
    return out;
}

bool mentionsAllocationFailure(const std::string& s) {
    return s.find("bad_alloc") != std::string::npos ||
           s.find("bad_array_new_length") != std::string::npos ||
           s.find("bad alloc") != std::string::npos;
}

// A broken file: a gz::Error naming it, on one line, in time, with no attempt at an absurd
// allocation (which assimp would report as std::bad_alloc in its error string).
Outcome expectRejected(const fs::path& path) {
    SCOPED_TRACE(path.string());
    const Outcome o = loadIsolated(path.string());
    EXPECT_EQ(o.kind, Outcome::GzError) << "got " << kindName(o.kind) << ": " << o.detail;
    EXPECT_LT(o.seconds, kTimeLimit);
    if (o.kind != Outcome::GzError) return o;
    EXPECT_EQ(o.detail.rfind(path.string() + ":", 0), 0u) << o.detail;
    EXPECT_EQ(o.detail.find('\n'), std::string::npos) << o.detail;
    EXPECT_FALSE(mentionsAllocationFailure(o.detail)) << o.detail;
    return o;
}

// A file that may or may not be usable: a valid mesh or a gz::Error, in time, no crash.
Outcome expectValidOrRejected(const fs::path& path) {
    SCOPED_TRACE(path.string());
    const Outcome o = loadIsolated(path.string());
    EXPECT_TRUE(o.kind == Outcome::Loaded || o.kind == Outcome::GzError)
        << "got " << kindName(o.kind) << ": " << o.detail;
    EXPECT_LT(o.seconds, kTimeLimit);
    if (o.kind == Outcome::GzError) {
        EXPECT_EQ(o.detail.rfind(path.string() + ":", 0), 0u) << o.detail;
        EXPECT_EQ(o.detail.find('\n'), std::string::npos) << o.detail;
        EXPECT_FALSE(mentionsAllocationFailure(o.detail)) << o.detail;
    }
    return o;
}

// Which reader a path goes to: the seed's triangle format for .tris, .tri, .txt, no extension
// and extensions assimp has no importer for (in any case), assimp for the others.
TEST(MeshFormat, IsSeedFormat) {
    for (const char* seed : {"teapot.tris", "TEAPOT.TRIS", "a.Tri", "notes.txt", "mesh",
                             "dir.obj/mesh", "m.obj.tris", "m.notamesh", "/abs/x.TXT"})
        EXPECT_TRUE(gz::io::isSeedFormat(seed)) << seed;
    for (const char* other : {"m.obj", "M.OBJ", "m.ply", "m.stl", "m.off", "m.dae", "m.gltf",
                              "m.GLB", "m.tris.obj", "dir.tris/m.ply"})
        EXPECT_FALSE(gz::io::isSeedFormat(other)) << other;
}

TEST(MeshIsolation, SelfCheck) {
    // The harness tells the outcomes apart.
    TempDir dir;
    EXPECT_EQ(loadIsolated((kMeshes / "cube.obj").string()).kind, Outcome::Loaded);
    EXPECT_EQ(loadIsolated((dir / "missing.obj").string()).kind, Outcome::GzError);
}

// --- the import process ---------------------------------------------------------------------
// loadMesh runs assimp in gz_import; its side of that is tested against gz_import_misbehave, which
// does what the first word of the file says (tests/import_misbehave.cpp).

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The error loadMesh gives for `mode` from the stand-in importer (in this process: the point is
// that the caller survives), and how long it took.
std::string misbehaving(const TempDir& dir, const std::string& mode, gz::io::ImportOptions options,
                        double* seconds = nullptr) {
    const fs::path file = dir / (mode + ".obj");
    writeBytes(file, mode + "\n");
    options.importer = GZ_MISBEHAVE_PATH;
    const auto start = std::chrono::steady_clock::now();
    const std::string error = expectErrorNaming(
        file.string(), [&] { gz::io::loadMesh(file.string(), kDefault, options); });
    if (seconds) *seconds = secondsSince(start);
    return error;
}

TEST(MeshImportProcess, TheImporterIsFoundNextToTheProgram) {
    // In the build tree the programs, this test included, are in one folder.
    const std::string found = gz::io::importerPath();
    ASSERT_FALSE(found.empty());
    const fs::path self = fs::read_symlink("/proc/self/exe");
    EXPECT_EQ(fs::path(found), self.parent_path() / "gz_import");
}

// Sets an environment variable for the scope, then unsets it (also when an assertion fails).
class ScopedEnv {
  public:
    ScopedEnv(const char* name, const std::string& value) : name_(name) {
        setenv(name, value.c_str(), 1);
    }
    ~ScopedEnv() { unsetenv(name_); }
    ScopedEnv(const ScopedEnv&) = delete;
    ScopedEnv& operator=(const ScopedEnv&) = delete;

  private:
    const char* name_;
};

TEST(MeshImportProcess, AnImporterThatIsNotAProgramIsAnError) {
    TempDir dir;
    const fs::path cube = kMeshes / "cube.obj";
    gz::io::ImportOptions options;
    options.importer = (dir / "nowhere" / "gz_import").string();
    EXPECT_EQ(gz::io::importerPath(options), "");
    std::string e = expectErrorNaming(cube.string(),
                                      [&] { gz::io::loadMesh(cube.string(), kDefault, options); });
    EXPECT_NE(e.find("ImportOptions::importer " + options.importer + " is not a program"),
              std::string::npos)
        << e;
    // The environment's choice, when there is no explicit one, is not second-guessed either.
    writeBytes(dir / "not_executable", "#!/bin/sh\n");
    {
        ScopedEnv env("GZ_IMPORTER", (dir / "not_executable").string());
        EXPECT_EQ(gz::io::importerPath(), "");
        e = expectErrorNaming(cube.string(), [&] { gz::io::loadMesh(cube.string(), kDefault); });
        EXPECT_NE(e.find("GZ_IMPORTER " + (dir / "not_executable").string()), std::string::npos)
            << e;
    }
    {
        ScopedEnv env("GZ_IMPORTER", GZ_MISBEHAVE_PATH);
        EXPECT_EQ(gz::io::importerPath(), GZ_MISBEHAVE_PATH);
        const fs::path ok = dir / "env.obj";
        writeBytes(ok, "ok\n");
        EXPECT_EQ(gz::io::loadMesh(ok.string(), kDefault).vertexCount(), 3u); // the stand-in's
    }
    EXPECT_EQ(gz::io::loadMesh(cube.string(), kDefault).vertexCount(), 8u); // the real one again
    // A program that cannot be run (executable, but neither a binary nor a script).
    const fs::path junk = dir / "junk_program";
    writeBytes(junk, std::string("\x01\x02junk", 6));
    fs::permissions(junk, fs::perms::owner_all);
    options.importer = junk.string();
    e = expectErrorNaming(cube.string(),
                          [&] { gz::io::loadMesh(cube.string(), kDefault, options); });
    EXPECT_NE(e.find("cannot import: cannot run " + junk.string() + ": "), std::string::npos) << e;
    // A gz_import of another protocol version (it exits 2 on a request it does not take).
    e = misbehaving(dir, "usage", {});
    EXPECT_NE(e.find("does not take this request (a gz_import of another Gz version?)"),
              std::string::npos)
        << e;
}

TEST(MeshImportProcess, TheRequestArrivesExactly) {
    TempDir dir;
    gz::io::ImportOptions options;
    options.importer = GZ_MISBEHAVE_PATH;
    options.memoryBytes = uint64_t(300) << 20;
    options.seconds = 7.5;
    const fs::path file = dir / "limits.obj";
    writeBytes(file, "limits\n");
    // A color no short decimal holds: it must arrive bit for bit.
    const glm::vec4 color(std::nextafter(0.1f, 1.f), 1.f / 3.f, 0x1.fffffep-1f, 1e-30f);
    const gz::Mesh m = gz::io::loadMesh(file.string(), color, options);
    ASSERT_EQ(m.vertexCount(), 3u);
    EXPECT_EQ(m.x[1], 300.f);
    EXPECT_EQ(m.x[2], 7.5f);
    for (size_t v = 0; v < 3; ++v) {
        EXPECT_EQ(m.r[v], color.r);
        EXPECT_EQ(m.g[v], color.g);
        EXPECT_EQ(m.b[v], color.b);
        EXPECT_EQ(m.a[v], color.a);
    }
    // Without limits, loadMesh picks them from the file's size: 1 GiB + 64 bytes per byte,
    // 30 s + 1 s per MB.
    writeBytes(file, "limits\n" + std::string(1000000 - 7, ' '));
    options.memoryBytes = 0;
    options.seconds = 0;
    const gz::Mesh d = gz::io::loadMesh(file.string(), color, options);
    EXPECT_EQ(d.x[1], float(((uint64_t(1) << 30) + 64000000) >> 20));
    EXPECT_EQ(d.x[2], 31.f);
}

TEST(MeshImportProcess, NothingTheImporterPrintsCorruptsTheReply) {
    TempDir dir;
    const fs::path file = dir / "noise.obj";
    writeBytes(file, "noise\n");
    gz::io::ImportOptions options;
    options.importer = GZ_MISBEHAVE_PATH;
    EXPECT_EQ(gz::io::loadMesh(file.string(), kDefault, options).triangleCount(), 1u);
}

TEST(MeshImportProcess, CrashesAreErrors) {
    TempDir dir;
    EXPECT_NE(misbehaving(dir, "abort", {})
                  .find("cannot import: the importer crashed on this "
                        "file (SIGABRT)"),
              std::string::npos);
    EXPECT_NE(misbehaving(dir, "segv", {}).find("the importer crashed on this file (SIGSEGV)"),
              std::string::npos);
    EXPECT_NE(
        misbehaving(dir, "exit7", {}).find("the importer failed on this file (exit status 7)"),
        std::string::npos);
}

TEST(MeshImportProcess, HangsAreKilledAtTheDeadline) {
    TempDir dir;
    gz::io::ImportOptions options;
    options.seconds = 0.5;
    for (const char* mode : {"hang", "stall", "linger", "closed"}) {
        SCOPED_TRACE(mode);
        double seconds = 0;
        const std::string e = misbehaving(dir, mode, options, &seconds);
        EXPECT_NE(e.find("the importer took longer than 0.5 s (gz::io::ImportOptions::seconds)"),
                  std::string::npos)
            << e;
        EXPECT_GE(seconds, 0.5); // not before the deadline (the importer never ends itself)
    }
}

TEST(MeshImportProcess, MemoryIsLimited) {
    TempDir dir;
    gz::io::ImportOptions options;
    options.memoryBytes = uint64_t(256) << 20;
    options.seconds = 60;
    const std::string e = misbehaving(dir, "alloc", options);
    EXPECT_NE(e.find("the importer ran out of memory (limit 256 MB, "
                     "gz::io::ImportOptions::memoryBytes)"),
              std::string::npos)
        << e;
    // The real importer under a limit it cannot start in.
    options = {};
    options.memoryBytes = 1 << 20;
    const fs::path cube = kMeshes / "cube.obj";
    const std::string real = expectErrorNaming(
        cube.string(), [&] { gz::io::loadMesh(cube.string(), kDefault, options); });
    EXPECT_NE(real.find("ran out of memory (limit 1 MB"), std::string::npos) << real;
}

TEST(MeshImportProcess, MalformedRepliesAreErrors) {
    TempDir dir;
    const std::map<std::string, std::string> expected = {
        {"garbage", "the importer's reply is malformed (no reply header)"},
        {"short", "the importer's reply is cut short"},
        {"truncated", "the importer's reply is cut short"},
        {"extra", "the importer's reply is malformed (bytes after the mesh)"},
        {"badindex", "the importer's reply is malformed ("},
        {"nan", "the importer's reply is malformed (non-finite values)"},
        {"huge", "the importer's reply is malformed (counts beyond the importer's memory)"}};
    for (const auto& [mode, what] : expected) {
        SCOPED_TRACE(mode);
        const std::string e = misbehaving(dir, mode, {});
        EXPECT_NE(e.find(": cannot import: " + what), std::string::npos) << e;
    }
    // Its own errors arrive as it wrote them, on one line.
    const std::string e = misbehaving(dir, "error", {});
    EXPECT_EQ(e, (dir / "error.obj").string() + ": expected something else");
    // Non-finite normals become zero, as for a file's own (not an error).
    const fs::path file = dir / "nannormal.obj";
    writeBytes(file, "nannormal\n");
    gz::io::ImportOptions options;
    options.importer = GZ_MISBEHAVE_PATH;
    const gz::Mesh m = gz::io::loadMesh(file.string(), kDefault, options);
    EXPECT_EQ(normal(m, 0), glm::vec3(0.f));
    EXPECT_EQ(normal(m, 1), glm::vec3(0, 0, 1));
}

TEST(MeshImportProcess, AnAssimpCrashCostsTheCallerAnError) {
    // glb_segv_null: a GLB on which assimp's glTF 2 reader dereferences a null pointer (found by
    // fuzz_mesh). In this process, no fork around it: the caller gets an error and goes on.
    const fs::path seed =
        fs::path(GZ_TEST_DATA_DIR).parent_path() / "fuzz/corpus/mesh/glb_segv_null";
    TempDir dir;
    const std::string bytes = readBytes(seed);
    ASSERT_FALSE(bytes.empty()) << seed;
    const fs::path file = dir / "crash.glb";
    writeBytes(file, bytes.substr(1));
    const std::string e =
        expectErrorNaming(file.string(), [&] { gz::io::loadMesh(file.string(), kDefault); });
    // Plain builds see the signal; under AddressSanitizer its report ends the importer instead.
    EXPECT_TRUE(e.find("the importer crashed on this file (SIGSEGV)") != std::string::npos ||
                e.find("the importer failed on this file (exit status 1)") != std::string::npos)
        << e;
    EXPECT_EQ(gz::io::loadMesh((kMeshes / "cube.obj").string(), kDefault).vertexCount(), 8u);
}

TEST(MeshImportProcess, ThreadsImportAtOnce) {
    // Eight real imports alongside importers that crash, hang and reply garbage, all at once:
    // each call gets its own result.
    TempDir dir;
    const fs::path cube = kMeshes / "cube.obj";
    const gz::Mesh one = gz::io::loadMesh(cube.string(), kDefault);
    for (const char* mode : {"segv", "hang", "garbage"})
        writeBytes(dir / (std::string(mode) + ".obj"), mode);
    gz::io::ImportOptions bad;
    bad.importer = GZ_MISBEHAVE_PATH;
    bad.seconds = 1;
    std::vector<gz::Mesh> meshes(8);
    std::vector<std::string> errors(3);
    std::vector<std::thread> threads;
    for (gz::Mesh& m : meshes)
        threads.emplace_back([&] { m = gz::io::loadMesh(cube.string(), kDefault); });
    int k = 0;
    for (const char* mode : {"segv", "hang", "garbage"}) {
        threads.emplace_back([&, mode, k] {
            const fs::path file = dir / (std::string(mode) + ".obj");
            try {
                gz::io::loadMesh(file.string(), kDefault, bad);
            } catch (const gz::Error& e) {
                errors[size_t(k)] = e.what();
            }
        });
        ++k;
    }
    for (std::thread& t : threads) t.join();
    for (const gz::Mesh& m : meshes) {
        EXPECT_EQ(m.x, one.x);
        EXPECT_EQ(m.indices, one.indices);
    }
    EXPECT_NE(errors[0].find("crashed on this file (SIGSEGV)"), std::string::npos) << errors[0];
    EXPECT_NE(errors[1].find("took longer than 1 s"), std::string::npos) << errors[1];
    EXPECT_NE(errors[2].find("malformed (no reply header)"), std::string::npos) << errors[2];
}

TEST(MeshImportProcess, NoChildOrDescriptorIsLeftBehind) {
    TempDir dir;
    const auto openDescriptors = [] {
        return std::distance(fs::directory_iterator("/proc/self/fd"), fs::directory_iterator());
    };
    // A descriptor of the caller's without close-on-exec must not reach the importer.
    const int inherited = ::open("/dev/null", O_RDONLY);
    ASSERT_GE(inherited, 0);
    ASSERT_EQ(::dup2(inherited, 200), 200);
    ::close(inherited);
    const auto before = openDescriptors();
    gz::io::ImportOptions options;
    options.seconds = 0.3;
    for (const char* mode : {"abort", "segv", "exit7", "hang", "closed", "linger", "garbage",
                             "huge", "extra", "error"})
        misbehaving(dir, mode, options);
    const fs::path probe = dir / "fd200.obj";
    writeBytes(probe, "fd200\n");
    options.importer = GZ_MISBEHAVE_PATH;
    EXPECT_EQ(gz::io::loadMesh(probe.string(), kDefault, options).x[1], 0.f)
        << "the importer inherited descriptor 200";
    EXPECT_EQ(openDescriptors(), before);
    errno = 0;
    EXPECT_EQ(::waitpid(-1, nullptr, WNOHANG), -1) << "a child is left behind";
    EXPECT_EQ(errno, ECHILD);
    ::close(200);
}

TEST(MeshImportProcess, OnlyRegularFilesAreRead) {
    // A FIFO would block the open for ever; a directory is no mesh either.
    TempDir dir;
    const fs::path fifo = dir / "pipe.obj";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    fs::create_directory(dir / "folder.ply");
    for (const fs::path& p : {fifo, dir / "folder.ply", dir / "pipe.tris"}) {
        if (p.extension() == ".tris") {
            ASSERT_EQ(::mkfifo(p.c_str(), 0600), 0);
        }
        const std::string e =
            expectErrorNaming(p.string(), [&] { gz::io::loadMesh(p.string(), kDefault); });
        EXPECT_EQ(e, p.string() + ": cannot read: not a regular file");
    }
}

const std::string kTriangleObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

TEST(MeshHostile, OutOfRangeIndices) {
    TempDir dir;
    const std::map<std::string, std::string> files = {
        {"index99.obj", kTriangleObj + "f 1 2 99\n"},
        {"index0.obj", kTriangleObj + "f 0 1 2\n"}, // OBJ counts from 1
        {"negative.obj", kTriangleObj + "f 1 2 -99\n"},
        {"huge_index.obj", kTriangleObj + "f 1 2 4000000000\n"},
        {"index9.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                       "property float y\nproperty float z\nelement face 1\n"
                       "property list uchar int vertex_indices\nend_header\n"
                       "0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n"},
        {"negative.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                         "property float y\nproperty float z\nelement face 1\n"
                         "property list uchar int vertex_indices\nend_header\n"
                         "0 0 0\n1 0 0\n0 1 0\n3 0 1 -1\n"},
        {"index9.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n"},
    };
    for (const auto& [name, text] : files) {
        writeBytes(dir / name, text);
        expectRejected(dir / name);
    }
    // A binary PLY whose face refers to vertex 1000 of 3.
    std::string ply = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
                      "property float y\nproperty float z\nelement face 1\n"
                      "property list uchar int vertex_indices\nend_header\n";
    for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) put(ply, v);
    put(ply, uint8_t(3));
    for (int32_t i : {0, 1, 1000}) put(ply, i);
    writeBytes(dir / "index1000_binary.ply", ply);
    expectRejected(dir / "index1000_binary.ply");
    // Collada: <p> refers to position 99 of 3.
    std::string dae = readBytes(kMeshes / "nested.dae");
    dae.replace(dae.find("<p>0 0  1 0  2 0</p>"), 20, "<p>0 0  1 0 99 0</p>");
    writeBytes(dir / "index99.dae", dae);
    expectRejected(dir / "index99.dae");
    // glTF: an index past the 3 positions.
    Gltf g;
    g.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    g.indices = {0, 1, 99};
    for (const char* name : {"index99.gltf", "index99.glb"}) {
        writeGltf(dir / name, g);
        expectRejected(dir / name);
    }
}

TEST(MeshHostile, NonFiniteValues) {
    TempDir dir;
    const std::map<std::string, std::string> files = {
        {"inf.obj", "v inf 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"},
        {"nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"},
        {"minus_inf.obj", "v 0 0 0\nv 1 -inf 0\nv 0 1 0\nf 1 2 3\n"},
        {"overflow.obj", "v 1e39 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"}, // beyond float: inf
        {"nan_color.obj", "v 0 0 0 nan 0 0\nv 1 0 0 1 0 0\nv 0 1 0 1 0 0\nf 1 2 3\n"},
        {"nan.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                    "property float y\nproperty float z\nelement face 1\n"
                    "property list uchar int vertex_indices\nend_header\n"
                    "nan 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"},
        {"inf.off", "OFF\n3 1 0\ninf 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"},
        {"inf.stl", "solid t\nfacet normal 0 0 1\nouter loop\nvertex inf 0 0\nvertex 1 0 0\n"
                    "vertex 0 1 0\nendloop\nendfacet\nendsolid t\n"},
    };
    for (const auto& [name, text] : files) {
        writeBytes(dir / name, text);
        expectRejected(dir / name);
    }
    // Binary floats: a binary STL and a glTF with an infinite / NaN coordinate.
    std::string stl(80, ' ');
    put(stl, uint32_t(1));
    for (float v : {0.f, 0.f, 1.f, INFINITY, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) put(stl, v);
    put(stl, uint16_t(0));
    writeBytes(dir / "inf_binary.stl", stl);
    expectRejected(dir / "inf_binary.stl");
    Gltf g;
    g.positions = {NAN, 0, 0, 1, 0, 0, 0, 1, 0};
    g.indices = {0, 1, 2};
    writeGltf(dir / "nan.glb", g);
    expectRejected(dir / "nan.glb");
    // A non-finite node transform makes every position non-finite.
    g.positions[0] = 0;
    g.nodes = R"([{"scale":[1e39,1,1],"mesh":0}])";
    writeGltf(dir / "inf_scale.gltf", g);
    expectRejected(dir / "inf_scale.gltf");
}

TEST(MeshHostile, NonFiniteFileNormalsBecomeZero) {
    // The header's contract: degenerate normals become zero (ambient only); the mesh loads.
    TempDir dir;
    writeBytes(dir / "nan_normal.obj", kTriangleObj + "vn nan 0 0\nf 1//1 2//1 3//1\n");
    const gz::Mesh m = gz::io::loadMesh((dir / "nan_normal.obj").string(), kDefault);
    EXPECT_EQ(meshProblem(m), "");
    for (size_t v = 0; v < m.vertexCount(); ++v) EXPECT_EQ(normal(m, v), glm::vec3(0));
}

TEST(MeshHostile, EmptyFiles) {
    TempDir dir;
    for (const char* ext : {"obj", "ply", "stl", "off", "dae", "gltf", "glb"}) {
        const fs::path p = dir / (std::string("empty.") + ext);
        writeBytes(p, "");
        expectRejected(p);
    }
}

TEST(MeshHostile, TruncatedBinaryFiles) {
    TempDir dir;
    // A binary PLY cube cut in the middle of its faces.
    std::string ply = "ply\nformat binary_little_endian 1.0\nelement vertex 8\nproperty float x\n"
                      "property float y\nproperty float z\nelement face 12\n"
                      "property list uchar int vertex_indices\nend_header\n";
    for (const glm::vec3& p : kCubeCorners) put(ply, p.x), put(ply, p.y), put(ply, p.z);
    for (const auto& f : kCubeFaces) {
        put(ply, uint8_t(3));
        for (uint32_t i : f) put(ply, int32_t(i));
    }
    const size_t whole = ply.size();
    writeBytes(dir / "whole.ply", ply);
    EXPECT_EQ(loadIsolated((dir / "whole.ply").string()).kind, Outcome::Loaded); // the control
    writeBytes(dir / "truncated_faces.ply", ply.substr(0, whole - 6 * 13 - 5));
    expectRejected(dir / "truncated_faces.ply");
    writeBytes(dir / "truncated_vertices.ply", ply.substr(0, ply.find("end_header\n") + 11 + 40));
    expectRejected(dir / "truncated_vertices.ply");
    // A binary STL cube (12 facets) holding only 5 and a half.
    std::string stl(80, 'x');
    put(stl, uint32_t(12));
    for (const auto& f : kCubeFaces) {
        for (int c = 0; c < 3; ++c) put(stl, 0.f);
        for (uint32_t i : f) {
            put(stl, kCubeCorners[i].x);
            put(stl, kCubeCorners[i].y);
            put(stl, kCubeCorners[i].z);
        }
        put(stl, uint16_t(0));
    }
    writeBytes(dir / "whole.stl", stl);
    EXPECT_EQ(loadIsolated((dir / "whole.stl").string()).kind, Outcome::Loaded); // the control
    writeBytes(dir / "truncated.stl", stl.substr(0, 84 + 5 * 50 + 25));
    expectRejected(dir / "truncated.stl");
    // A .glb whose BIN chunk is cut short.
    writeGltf(dir / "cube.glb", gltfCube());
    const std::string glb = readBytes(dir / "cube.glb");
    writeBytes(dir / "truncated.glb", glb.substr(0, glb.size() - 40));
    expectRejected(dir / "truncated.glb");
}

TEST(MeshHostile, TruncatedHeadersAndText) {
    // Files cut short before their data: a PLY header without end_header (which assimp 5.2 reads
    // forever), an OFF with counts and no vertices, half a glTF's JSON, half a Collada document.
    TempDir dir;
    const std::string ply = readBytes(kMeshes / "cube.ply");
    writeBytes(dir / "no_end_header.ply", ply.substr(0, ply.find("end_header")));
    writeBytes(dir / "half_end_header.ply", ply.substr(0, ply.find("end_header") + 5));
    writeBytes(dir / "binary_no_end_header.ply",
               "ply\nformat binary_little_endian 1.0\nelement vertex 8\nproperty float x\n");
    writeBytes(dir / "only_ply.ply", "ply\n");
    writeBytes(dir / "counts_only.off", "OFF\n8 12 0\n");
    writeGltf(dir / "cube.gltf", gltfCube());
    const std::string gltf = readBytes(dir / "cube.gltf");
    fs::remove(dir / "cube.gltf");
    writeBytes(dir / "half.gltf", gltf.substr(0, gltf.size() / 2));
    const std::string dae = readBytes(kMeshes / "cube.dae");
    writeBytes(dir / "half.dae", dae.substr(0, dae.size() / 2));
    for (const auto& e : fs::directory_iterator(dir.path())) expectRejected(e.path());
}

TEST(MeshHostile, PlyAsAssimpDetectsIt) {
    // assimp takes any file whose first three bytes are "ply" (any case) as PLY, under any
    // extension, and reads a header without end_header, or with a count it cannot parse,
    // forever (found by fuzz_mesh): each must be a quick gz::Error.
    TempDir dir;
    writeBytes(dir / "suffixed_magic.ply", "plyi\nformat ascii 1.0\nelement vertex 3\n");
    writeBytes(dir / "upper_case.ply", "PLY\nformat ascii 1.0\n");
    writeBytes(dir / "bad_count.ply",
               "ply\nformat ascii 1.0\nelement vertex x3\nproperty float x\nend_header\n1\n");
    writeBytes(dir / "ply_inside.gltf", "ply\nformat ascii 1.0\n");
    for (const auto& e : fs::directory_iterator(dir.path())) expectRejected(e.path());
}

// PLY faces, written by the tests below: the square z = 0, 0 <= x, y <= 1, as 4 vertices.
const std::string kPlyVertices =
    "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n";
const std::string kPlyVertexLines = "0 0 0\n1 0 0\n0 1 0\n1 1 0\n";
const std::string kPlyFaces = "element face 2\nproperty list uchar int vertex_indices\n";

// An ASCII PLY of the square's vertices, then `elements` (declarations) and `body` (their lines).
std::string asciiPly(const std::string& elements, const std::string& body) {
    return "ply\nformat ascii 1.0\n" + kPlyVertices + elements + "end_header\n" + kPlyVertexLines +
           body;
}

// A binary PLY of the square's vertices and `faces`, each a list of count type `countType`
// (uchar or int) and int indices.
std::string binaryPly(bool bigEndian, const std::string& countType,
                      const std::vector<std::vector<int32_t>>& faces) {
    std::string ply = std::string("ply\nformat binary_") + (bigEndian ? "big" : "little") +
                      "_endian 1.0\n" + kPlyVertices + "element face " +
                      std::to_string(faces.size()) + "\nproperty list " + countType +
                      " int vertex_indices\nend_header\n";
    const auto add = [&](auto value) {
        char b[sizeof value];
        std::memcpy(b, &value, sizeof value);
        if (bigEndian) std::reverse(b, b + sizeof value);
        ply.append(b, sizeof value);
    };
    for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f, 1.f, 1.f, 0.f}) add(v);
    for (const std::vector<int32_t>& face : faces) {
        if (countType == "int") {
            add(int32_t(face.size()));
        } else {
            add(uint8_t(face.size()));
        }
        for (int32_t i : face) add(i);
    }
    return ply;
}

TEST(MeshHostile, PlyFacesOfNoVertices) {
    // A PLY face of 0 vertex indices made assimp 5.2 fail an assertion in its triangulation,
    // which aborted the whole process (found by fuzz_mesh: ply_abort_zero_vertex_face). Each
    // of these did; now each is a quick gz::Error naming the face.
    TempDir dir;
    const std::map<std::string, std::pair<std::string, std::string>> files = {
        {"zero.ply", {asciiPly(kPlyFaces, "3 0 1 2\n0\n"), "in face 1"}},
        // assimp reads a count that is not a number as 0.
        {"not_a_number.ply", {asciiPly(kPlyFaces, "x 0 1 2\n3 1 3 2\n"), "in face 0"}},
        // A property before the indices.
        {"after_flags.ply",
         {asciiPly("element face 2\nproperty uchar flags\n"
                   "property list uchar int vertex_indices\n",
                   "7 3 0 1 2\n7 0\n"),
          "in face 1"}},
        // A file that ends before its faces (padded to pass the size check): assimp reads its
        // last line, "0 1 0", again for each face.
        {"ends_early.ply",
         {"ply\nformat ascii 1.0\n" + kPlyVertices + kPlyFaces + "end_header\n0 0 0\n1 0 0\n" +
              "1 1 0\n0 1 0" + std::string(30, ' ') + "\n",
          "in face 0"}},
        // Binary lists of count 0, both byte orders, 1- and 4-byte counts.
        {"zero_le.ply", {binaryPly(false, "uchar", {{0, 1, 2}, {}}), "in face 1"}},
        {"zero_be.ply", {binaryPly(true, "int", {{0, 1, 2}, {}}), "in face 1"}},
        {"zero_be_uchar.ply", {binaryPly(true, "uchar", {{}, {1, 3, 2}}), "in face 0"}},
    };
    for (const auto& [name, file] : files) {
        writeBytes(dir / name, file.first);
        const Outcome o = expectRejected(dir / name);
        EXPECT_NE(
            o.detail.find("expected faces of 1 or more vertices, found one of 0 " + file.second),
            std::string::npos)
            << o.detail;
    }
}

TEST(MeshHostile, PlyLaterFaceElementWithMoreFaces) {
    // assimp 5.2 makes room for the faces of the first "face" element; a later one overwrites
    // them from the first on, and one with more faces wrote past that array (glibc then aborted
    // on the corrupted heap).
    TempDir dir;
    writeBytes(dir / "longer.ply",
               asciiPly("element face 1\nproperty list uchar int vertex_indices\n" + kPlyFaces,
                        "3 0 1 2\n3 0 1 2\n3 1 3 2\n"));
    const Outcome o = expectRejected(dir / "longer.ply");
    EXPECT_NE(o.detail.find("expected no more faces in a later 'face' element than the first "
                            "one's 1, found 2"),
              std::string::npos)
        << o.detail;
}

TEST(MeshHostile, PlyPropertyLinesAwayFromTheirElement) {
    // A line that is no PLY header line, then a property line, then more faces: assimp 5.2's
    // reading of that header ended in faces of no vertex indices (an abort; found by the fuzzer).
    // Lines of unknown kinds elsewhere stay allowed (assimp-testmodels' Wuson.ply has one; the
    // real-model tests load it).
    TempDir dir;
    writeBytes(dir / "junk.ply",
               asciiPly(kPlyFaces + "end_heaty float y\nproperty float z\n" + kPlyFaces,
                        "3 0 1 2\n3 1 3 2\n3 0 1 2\n3 1 3 2\n"));
    const Outcome o = expectRejected(dir / "junk.ply");
    EXPECT_NE(o.detail.find("junk.ply:10: expected property lines right after their element line "
                            "or its properties and comments, found one after 'end_heaty float y'"),
              std::string::npos)
        << o.detail;
}

TEST(MeshHostile, PlyHeadersTheChecksCannotFollow) {
    // Where the walk of PLY bodies cannot follow assimp's reading, assimp's reading ended in
    // faces of no indices (an abort) for file after file the fuzzer made: unknown types, header
    // bytes that end lines for assimp only, formats not on the second line. Those are errors.
    TempDir dir;
    const std::map<std::string, std::pair<std::string, std::string>> files = {
        {"type.ply",
         {asciiPly("element face 2\nproperty list uchar fnant vertex_indices\n", "3 0 1 2\n"),
          "type.ply:8: expected a PLY header line whose faces can be checked before import"}},
        {"nul.ply",
         {asciiPly(std::string("comment a\0b\n", 12) + kPlyFaces, "3 0 1 2\n3 1 3 2\n"),
          "nul.ply: expected a PLY header of text lines, found byte 0 in it"}},
        {"format.ply",
         {"ply\ncomment first\nformat ascii 1.0\n" + kPlyVertices + kPlyFaces + "end_header\n" +
              kPlyVertexLines + "3 0 1 2\n3 1 3 2\n",
          "format.ply: expected a PLY file whose faces can be checked before import, found no "
          "known format"}},
    };
    for (const auto& [name, file] : files) {
        writeBytes(dir / name, file.first);
        const Outcome o = expectRejected(dir / name);
        EXPECT_NE(o.detail.find(file.second), std::string::npos) << name << ": " << o.detail;
    }
}

TEST(MeshHostile, ColladaIndicesAndGlbLengths) {
    // Found by the fuzzer: a Collada index list with a stray quote, and a GLB header whose
    // length is junk, each made assimp 5.2 allocate gigabytes (then fail, after seconds).
    TempDir dir;
    const auto dae = [](const std::string& indices) {
        return "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
               "<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" "
               "version=\"1.4.1\"><library_geometries><geometry id=\"g\"><mesh>"
               "<source id=\"p\"><float_array id=\"pa\" count=\"9\">0 0 0 1 0 0 0 1 0"
               "</float_array><technique_common><accessor source=\"#pa\" count=\"3\" "
               "stride=\"3\"><param name=\"X\" type=\"float\"/><param name=\"Y\" "
               "type=\"float\"/><param name=\"Z\" type=\"float\"/></accessor>"
               "</technique_common></source><vertices id=\"v\"><input semantic=\"POSITION\" "
               "source=\"#p\"/></vertices><triangles count=\"1\"><input semantic=\"VERTEX\" "
               "source=\"#v\" offset=\"0\"/><p>" +
               indices +
               "</p></triangles></mesh></geometry></library_geometries>"
               "<library_visual_scenes><visual_scene id=\"s\"><node><instance_geometry "
               "url=\"#g\"/></node></visual_scene></library_visual_scenes>"
               "<scene><instance_visual_scene url=\"#s\"/></scene></COLLADA>\n";
    };
    writeBytes(dir / "good.dae", dae("0 1 2"));
    EXPECT_EQ(gz::io::loadMesh((dir / "good.dae").string(), kDefault).triangleCount(), 1u);
    writeBytes(dir / "quote.dae", dae("0 1\"2"));
    Outcome o = expectRejected(dir / "quote.dae");
    EXPECT_NE(o.detail.find("expected unsigned integers in <p>, found '\"'"), std::string::npos)
        << o.detail;

    std::string glb = "glTF";
    for (const uint32_t v : {2u, 0x72726574u, 12u, 0x4e4f534au}) // version, length, chunk
        for (int k = 0; k < 4; ++k) glb += char((v >> (8 * k)) & 0xff);
    glb += "{\"asset\":{\"version\":\"2.0\"}}";
    writeBytes(dir / "length.glb", glb);
    o = expectRejected(dir / "length.glb");
    EXPECT_NE(o.detail.find("expected a GLB length the file can hold, found 1920099700 bytes"),
              std::string::npos)
        << o.detail;
}

TEST(MeshHostile, OffCountsAsAssimpReadsThem) {
    // assimp 5.2 reads an OFF count as the digits it starts with, wrapping past 2^32: a count
    // with junk after it, or one of 28 digits, made it allocate gigabytes (found by the fuzzer).
    TempDir dir;
    const std::map<std::string, std::pair<std::string, std::string>> files = {
        {"junk.off",
         {"OFF\n429496729517 2.5junk 0\n0 0 0\n", "expected counts the file can hold, found "
                                                  "429496729517 vertices"}},
        {"long.off",
         {"OFF\n3 5555555555555555555555555556 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
          "expected a count of faces the file can hold, found '5555555555555555555555555556'"}},
    };
    for (const auto& [name, file] : files) {
        writeBytes(dir / name, file.first);
        const Outcome o = expectRejected(dir / name);
        EXPECT_NE(o.detail.find(file.second), std::string::npos) << name << ": " << o.detail;
    }
}

TEST(MeshHostile, PlyFacesWithTextureCoordinatesOnly) {
    // A "face" element with a texcoord list and no vertex indices: assimp 5.2 read the indices
    // of faces with 6 to 8 texture coordinates through a null pointer (SEGV), and rejected the
    // others in its validation.
    TempDir dir;
    for (const int coords : {2, 6, 8}) {
        std::string face = std::to_string(coords);
        for (int k = 0; k < coords; ++k) face += " 0.5";
        writeBytes(dir / "texcoords.ply",
                   asciiPly("element face 1\nproperty list uchar float texcoord\n", face + "\n"));
        const Outcome o = expectRejected(dir / "texcoords.ply");
        EXPECT_NE(o.detail.find("expected vertex indices (vertex_indices) in the PLY 'face' "
                                "element, found texture coordinates only"),
                  std::string::npos)
            << coords << ": " << o.detail;
    }
}

TEST(MeshHostile, PlyFacesAssimpTakesStillLoad) {
    // The checks above reject only what assimp cannot take: triangles and quads (ASCII and both
    // binary byte orders), faces of 1 or 2 vertices (points and lines, dropped), empty lists
    // that are not the vertex indices, and a face of 0 vertices that a later "face" element
    // overwrites all load.
    TempDir dir;
    const std::map<std::string, std::pair<std::string, std::string>> files = {
        {"square.ply", {asciiPly(kPlyFaces, "3 0 1 2\n3 1 3 2\n"), "2 triangles"}},
        {"square_le.ply", {binaryPly(false, "uchar", {{0, 1, 2}, {1, 3, 2}}), "2 triangles"}},
        {"square_be.ply", {binaryPly(true, "int", {{0, 1, 2}, {1, 3, 2}}), "2 triangles"}},
        {"quad.ply",
         {asciiPly("element face 1\nproperty list uchar int vertex_indices\n", "4 0 1 3 2\n"),
          "2 triangles"}},
        {"point_and_line.ply",
         {asciiPly("element face 3\nproperty list uchar int vertex_indices\n",
                   "3 0 1 2\n1 3\n2 1 3\n"),
          "1 triangles"}},
        {"empty_texcoords.ply",
         {asciiPly(kPlyFaces + "property list uchar float texcoord\n", "3 0 1 2 0\n3 1 3 2 0\n"),
          "2 triangles"}},
        {"empty_other_list.ply",
         {asciiPly("element face 2\nproperty list uchar int flags\n"
                   "property list uchar int vertex_indices\n",
                   "0 3 0 1 2\n0 3 1 3 2\n"),
          "2 triangles"}},
        {"overwritten.ply",
         {asciiPly(kPlyFaces + "element face 1\nproperty list uchar int vertex_indices\n",
                   "0\n3 1 3 2\n3 0 1 2\n"),
          "2 triangles"}},
    };
    for (const auto& [name, file] : files) {
        SCOPED_TRACE(name);
        writeBytes(dir / name, file.first);
        const Outcome o = loadIsolated((dir / name).string());
        EXPECT_EQ(o.kind, Outcome::Loaded) << kindName(o.kind) << ": " << o.detail;
        EXPECT_EQ(o.detail, file.second);
    }
}

TEST(MeshHostile, AbsurdCounts) {
    // Headers claiming billions of elements over a body of a few bytes: rejected without trying
    // to allocate for the claim.
    TempDir dir;
    const std::string plyTail = "property float x\nproperty float y\nproperty float z\n"
                                "element face 1\nproperty list uchar int vertex_indices\n"
                                "end_header\n";
    writeBytes(dir / "vertices_4e9.ply", "ply\nformat ascii 1.0\nelement vertex 4000000000\n" +
                                             plyTail + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    std::string body;
    for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) put(body, v);
    put(body, uint8_t(3));
    for (int32_t i : {0, 1, 2}) put(body, i);
    writeBytes(dir / "vertices_4e9_binary.ply",
               "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\n" + plyTail +
                   body);
    writeBytes(dir / "faces_4e9_binary.ply",
               "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
               "property float y\nproperty float z\nelement face 4000000000\n"
               "property list uchar int vertex_indices\nend_header\n" +
                   body);
    writeBytes(dir / "vertices_4e9.off", "OFF\n4000000000 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    writeBytes(dir / "faces_4e9.off", "OFF\n3 4000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    writeBytes(dir / "polygon_1e9.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n1000000000 0 1 2\n");
    for (uint32_t count : {uint32_t(1) << 31, uint32_t(0xFFFFFFFF), uint32_t(85899346)}) {
        // 2^31 * 50 and 85899346 * 50 wrap to small numbers in 32-bit arithmetic.
        std::string stl(80, 'x');
        put(stl, count);
        for (float v : {0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) put(stl, v);
        put(stl, uint16_t(0));
        const fs::path p = dir / ("count_" + std::to_string(count) + ".stl");
        writeBytes(p, stl);
    }
    Gltf g;
    g.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    g.indices = {0, 1, 2};
    g.positionCount = "4000000000";
    writeGltf(dir / "positions_4e9.gltf", g);
    g.positionCount.clear();
    g.indexCount = "3000000000";
    writeGltf(dir / "indices_3e9.glb", g);
    std::string dae = readBytes(kMeshes / "nested.dae");
    dae.replace(dae.find("count=\"9\""), 9, "count=\"4000000000\"");
    dae.replace(dae.find("count=\"3\" stride"), 9, "count=\"1500000000\"");
    writeBytes(dir / "positions_4e9.dae", dae);
    for (const auto& e : fs::directory_iterator(dir.path())) expectRejected(e.path());
}

TEST(MeshHostile, BinaryJunk) {
    TempDir dir;
    std::mt19937 rng(6372);
    for (const char* ext : {"obj", "ply", "stl", "off", "dae", "gltf", "glb"}) {
        std::string junk(4096, '\0');
        for (char& c : junk) c = char(rng());
        const fs::path p = dir / (std::string("junk.") + ext);
        writeBytes(p, junk);
        expectRejected(p);
        // The same junk behind a valid signature. (An OBJ of vertices only is a point cloud,
        // and "v 0 0 0" then junk one of a point: the object line asks for faces.)
        const std::map<std::string, std::string> magic = {
            {"obj", "o junk\nv 0 0 0\n"},
            {"ply", "ply\nformat binary_little_endian 1.0\n"},
            {"stl", "solid junk\n"},
            {"off", "OFF\n"},
            {"dae", "<?xml version=\"1.0\"?><COLLADA version=\"1.4.1\">"},
            {"gltf", "{\"asset\":{\"version\":\"2.0\"},"},
            {"glb", std::string("glTF\x02\0\0\0", 8)}};
        const fs::path q = dir / (std::string("signed_junk.") + ext);
        writeBytes(q, magic.at(ext) + junk);
        expectRejected(q);
    }
}

// Every file of assimp-testmodels' broken models: the "invalid" folder, OFF/invalid.off, and the
// glTF 2 sets built to be wrong (indices out of range, infinite values, missing buffers, node
// cycles, schema errors, no root node, inconsistent arrays, wrong types, bad normals).
std::vector<fs::path> brokenModels() {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(kModels / "invalid"))
        if (e.is_regular_file()) files.push_back(e.path());
    files.push_back(kModels / "OFF/invalid.off");
    for (const char* d :
         {"IndexOutOfRange", "BoxWithInfinites-glTF-Binary", "BoxBadNormals-glTF-Binary",
          "MissingBin", "RecursiveNodes", "SchemaFailures", "TestNoRootNode",
          "IncorrectVertexArrays", "wrongTypes"}) {
        const fs::path dir = kModels / "glTF2" / d;
        if (!fs::exists(dir)) continue;
        for (const auto& e : fs::directory_iterator(dir))
            if (e.path().extension() == ".gltf" || e.path().extension() == ".glb")
                files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    return files;
}

TEST(MeshHostile, AssimpInvalidModels) {
    if (!fs::exists(kModels / "invalid")) GTEST_SKIP() << "no " << kModels;
    const std::vector<fs::path> files = brokenModels();
    EXPECT_GE(files.size(), 16u);
    for (const fs::path& f : files) {
        const Outcome o = expectValidOrRejected(f);
        std::printf("%-70s %-10s %5.2f s  %s\n", f.lexically_relative(kModels).c_str(),
                    kindName(o.kind), o.seconds, o.detail.substr(0, 100).c_str());
    }
}

TEST(MeshHostile, AssimpInfinitesAreRejected) {
    // BoxWithInfinites.glb has infinite positions: not drawable, so an error (not a mesh with
    // non-finite values, which the check above would also catch).
    const fs::path f = kModels / "glTF2/BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb";
    if (!fs::exists(f)) GTEST_SKIP() << "no " << f;
    expectRejected(f);
}

TEST(MeshHostile, EveryModelOfTheMainFormatsLoadsOrFails) {
    // assimp-testmodels' OBJ, PLY, STL, OFF, Collada and glTF 2 folders, broken ones included:
    // each file is a valid mesh or a gz::Error, in time, within the memory cap.
    if (!fs::exists(kModels)) GTEST_SKIP() << "no " << kModels;
    int loaded = 0, rejected = 0;
    for (const char* d : {"OBJ", "PLY", "STL", "OFF", "Collada", "glTF2"}) {
        for (const auto& e : fs::recursive_directory_iterator(kModels / d)) {
            if (!e.is_regular_file()) continue;
            std::string ext = e.path().extension().string();
            std::transform(ext.begin(), ext.end(), ext.begin(),
                           [](unsigned char c) { return char(std::tolower(c)); });
            static const std::set<std::string> meshes = {".obj", ".ply", ".stl",  ".off",
                                                         ".dae", ".zae", ".gltf", ".glb"};
            if (!meshes.count(ext)) continue;
            const Outcome o = expectValidOrRejected(e.path());
            (o.kind == Outcome::Loaded ? loaded : rejected)++;
        }
    }
    std::printf("%d loaded, %d rejected\n", loaded, rejected);
    EXPECT_GT(loaded, 50);
}

TEST(MeshHostile, FuzzCorpusLoadsOrFails) {
    // fuzz_mesh's seeds (tests/fuzz/corpus/mesh; the first byte of each picks the extension, as
    // in fuzz_mesh.cpp) load or are a gz::Error naming the file, in time, as fuzz_mesh wants
    // them (off_huge_counts is one failing as the importer runs out of memory). The reproducers
    // of fixed findings among them, named for the hang, crash, abort or overflow they were, are
    // errors: of Gz's checks before assimp, or (glb_segv_null) of the import process.
    const fs::path corpus = fs::path(GZ_TEST_DATA_DIR).parent_path() / "fuzz/corpus/mesh";
    static const char* kExtensions[] = {".obj",  ".ply", ".stl", ".off",
                                        ".gltf", ".glb", ".dae", ".tris"};
    TempDir dir;
    int seeds = 0, reproducers = 0;
    for (const auto& e : fs::directory_iterator(corpus)) {
        const std::string bytes = readBytes(e.path()), name = e.path().filename().string();
        if (bytes.empty()) continue;
        const fs::path file = dir / (name + kExtensions[uint8_t(bytes[0]) % 8]);
        writeBytes(file, bytes.substr(1));
        ++seeds;
        bool reproducer = false;
        for (const char* kind : {"_hang_", "_segv_", "_abort_", "_overflow_", "_oom_"})
            reproducer |= name.find(kind) != std::string::npos;
        if (reproducer) {
            ++reproducers;
            expectRejected(file);
        } else {
            SCOPED_TRACE(file.string());
            const Outcome o = loadIsolated(file.string());
            EXPECT_TRUE(o.kind == Outcome::Loaded || o.kind == Outcome::GzError)
                << "got " << kindName(o.kind) << ": " << o.detail;
            EXPECT_LT(o.seconds, kTimeLimit);
            if (o.kind == Outcome::GzError) {
                EXPECT_EQ(o.detail.rfind(file.string() + ":", 0), 0u) << o.detail;
            }
        }
    }
    EXPECT_GE(seeds, 20);
    EXPECT_GE(reproducers, 7);
}

// --- 5. image files -----------------------------------------------------------------------------

const float kValues[6] = {-0.5f, 0.f, 0.25f, 0.5f, 1.f, 1.5f};
// round(255 * clamp(v, 0, 1)) by hand: 0, 0, 63.75 -> 64, 127.5 -> 128 (half up), 255, 255.
const int kValues8[6] = {0, 0, 64, 128, 255, 255};

// A 6x4 image whose channel c of pixel (x, y) is kValues[(x + 2y + c) % 6]: every row differs,
// so a flipped image shows.
int valueIndex(int x, int y, int c) { return (x + 2 * y + c) % 6; }
gz::Image testImage() {
    gz::Image img(6, 4);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 6; ++x)
            for (int c = 0; c < 4; ++c) img.pixel(x, y)[c] = kValues[valueIndex(x, y, c)];
    return img;
}

struct ReadBack {
    int width = 0, height = 0, channels = 0;
    OIIO::TypeDesc format;
    std::vector<float> floats;  // as stored, for float files
    std::vector<uint8_t> bytes; // as stored, for 8-bit files
};

ReadBack readImage(const fs::path& p, bool asFloat) {
    ReadBack r;
    // Raw values: no alpha association applied on reading.
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(p.string(), &config);
    if (!in) {
        ADD_FAILURE() << p << ": " << OIIO::geterror();
        return r;
    }
    const OIIO::ImageSpec& s = in->spec();
    r.width = s.width, r.height = s.height, r.channels = s.nchannels, r.format = s.format;
    if (asFloat) {
        r.floats.resize(size_t(s.width) * s.height * s.nchannels);
        EXPECT_TRUE(in->read_image(0, 0, 0, s.nchannels, OIIO::TypeDesc::FLOAT, r.floats.data()));
    } else {
        r.bytes.resize(size_t(s.width) * s.height * s.nchannels);
        EXPECT_TRUE(in->read_image(0, 0, 0, s.nchannels, OIIO::TypeDesc::UINT8, r.bytes.data()));
    }
    in->close();
    return r;
}

TEST(ImageFiles, EightBitFormatsHoldClampedRoundedValuesTopRowFirst) {
    TempDir dir;
    const gz::Image img = testImage();
    for (const char* ext : {"png", "bmp", "tif", "ppm"}) {
        SCOPED_TRACE(ext);
        const fs::path p = dir / (std::string("img.") + ext);
        ASSERT_NO_THROW(img.save(p.string()));
        const ReadBack r = readImage(p, false);
        ASSERT_EQ(r.width, 6);
        ASSERT_EQ(r.height, 4);
        ASSERT_TRUE(r.channels == 3 || r.channels == 4) << r.channels;
        if (std::string(ext) == "png" || std::string(ext) == "tif") {
            EXPECT_EQ(r.channels, 4);
        }
        EXPECT_EQ(r.format, OIIO::TypeDesc::UINT8);
        for (int y = 0; y < 4; ++y)
            for (int x = 0; x < 6; ++x)
                for (int c = 0; c < r.channels; ++c)
                    EXPECT_EQ(int(r.bytes[(size_t(y) * 6 + x) * r.channels + c]),
                              kValues8[valueIndex(x, y, c)])
                        << "pixel (" << x << ", " << y << ") channel " << c;
    }
}

TEST(ImageFiles, ExrKeepsUnclampedFloats) {
    TempDir dir;
    const gz::Image img = testImage();
    const fs::path p = dir / "img.exr";
    ASSERT_NO_THROW(img.save(p.string()));
    const ReadBack r = readImage(p, true);
    ASSERT_EQ(r.width, 6);
    ASSERT_EQ(r.height, 4);
    ASSERT_EQ(r.channels, 4);
    EXPECT_EQ(r.format, OIIO::TypeDesc::FLOAT); // image_io.cpp writes 32-bit float
    // -0.5, 0, 0.25, 0.5, 1, 1.5 are exact in float (and half): they must come back exactly.
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 6; ++x)
            for (int c = 0; c < 4; ++c)
                EXPECT_EQ(r.floats[(size_t(y) * 6 + x) * 4 + c], kValues[valueIndex(x, y, c)])
                    << "pixel (" << x << ", " << y << ") channel " << c;
}

// Saves `img` over an existing file at `target` where the save must fail; checks the error
// names the path, the old file is byte-identical and nothing else appeared in its directory.
void expectFailedSaveLeavesTarget(const gz::Image& img, const fs::path& target) {
    SCOPED_TRACE(target.string());
    const std::string before = "not an image, and must survive\n";
    writeBytes(target, before);
    const std::set<std::string> files = listing(target.parent_path());
    expectErrorNaming(target.string(), [&] { img.save(target.string()); });
    EXPECT_EQ(readBytes(target), before);
    EXPECT_EQ(listing(target.parent_path()), files);
}

TEST(ImageFiles, UnknownExtensionFailsAndLeavesTheFile) {
    TempDir dir;
    expectFailedSaveLeavesTarget(testImage(), dir / "img.notaformat");
    expectFailedSaveLeavesTarget(testImage(), dir / "no_extension");
}

TEST(ImageFiles, MissingDirectoryFails) {
    TempDir dir;
    const fs::path p = dir / "no/such/dir/img.png";
    expectErrorNaming(p.string(), [&] { testImage().save(p.string()); });
    EXPECT_TRUE(listing(dir.path()).empty());
    // A path through a regular file.
    writeBytes(dir / "file", "x");
    const fs::path q = dir / "file/img.png";
    expectErrorNaming(q.string(), [&] { testImage().save(q.string()); });
    EXPECT_EQ(listing(dir.path()), std::set<std::string>{"file"});
}

TEST(ImageFiles, RenameOntoADirectoryFailsWithoutLeftovers) {
    // The target is a non-empty directory: the write succeeds, the rename cannot replace it.
    TempDir dir;
    fs::create_directory(dir / "img.png");
    writeBytes(dir / "img.png" / "keep", "x");
    expectErrorNaming((dir / "img.png").string(),
                      [&] { testImage().save((dir / "img.png").string()); });
    EXPECT_EQ(listing(dir.path()), std::set<std::string>{"img.png"});
    EXPECT_EQ(readBytes(dir / "img.png" / "keep"), "x");
}

// "E<message>" for a gz::Error, "saved", or "X<message>" for another exception.
std::string saveResult(const gz::Image& img, const fs::path& p) {
    try {
        img.save(p.string());
        return "saved";
    } catch (const gz::Error& e) {
        return std::string("E") + e.what();
    } catch (const std::exception& e) {
        return std::string("X") + e.what();
    }
}

// Runs as user `nobody` (effective ids, for the scope) when the process is root.
class AsNobody {
  public:
    AsNobody() {
        if (geteuid() != 0) return;
        const passwd* nobody = getpwnam("nobody");
        if (!nobody) return;
        if (setegid(nobody->pw_gid) != 0) return;
        if (seteuid(nobody->pw_uid) != 0) {
            (void)setegid(0);
            return;
        }
        switched_ = true;
    }
    ~AsNobody() {
        if (switched_ && (seteuid(0) != 0 || setegid(0) != 0)) std::abort();
    }

  private:
    bool switched_ = false;
};

TEST(ImageFiles, UnwritableDirectoryFailsAndLeavesTheFile) {
    // A directory without write permission. Root may write anyway, so as root the save runs as
    // user `nobody` (for its duration).
    TempDir dir;
    const fs::path sub = dir / "readonly";
    fs::create_directory(sub);
    fs::permissions(dir.path(),
                    fs::perms::owner_all | fs::perms::group_exec | fs::perms::others_exec);
    const gz::Image img = testImage();
    for (const char* ext : {"png", "exr", "ppm"}) {
        const fs::path target = sub / (std::string("img.") + ext);
        SCOPED_TRACE(target.string());
        const std::string before = "an older file\n";
        writeBytes(target, before);
        fs::permissions(sub, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                                 fs::perms::group_exec | fs::perms::others_read |
                                 fs::perms::others_exec);
        std::string r;
        bool writable = false;
        {
            AsNobody nobody;
            writable = faccessat(AT_FDCWD, sub.c_str(), W_OK, AT_EACCESS) == 0;
            if (!writable) r = saveResult(img, target);
        }
        fs::permissions(sub, fs::perms::owner_all);
        if (writable) GTEST_SKIP() << "cannot make a directory unwritable here";
        EXPECT_EQ(r.rfind("E" + target.string() + ":", 0), 0u) << r;
        EXPECT_TRUE(readBytes(target) == before) << "the old file changed";
        EXPECT_EQ(listing(sub), std::set<std::string>{target.filename().string()});
        fs::remove(target);
    }
}

TEST(ImageFiles, AWriteFailingMidwayLeavesTheFile) {
    // A file-size limit (RLIMIT_FSIZE, for the duration of the save) makes the write fail part
    // way, as a full disk would: the error names the path, the older file at the path survives,
    // no temp file stays.
    TempDir dir;
    gz::Image img(256, 256);
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(0.f, 1.f);
    for (int y = 0; y < 256; ++y)
        for (int x = 0; x < 256; ++x)
            for (int c = 0; c < 4; ++c) img.pixel(x, y)[c] = u(rng); // does not compress
    for (const char* ext : {"png", "bmp", "tif", "ppm", "exr"}) {
        const fs::path target = dir / (std::string("img.") + ext);
        SCOPED_TRACE(target.string());
        const std::string before = "an older file\n";
        writeBytes(target, before);
        std::string r;
        {
            rlimit old{};
            getrlimit(RLIMIT_FSIZE, &old);
            const auto oldHandler = signal(SIGXFSZ, SIG_IGN); // writes fail with EFBIG instead
            rlimit lim = old;
            lim.rlim_cur = 4096;
            setrlimit(RLIMIT_FSIZE, &lim);
            r = saveResult(img, target);
            setrlimit(RLIMIT_FSIZE, &old);
            signal(SIGXFSZ, oldHandler);
        }
        EXPECT_EQ(r.rfind("E" + target.string() + ":", 0), 0u) << r;
        EXPECT_TRUE(readBytes(target) == before)
            << "the old file was replaced by " << fs::file_size(target) << " bytes";
        EXPECT_EQ(listing(dir.path()), std::set<std::string>{target.filename().string()});
        for (const auto& e : fs::directory_iterator(dir.path())) fs::remove(e.path());
    }
}

TEST(ImageFiles, SaveReplacesAnExistingFile) {
    // The success path of the temp-and-rename: the old file is replaced, nothing else remains.
    TempDir dir;
    writeBytes(dir / "img.png", "old");
    testImage().save((dir / "img.png").string());
    EXPECT_EQ(readImage(dir / "img.png", false).width, 6);
    EXPECT_EQ(listing(dir.path()), std::set<std::string>{"img.png"});
}

} // namespace
