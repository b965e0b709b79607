// cli_warnings_test.cpp — gzrender tells what a mesh import dropped or changed: one stderr line
// per kind, "warning: PATH: N things ... (why)", PATH as loadMesh got it (the script's `draw`
// path resolved against the script's folder), --quiet or not, once per file.
#include "cli_helpers.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;

const fs::path kMeshes = fs::path(GZ_TEST_DATA_DIR) / "meshes";
const fs::path kModels = "/usr/share/assimp/models"; // Debian's assimp-testmodels

using gzcli::quote;
using gzcli::readAll;
using gzcli::Result;
using gzcli::write;

// What mixed_primitives.obj (tests/data/meshes, see its comment) warns of, after "PATH: ".
const std::vector<std::string> kMixedWarnings = {
    "2 degenerate faces removed (no area)", "3 points skipped (the file has triangles)",
    "3 lines skipped (lines are not drawn)", "5 normals generated (none in the file)"};

std::string warningLines(const std::string& path, const std::vector<std::string>& what) {
    std::string lines;
    for (const std::string& w : what) lines += "warning: " + path + ": " + w + "\n";
    return lines;
}

class CliWarnings : public gzcli::GzrenderTest {
  protected:
    CliWarnings() : GzrenderTest("gz_cli_warn") {}
    void SetUp() override {
        GzrenderTest::SetUp();
        if (!HasFatalFailure()) fs::copy_file(kMeshes / "mixed_primitives.obj", dir_ / "mixed.obj");
    }
};

const std::string kFrame = "initFrameSize 16 16\northographic -2 2 -2 2 -2 2\nclear\n";

TEST_F(CliWarnings, OneLinePerKindWithThePathAndTheCount) {
    const std::string s = script("m.scene", kFrame + "draw mixed.obj\nsave a.png\n");
    const Result r = run({s});
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err, warningLines((dir_ / "mixed.obj").string(), kMixedWarnings));
    EXPECT_EQ(r.out, "");
    EXPECT_TRUE(fs::exists(dir_ / "a.png"));
}

TEST_F(CliWarnings, QuietHidesProgressNotWarnings) {
    const std::string s = script("m.scene", kFrame + "draw mixed.obj\nsave a.png\nsave b.png\n");
    const std::string expected = warningLines((dir_ / "mixed.obj").string(), kMixedWarnings);
    for (const std::vector<std::string>& flags :
         {std::vector<std::string>{"--quiet"}, {"--quiet", "--repeat", "2"}}) {
        std::vector<std::string> args = {s};
        args.insert(args.end(), flags.begin(), flags.end());
        const Result r = run(args);
        EXPECT_EQ(r.code, 0) << r.err;
        EXPECT_EQ(r.err, expected);
    }
    // With --stats the warnings stay on stderr, stdout holds only the JSON.
    const Result r = run({s, "--stats"});
    EXPECT_EQ(r.err, expected);
    EXPECT_EQ(r.out.find("warning"), std::string::npos) << r.out;
}

TEST_F(CliWarnings, PathsAreResolvedAgainstTheScriptsFolder) {
    // The path the user can open: the script's folder joined with what `draw` names.
    fs::create_directories(dir_ / "scenes");
    fs::create_directories(dir_ / "meshes");
    fs::rename(dir_ / "mixed.obj", dir_ / "meshes/mixed.obj");
    const std::string s =
        script("scenes/m.scene", kFrame + "draw ../meshes/mixed.obj\nsave a.png\n");
    const Result r = run({s});
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err,
              warningLines((dir_ / "scenes" / "../meshes/mixed.obj").string(), kMixedWarnings));
}

TEST_F(CliWarnings, AFileDrawnInSeveralColorsWarnsOnce) {
    // Loaded once per color (vertices without colors take the script's), told once.
    const std::string s = script("m.scene", kFrame + "draw mixed.obj\ncolor 1 0 0\ndraw mixed.obj\n"
                                                     "color 0 1 0\ndraw mixed.obj\nsave a.png\n");
    const Result r = run({s});
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err, warningLines((dir_ / "mixed.obj").string(), kMixedWarnings));
}

TEST_F(CliWarnings, FilesThatLoadAsTheyAreSayNothing) {
    // tilted.obj has normals and one triangle; points_colors.ply is a point cloud (drawn, not
    // checked here: the image depends on how points are drawn).
    fs::copy_file(kMeshes / "tilted.obj", dir_ / "tilted.obj");
    fs::copy_file(kMeshes / "points_colors.ply", dir_ / "points.ply");
    const std::string s =
        script("m.scene", kFrame + "draw tilted.obj\ndraw points.ply\nsave a.png\n");
    const Result r = run({s});
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err, "");
}

TEST_F(CliWarnings, AssimpsIndexOutOfRangeModel) {
    // 11 of its 12 faces drawn, the dropped one told.
    const fs::path f = kModels / "glTF2/IndexOutOfRange/IndexOutOfRange.gltf";
    if (!fs::exists(f)) GTEST_SKIP() << "no " << f;
    const std::string s = script("m.scene", kFrame + "draw " + f.string() + "\nsave a.png\n");
    const Result r = run({s, "--stats", "--quiet"});
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err, "warning: " + f.string() + ": 1 face dropped (index out of range)\n");
    EXPECT_NE(r.out.find("\"triangles\":11,"), std::string::npos) << r.out;
}

TEST_F(CliWarnings, WarningsOfEarlierMeshesThenTheError) {
    // The first mesh loads (its warnings told), the second fails: exit 1, its error last.
    write(dir_ / "lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2 3\n");
    const std::string s =
        script("m.scene", kFrame + "draw mixed.obj\ndraw lines.obj\nsave a.png\n");
    const Result r = run({s});
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(r.err, warningLines((dir_ / "mixed.obj").string(), kMixedWarnings) + s +
                         ":5: " + (dir_ / "lines.obj").string() +
                         ": expected triangles or points, found only 2 lines\n");
    EXPECT_FALSE(fs::exists(dir_ / "a.png"));
}

} // namespace
