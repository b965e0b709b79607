// import_warnings_test.cpp — what gz::io::loadMesh drops or changes, told as ImportWarnings, and
// files of points loaded as point meshes (gz/mesh_io.h). Counts are checked against files made
// with known numbers of each thing: out-of-range faces (glTF), degenerate triangles, points,
// lines, missing normals.
#include "io/gltf_faces.h"

#include <gz/mesh_io.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>
#include <vector>

#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using Kind = gz::io::ImportWarning::Kind;

const fs::path kMeshes = fs::path(GZ_TEST_DATA_DIR) / "meshes";
const fs::path kModels = "/usr/share/assimp/models"; // Debian's assimp-testmodels
const glm::vec4 kDefault{0.25f, 0.5f, 0.75f, 1.f};

class TempDir {
  public:
    TempDir() {
        std::string t = (fs::temp_directory_path() / "gz_warn_test_XXXXXX").string();
        if (!::mkdtemp(t.data())) std::abort();
        path_ = t;
    }
    ~TempDir() { fs::remove_all(path_); }
    fs::path operator/(const std::string& name) const { return path_ / name; }

  private:
    fs::path path_;
};

void writeBytes(const fs::path& p, const std::string& bytes) {
    std::ofstream(p, std::ios::binary) << bytes;
}

std::string name(Kind k) {
    switch (k) {
    case Kind::FacesOutOfRange:
        return "FacesOutOfRange";
    case Kind::DegenerateFaces:
        return "DegenerateFaces";
    case Kind::PointsSkipped:
        return "PointsSkipped";
    case Kind::LinesSkipped:
        return "LinesSkipped";
    case Kind::NormalsGenerated:
        return "NormalsGenerated";
    }
    return "?";
}

// The warnings as "Kind count" strings, in the order they came.
using Warnings = std::vector<std::string>;

struct Loaded {
    gz::Mesh mesh;
    Warnings warnings;
};

Loaded load(const fs::path& p, const glm::vec4& color = kDefault) {
    Loaded out;
    gz::io::ImportOptions options;
    options.onWarning = [&](const gz::io::ImportWarning& w) {
        out.warnings.push_back(name(w.kind) + " " + std::to_string(w.count));
    };
    out.mesh = gz::io::loadMesh(p.string(), color, options);
    return out;
}

// The error loadMesh gives, or "" when it loads.
std::string loadError(const fs::path& p) {
    try {
        load(p);
    } catch (const gz::Error& e) {
        return e.what();
    }
    return "";
}

// Per point: position, color and normal, sorted (a point mesh's vertex order is assimp's).
using PointRow = std::array<float, 10>;
std::vector<PointRow> pointRows(const gz::Mesh& m) {
    std::vector<PointRow> rows;
    for (size_t i = 0; i < m.pointCount(); ++i) {
        const size_t v = m.indices.empty() ? i : m.indices[i];
        rows.push_back(
            {m.x[v], m.y[v], m.z[v], m.r[v], m.g[v], m.b[v], m.a[v], m.nx[v], m.ny[v], m.nz[v]});
    }
    std::sort(rows.begin(), rows.end());
    return rows;
}

// --- glTF 2 files with an inline buffer -------------------------------------------------------

std::string base64(const std::string& bytes) {
    static const char* kDigits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (size_t i = 0; i < bytes.size(); i += 3) {
        uint32_t n = uint32_t(uint8_t(bytes[i])) << 16;
        if (i + 1 < bytes.size()) n |= uint32_t(uint8_t(bytes[i + 1])) << 8;
        if (i + 2 < bytes.size()) n |= uint32_t(uint8_t(bytes[i + 2]));
        out += kDigits[n >> 18 & 63];
        out += kDigits[n >> 12 & 63];
        out += i + 1 < bytes.size() ? kDigits[n >> 6 & 63] : '=';
        out += i + 2 < bytes.size() ? kDigits[n & 63] : '=';
    }
    return out;
}

struct GltfPrimitive {
    int mode = 4;                  // TRIANGLES
    std::vector<uint16_t> indices; // used when `indexed`
    bool indexed = true;
};

// A glTF 2 document over the unit square's 4 corners (positions, normals (0, 0, 1)): per mesh its
// primitives, and the nodes and the scene's root nodes as JSON arrays.
std::string squareGltf(const std::vector<std::vector<GltfPrimitive>>& meshes,
                       const std::string& nodes, const std::string& roots) {
    std::string bin, views, accessors;
    const auto add = [&](const std::string& data, int componentType, const char* type,
                         size_t count) {
        while (bin.size() % 4) bin += '\0';
        const size_t view = std::count(views.begin(), views.end(), '{');
        views += std::string(views.empty() ? "" : ",") +
                 "{\"buffer\":0,\"byteOffset\":" + std::to_string(bin.size()) +
                 ",\"byteLength\":" + std::to_string(data.size()) + "}";
        accessors += std::string(accessors.empty() ? "" : ",") +
                     "{\"bufferView\":" + std::to_string(view) +
                     ",\"componentType\":" + std::to_string(componentType) +
                     ",\"count\":" + std::to_string(count) + ",\"type\":\"" + type + "\"}";
        bin += data;
        return view; // one accessor per view
    };
    const float positions[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    const float normals[12] = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    add(std::string(reinterpret_cast<const char*>(positions), sizeof positions), 5126, "VEC3", 4);
    add(std::string(reinterpret_cast<const char*>(normals), sizeof normals), 5126, "VEC3", 4);
    std::string meshJson;
    for (const std::vector<GltfPrimitive>& mesh : meshes) {
        std::string prims;
        for (const GltfPrimitive& p : mesh) {
            std::string prim =
                "{\"attributes\":{\"POSITION\":0,\"NORMAL\":1},\"mode\":" + std::to_string(p.mode);
            if (p.indexed) {
                const std::string data(reinterpret_cast<const char*>(p.indices.data()),
                                       p.indices.size() * sizeof(uint16_t));
                prim +=
                    ",\"indices\":" + std::to_string(add(data, 5123, "SCALAR", p.indices.size()));
            }
            prims += (prims.empty() ? "" : ",") + prim + "}";
        }
        meshJson += std::string(meshJson.empty() ? "" : ",") + "{\"primitives\":[" + prims + "]}";
    }
    return "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":" + roots +
           "}],\"nodes\":" + nodes + ",\"meshes\":[" + meshJson + "],\"accessors\":[" + accessors +
           "],\"bufferViews\":[" + views +
           "],\"buffers\":[{\"byteLength\":" + std::to_string(bin.size()) +
           ",\"uri\":\"data:application/octet-stream;base64," + base64(bin) + "\"}]}";
}

// --- The warnings' text ------------------------------------------------------------------------

TEST(ImportWarnings, TextNamesTheCountAndWhy) {
    const auto text = [](Kind k, uint64_t n) { return gz::io::ImportWarning{k, n}.text(); };
    EXPECT_EQ(text(Kind::FacesOutOfRange, 1), "1 face dropped (index out of range)");
    EXPECT_EQ(text(Kind::FacesOutOfRange, 12), "12 faces dropped (index out of range)");
    EXPECT_EQ(text(Kind::DegenerateFaces, 1), "1 degenerate face removed (no area)");
    EXPECT_EQ(text(Kind::DegenerateFaces, 2), "2 degenerate faces removed (no area)");
    EXPECT_EQ(text(Kind::PointsSkipped, 1), "1 point skipped (the file has triangles)");
    EXPECT_EQ(text(Kind::PointsSkipped, 3), "3 points skipped (the file has triangles)");
    EXPECT_EQ(text(Kind::LinesSkipped, 1), "1 line skipped (lines are not drawn)");
    EXPECT_EQ(text(Kind::LinesSkipped, 4), "4 lines skipped (lines are not drawn)");
    EXPECT_EQ(text(Kind::NormalsGenerated, 1), "1 normal generated (none in the file)");
    EXPECT_EQ(text(Kind::NormalsGenerated, 8), "8 normals generated (none in the file)");
}

// --- Through the importer ----------------------------------------------------------------------

TEST(ImportWarnings, AssimpsIndexOutOfRangeModelKeepsElevenFacesAndSaysOneWasDropped) {
    // assimp's own test: IndexOutOfRange.gltf is a cube of 12 triangles, the first naming vertex
    // 255 of 24. assimp drops it and loads 11.
    const fs::path f = kModels / "glTF2/IndexOutOfRange/IndexOutOfRange.gltf";
    if (!fs::exists(f)) GTEST_SKIP() << "no " << f;
    const Loaded l = load(f);
    EXPECT_EQ(l.mesh.primitive, gz::Primitive::Triangles);
    EXPECT_EQ(l.mesh.triangleCount(), 11u);
    EXPECT_EQ(l.warnings, (Warnings{"FacesOutOfRange 1"})); // it has normals: nothing else
}

TEST(ImportWarnings, OutOfRangeFacesAreCountedPerFileMesh) {
    // Mesh 0: 4 triangles, 2 naming vertex 9 of 4; drawn by two nodes (4 triangles loaded), its
    // dropped faces counted once. Mesh 1: a strip of 3 faces, the last naming vertex 7. Mesh 2
    // is in no node: assimp does not read it, its bad face does not count. 2 + 1 dropped.
    TempDir dir;
    const std::string doc = squareGltf(
        {{{4, {0, 1, 2, 0, 2, 3, 0, 1, 9, 9, 2, 3}}}, {{5, {0, 1, 3, 2, 7}}}, {{4, {0, 1, 9}}}},
        "[{\"mesh\":0},{\"mesh\":0,\"translation\":[2,0,0]},{\"children\":[3]},{\"mesh\":1}]",
        "[0,1,2]");
    writeBytes(dir / "drops.gltf", doc);
    const Loaded l = load(dir / "drops.gltf");
    EXPECT_EQ(l.mesh.triangleCount(), 2u * 2 + 2);
    EXPECT_EQ(l.warnings, (Warnings{"FacesOutOfRange 3"}));
    // The count is the faces the file makes (each mesh once) less those assimp delivered: 7 made,
    // 4 delivered.
    EXPECT_EQ(gz::io::gltfFacesBeforeDrops(doc), 4u + 3 + 0);

    // Without drops: no warning (the same meshes, every index in range).
    writeBytes(dir / "clean.gltf",
               squareGltf({{{4, {0, 1, 2, 0, 2, 3}}}}, "[{\"mesh\":0}]", "[0]"));
    EXPECT_EQ(load(dir / "clean.gltf").warnings, Warnings{});
}

TEST(ImportWarnings, DegenerateFacesPointsLinesAndNormalsOnePerKind) {
    // mixed_primitives.obj (see its comment): 2 triangles, 2 degenerate, 3 points, 3 line
    // segments, no normals (5 vertices after joining).
    const Loaded l = load(kMeshes / "mixed_primitives.obj");
    EXPECT_EQ(l.mesh.primitive, gz::Primitive::Triangles);
    EXPECT_EQ(l.mesh.triangleCount(), 2u);
    EXPECT_EQ(l.mesh.vertexCount(), 5u);
    EXPECT_EQ(l.warnings, (Warnings{"DegenerateFaces 2", "PointsSkipped 3", "LinesSkipped 3",
                                    "NormalsGenerated 5"}));
    // The kept triangles are the two with an area: corners 1 2 3 and 2 4 3 of the file.
    for (size_t t = 0; t < l.mesh.triangleCount(); ++t) {
        std::vector<std::array<float, 3>> corners;
        for (int k = 0; k < 3; ++k) {
            const uint32_t v = l.mesh.indices[3 * t + k];
            corners.push_back({l.mesh.x[v], l.mesh.y[v], l.mesh.z[v]});
        }
        std::sort(corners.begin(), corners.end());
        const std::vector<std::array<float, 3>> a = {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}},
                                                b = {{0, 1, 0}, {1, 0, 0}, {1, 1, 0}};
        EXPECT_TRUE(corners == a || corners == b) << "triangle " << t;
    }
}

TEST(ImportWarnings, DegenerateMeansNoAreaNotSmall) {
    // A sliver with an area of 1e-12 stays; corners on a line (distinct) and a repeated position
    // (distinct vertex numbers) do not.
    TempDir dir;
    writeBytes(dir / "slivers.obj", "v 0 0 0\nv 1 0 0\nv 0.5 1e-12 0\nv 2 0 0\nv 1 0 0\n"
                                    "vn 0 0 1\n"
                                    "f 1//1 2//1 3//1\nf 1//1 2//1 4//1\nf 1//1 2//1 5//1\n");
    const Loaded l = load(dir / "slivers.obj");
    EXPECT_EQ(l.mesh.triangleCount(), 1u);
    EXPECT_EQ(l.warnings, (Warnings{"DegenerateFaces 2"}));
}

TEST(ImportWarnings, NormalsGeneratedCountsTheVerticesWithout) {
    TempDir dir;
    const std::string square = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";
    writeBytes(dir / "bare.obj", square + "f 1 2 3\nf 1 3 4\n");
    EXPECT_EQ(load(dir / "bare.obj").warnings, (Warnings{"NormalsGenerated 4"}));
    writeBytes(dir / "normals.obj", square + "vn 0 0 1\nf 1//1 2//1 3//1\nf 1//1 3//1 4//1\n");
    EXPECT_EQ(load(dir / "normals.obj").warnings, Warnings{});
    // cube.ply: 8 corners without normals.
    EXPECT_EQ(load(kMeshes / "cube.ply").warnings, (Warnings{"NormalsGenerated 8"}));
    // STL facets carry normals.
    EXPECT_EQ(load(kMeshes / "cube.stl").warnings, Warnings{});
}

TEST(ImportWarnings, SeedFormatFilesHaveNone) {
    TempDir dir;
    writeBytes(dir / "t.tris", "1\n0 0 0 0 0 1 1 0 0 1\n1 0 0 0 0 1 0 1 0 1\n"
                               "1 0 0 0 0 1 0 0 1 1\n"); // degenerate, and still drawn as given
    const Loaded l = load(dir / "t.tris");
    EXPECT_EQ(l.mesh.primitive, gz::Primitive::Triangles);
    EXPECT_EQ(l.mesh.triangleCount(), 1u);
    EXPECT_EQ(l.warnings, Warnings{});
}

TEST(ImportWarnings, AFailedLoadWarnsOfNothing) {
    // A degenerate triangle (a warning) and a vertex at 1e39 (infinite as a float: an error).
    TempDir dir;
    writeBytes(dir / "inf.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1e39 0 0\n"
                                "f 1 2 3\nf 1 2 2\nf 1 2 4\n");
    gz::io::ImportOptions options;
    int calls = 0;
    options.onWarning = [&](const gz::io::ImportWarning&) { ++calls; };
    EXPECT_THROW(gz::io::loadMesh((dir / "inf.obj").string(), kDefault, options), gz::Error);
    EXPECT_EQ(calls, 0);
}

// --- Points ------------------------------------------------------------------------------------

TEST(PointMeshes, APlyOfVerticesWithoutFacesIsAPointCloud) {
    // points_colors.ply: 4 points with 8-bit colors, no normals: (0, 0, 1).
    const Loaded l = load(kMeshes / "points_colors.ply");
    ASSERT_EQ(l.mesh.primitive, gz::Primitive::Points);
    EXPECT_EQ(l.mesh.pointCount(), 4u);
    EXPECT_EQ(l.mesh.triangleCount(), 0u);
    EXPECT_NO_THROW(l.mesh.validate());
    EXPECT_EQ(pointRows(l.mesh), (std::vector<PointRow>{{0, 0, 0, 1, 0, 0, 1, 0, 0, 1},
                                                        {0, 1, 0, 0, 0, 1, 1, 0, 0, 1},
                                                        {1, 0, 0, 0, 1, 0, 1, 0, 0, 1},
                                                        {1, 1, 1, 1, 1, 1, 1, 0, 0, 1}}));
    EXPECT_EQ(l.warnings, Warnings{}); // no generated normals for points
}

TEST(PointMeshes, APointCloudKeepsTheFilesNormalsAndTakesTheDefaultColor) {
    TempDir dir;
    writeBytes(dir / "normals.ply", "ply\nformat ascii 1.0\nelement vertex 2\n"
                                    "property float x\nproperty float y\nproperty float z\n"
                                    "property float nx\nproperty float ny\nproperty float nz\n"
                                    "end_header\n0 0 0 1 0 0\n2 0 0 0 -1 0\n");
    const Loaded l = load(dir / "normals.ply");
    ASSERT_EQ(l.mesh.primitive, gz::Primitive::Points);
    const glm::vec4 c = kDefault;
    EXPECT_EQ(pointRows(l.mesh), (std::vector<PointRow>{{0, 0, 0, c.r, c.g, c.b, c.a, 1, 0, 0},
                                                        {2, 0, 0, c.r, c.g, c.b, c.a, 0, -1, 0}}));
}

TEST(PointMeshes, ObjPointElementsLoadAsPoints) {
    // "p 1 2" is two points; the material's diffuse color applies; the line is skipped.
    TempDir dir;
    writeBytes(dir / "green.mtl", "newmtl green\nKd 0.25 0.75 0.5\n");
    writeBytes(dir / "points.obj", "mtllib green.mtl\nusemtl green\n"
                                   "v 0 0 0\nv 1 0 0\nv 0 1 0\np 1 2\np 3\nl 1 3\n");
    const Loaded l = load(dir / "points.obj");
    ASSERT_EQ(l.mesh.primitive, gz::Primitive::Points);
    EXPECT_EQ(l.mesh.pointCount(), 3u);
    EXPECT_EQ(pointRows(l.mesh),
              (std::vector<PointRow>{{0, 0, 0, 0.25f, 0.75f, 0.5f, 1, 0, 0, 1},
                                     {0, 1, 0, 0.25f, 0.75f, 0.5f, 1, 0, 0, 1},
                                     {1, 0, 0, 0.25f, 0.75f, 0.5f, 1, 0, 0, 1}}));
    EXPECT_EQ(l.warnings, (Warnings{"LinesSkipped 1"}));
}

TEST(PointMeshes, AssimpsPointModelsLoadAsPoints) {
    // testpoints.obj: 6 "p" lines of 4 points over 8 corners; points.ply: 4 vertices, no faces.
    if (!fs::exists(kModels)) GTEST_SKIP() << "no " << kModels;
    const Loaded obj = load(kModels / "OBJ/testpoints.obj");
    ASSERT_EQ(obj.mesh.primitive, gz::Primitive::Points);
    EXPECT_EQ(obj.mesh.pointCount(), 24u);
    const Loaded ply = load(kModels / "PLY/points.ply");
    ASSERT_EQ(ply.mesh.primitive, gz::Primitive::Points);
    EXPECT_EQ(ply.mesh.pointCount(), 4u);
    // testmixed.obj has triangles too: they win, its 24 points and 18 lines are skipped.
    const Loaded mixed = load(kModels / "OBJ/testmixed.obj");
    EXPECT_EQ(mixed.mesh.primitive, gz::Primitive::Triangles);
    EXPECT_EQ(mixed.warnings,
              (Warnings{"PointsSkipped 24", "LinesSkipped 18", "NormalsGenerated 8"}));
}

TEST(PointMeshes, GltfPointsModeLoadsAsPoints) {
    TempDir dir;
    writeBytes(dir / "points.gltf", squareGltf({{{0, {3, 1, 1}}}}, "[{\"mesh\":0}]", "[0]"));
    const Loaded l = load(dir / "points.gltf");
    ASSERT_EQ(l.mesh.primitive, gz::Primitive::Points);
    EXPECT_EQ(l.mesh.pointCount(), 3u); // vertex 1 twice: two points
    const glm::vec4 c = kDefault;
    EXPECT_EQ(pointRows(l.mesh), (std::vector<PointRow>{{0, 1, 0, c.r, c.g, c.b, c.a, 0, 0, 1},
                                                        {1, 0, 0, c.r, c.g, c.b, c.a, 0, 0, 1},
                                                        {1, 0, 0, c.r, c.g, c.b, c.a, 0, 0, 1}}));
}

TEST(PointMeshes, TrianglesWinOnlyWithAnArea) {
    // A degenerate triangle and a point: the point mesh, the triangle removed with a warning.
    TempDir dir;
    writeBytes(dir / "flat.obj", "v 0 0 0\nv 1 0 0\nv 5 5 5\nvn 0 0 1\nf 1//1 2//1 2//1\np 3\n");
    const Loaded l = load(dir / "flat.obj");
    ASSERT_EQ(l.mesh.primitive, gz::Primitive::Points);
    EXPECT_EQ(l.mesh.pointCount(), 1u);
    EXPECT_EQ(l.mesh.x[l.mesh.indices[0]], 5.f);
    EXPECT_EQ(l.warnings, (Warnings{"DegenerateFaces 1"}));
}

TEST(PointMeshes, LinesOnlyOrDegenerateOnlyIsAnError) {
    TempDir dir;
    writeBytes(dir / "lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2 3\n");
    EXPECT_EQ(loadError(dir / "lines.obj"),
              (dir / "lines.obj").string() + ": expected triangles or points, found only 2 lines");
    writeBytes(dir / "flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
    EXPECT_EQ(loadError(dir / "flat.obj"),
              (dir / "flat.obj").string() +
                  ": expected triangles or points, found only 1 degenerate triangle (no area)");
}

// --- The protocol's side (the stand-in importer) -------------------------------------------------

Loaded loadFromStandIn(TempDir& dir, const std::string& mode) {
    writeBytes(dir / (mode + ".obj"), mode + "\n");
    Loaded out;
    gz::io::ImportOptions options;
    options.importer = GZ_MISBEHAVE_PATH;
    options.onWarning = [&](const gz::io::ImportWarning& w) {
        out.warnings.push_back(name(w.kind) + " " + std::to_string(w.count));
    };
    out.mesh = gz::io::loadMesh((dir / (mode + ".obj")).string(), kDefault, options);
    return out;
}

std::string standInError(TempDir& dir, const std::string& mode) {
    try {
        loadFromStandIn(dir, mode);
    } catch (const gz::Error& e) {
        return e.what();
    }
    return "";
}

TEST(ImportProtocol, WarningsAndPointsCrossThePipe) {
    TempDir dir;
    const Loaded w = loadFromStandIn(dir, "warnings");
    EXPECT_EQ(w.warnings, (Warnings{"DegenerateFaces 2", "NormalsGenerated 3"}));
    EXPECT_EQ(w.mesh.triangleCount(), 1u);
    const Loaded p = loadFromStandIn(dir, "points");
    EXPECT_EQ(p.mesh.primitive, gz::Primitive::Points);
    EXPECT_EQ(p.mesh.indices, (std::vector<uint32_t>{2, 0}));
    EXPECT_EQ(p.warnings, Warnings{});
}

TEST(ImportProtocol, MalformedWarningsAndPrimitivesAreErrors) {
    TempDir dir;
    for (const auto& [mode, why] : std::vector<std::pair<std::string, std::string>>{
             {"warnings_unordered", "a warning of kind 1, count 2"},
             {"warnings_twice", "a warning of kind 1, count 3"},
             {"warnings_zero", "a warning of kind 4, count 0"},
             {"warnings_unknown", "a warning of kind 99, count 3"},
             {"nopoints", "no points"},
             {"badprimitive", "an unknown primitive"}}) {
        SCOPED_TRACE(mode);
        EXPECT_EQ(standInError(dir, mode), (dir / (mode + ".obj")).string() +
                                               ": cannot import: the importer's reply is "
                                               "malformed (" +
                                               why + ")");
    }
}

// --- The glTF face count -----------------------------------------------------------------------

// A document of one accessor of `count` and one mesh of the given primitives (JSON), in a node
// of the default scene.
std::string doc(const std::string& primitives, int count = 12) {
    return "{\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":0}],\"meshes\":[{\"primitives\":[" +
           primitives + "]}],\"accessors\":[{\"count\":" + std::to_string(count) + "}]}";
}

TEST(GltfFaces, PerModeAsAssimpMakesThem) {
    using gz::io::gltfFacesBeforeDrops;
    EXPECT_EQ(gltfFacesBeforeDrops(doc("{\"mode\":0,\"indices\":0}")), 12u);
    EXPECT_EQ(gltfFacesBeforeDrops(doc("{\"mode\":1,\"indices\":0}", 13)), 6u);
    EXPECT_EQ(gltfFacesBeforeDrops(doc("{\"mode\":2,\"indices\":0}")), 12u);
    EXPECT_EQ(gltfFacesBeforeDrops(doc("{\"mode\":3,\"indices\":0}")), 11u);
    EXPECT_EQ(gltfFacesBeforeDrops(doc("{\"mode\":4,\"indices\":0}", 14)), 4u);
    EXPECT_EQ(gltfFacesBeforeDrops(doc("{\"mode\":5,\"indices\":0}")), 10u);
    EXPECT_EQ(gltfFacesBeforeDrops(doc("{\"mode\":6,\"indices\":0}")), 10u);
    EXPECT_EQ(gltfFacesBeforeDrops(doc("{\"indices\":0}")), 4u); // TRIANGLES by default
    EXPECT_EQ(gltfFacesBeforeDrops(doc("{\"mode\":4.0,\"indices\":0}")), 4u); // not an int
    // Without indices (or with a non-integer one): the POSITION accessor's count.
    EXPECT_EQ(gltfFacesBeforeDrops(doc("{\"attributes\":{\"NORMAL\":5,\"POSITION\":0}}", 9)), 3u);
    EXPECT_EQ(gltfFacesBeforeDrops(doc("{\"indices\":1.0,\"attributes\":{\"POSITION\":0}}", 9)),
              3u);
    EXPECT_EQ(gltfFacesBeforeDrops(doc("{\"mode\":0}")), 0u); // no positions
    // Several primitives add up; modes assimp makes no faces for give no count.
    EXPECT_EQ(gltfFacesBeforeDrops(doc("{\"indices\":0},{\"mode\":0,\"indices\":0}")), 16u);
    EXPECT_EQ(gltfFacesBeforeDrops(doc("{\"mode\":7,\"indices\":0}")), std::nullopt);
    EXPECT_EQ(gltfFacesBeforeDrops(doc("{\"mode\":5,\"indices\":0}", 1)), std::nullopt);
}

TEST(GltfFaces, OnlyTheMeshesAssimpReadsEachOnce) {
    using gz::io::gltfFacesBeforeDrops;
    // Meshes of 3, 30 and 300 faces (accessors 0, 1, 2 of 9, 90, 900 indices).
    const std::string rest = ",\"meshes\":[{\"primitives\":[{\"indices\":0}]},"
                             "{\"primitives\":[{\"indices\":1}]},"
                             "{\"primitives\":[{\"indices\":2}]}],"
                             "\"accessors\":[{\"count\":9},{\"count\":90},{\"count\":900}]}";
    const auto faces = [&](const std::string& head) { return gltfFacesBeforeDrops(head + rest); };
    // The default scene 0; a mesh in two nodes counts once; children are read.
    EXPECT_EQ(faces("{\"scenes\":[{\"nodes\":[0,1]}],\"nodes\":[{\"mesh\":0},"
                    "{\"mesh\":0,\"children\":[2]},{\"mesh\":1}]"),
              33u);
    // "scene" picks another; scene 0's nodes do not count then.
    EXPECT_EQ(faces("{\"scene\":1,\"scenes\":[{\"nodes\":[0]},{\"nodes\":[1]}],"
                    "\"nodes\":[{\"mesh\":0},{\"mesh\":2}]"),
              300u);
    // Skins' joints and animation targets are read too, whatever the scene.
    EXPECT_EQ(faces("{\"scenes\":[{\"nodes\":[]}],\"nodes\":[{\"mesh\":0},{\"mesh\":1}],"
                    "\"skins\":[{\"joints\":[0]}],"
                    "\"animations\":[{\"channels\":[{\"target\":{\"node\":1}}]}]"),
              33u);
    // A scene index past the scenes: none read.
    EXPECT_EQ(faces("{\"scene\":5,\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":0}]"), 0u);
    // Non-integer node references are skipped, as assimp does.
    EXPECT_EQ(faces("{\"scenes\":[{\"nodes\":[0.0,\"1\",2]}],\"nodes\":[{\"mesh\":0},"
                    "{\"mesh\":1},{\"mesh\":2}]"),
              300u);
    // The first member of a name counts.
    EXPECT_EQ(faces("{\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":1,\"mesh\":0}]"), 30u);
}

TEST(GltfFaces, WhatAssimpCouldNotHaveReadGivesNoCount) {
    using gz::io::gltfFacesBeforeDrops;
    EXPECT_EQ(gltfFacesBeforeDrops("{\"scenes\":[{\"nodes\":[0]}],\"nodes\":[]}"), std::nullopt);
    EXPECT_EQ(gltfFacesBeforeDrops(doc("{\"indices\":3}")), std::nullopt); // no accessor 3
    EXPECT_EQ(gltfFacesBeforeDrops(
                  "{\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":0}],\"meshes\":[{"
                  "\"primitives\":[{\"indices\":0}]}],\"accessors\":[{\"type\":\"SCALAR\"}]}"),
              std::nullopt); // no count
    for (const char* bad : {"", "[]", "{", "{\"a\":1,}", "{\"a\":01}", "{\"a\":\"\x01\"}",
                            "{\"a\":tru}", "{} {}", "{\"a\":\"\\ud800\"}", "{\"a\":-}"})
        EXPECT_EQ(gltfFacesBeforeDrops(bad), std::nullopt) << bad;
    std::string deep = "{\"a\":";
    for (int i = 0; i < 600; ++i) deep += "[";
    for (int i = 0; i < 600; ++i) deep += "]";
    EXPECT_EQ(gltfFacesBeforeDrops(deep + "}"), std::nullopt);
}

TEST(GltfFaces, JsonAsRapidjsonReadsIt) {
    using gz::io::gltfFacesBeforeDrops;
    // Escaped member names, big and negative numbers, nested junk, white space, and the end at
    // a NUL byte (assimp parses in place).
    const std::string escaped = "{\"sc\\u0065nes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":0,"
                                "\"extras\":{\"x\":[1e400,-0.5,true,null,\"\\\"]\"]}}],"
                                "\"meshes\":[{\"primitives\":[{\"indices\":0}]}],"
                                "\"accessors\":[{\"count\":18446744073709551616},{\"count\":6}]"
                                " }\n";
    EXPECT_EQ(gltfFacesBeforeDrops(escaped), std::nullopt); // count above 2^64: not a uint
    std::string fixed = escaped;
    fixed.replace(fixed.find("\"indices\":0"), 11, "\"indices\":1");
    EXPECT_EQ(gltfFacesBeforeDrops(fixed), 2u);
    EXPECT_EQ(gltfFacesBeforeDrops(fixed + std::string("\0junk", 5)), 2u);
    // A GLB: its JSON chunk.
    std::string json = doc("{\"indices\":0}");
    while (json.size() % 4) json += ' ';
    std::string glb = "glTF";
    const auto word = [&](uint32_t v) {
        for (int k = 0; k < 4; ++k) glb += char(v >> (8 * k) & 0xFF);
    };
    word(2);
    word(uint32_t(12 + 8 + json.size()));
    word(uint32_t(json.size()));
    glb += "JSON";
    EXPECT_EQ(gltfFacesBeforeDrops(glb + json), 4u);
    // A chunk longer than the file (assimp fails to read it), the whole JSON there.
    glb.replace(12, 4, std::string("\x00\x01\x00\x00", 4)); // 256 bytes
    ASSERT_LT(json.size(), 256u);
    EXPECT_EQ(gltfFacesBeforeDrops(glb + json), std::nullopt);
}

} // namespace
