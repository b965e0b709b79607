// cli_test.cpp — the gzrender program: exit codes, one-line errors, no clobbered files, --stats.
// Runs the binary named by the GZRENDER environment variable; skipped when it is not set.
#include "cli_helpers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;

using gzcli::quote;
using gzcli::readAll;
using gzcli::Result;
using gzcli::write;

using gzcli::kFrame;
using gzcli::kTriangle;

// A flat JSON object of strings and numbers, as --stats prints; empty on any syntax error.
std::map<std::string, std::string> parseFlatJson(const std::string& s) {
    std::map<std::string, std::string> out;
    size_t i = 0;
    const auto skip = [&] {
        while (i < s.size() && s[i] == ' ') ++i;
    };
    const auto str = [&](std::string& v) {
        if (i >= s.size() || s[i] != '"') return false;
        for (++i; i < s.size() && s[i] != '"'; ++i) {
            if (s[i] == '\\') ++i;
            if (i < s.size()) v += s[i];
        }
        return i++ < s.size();
    };
    skip();
    if (i >= s.size() || s[i++] != '{') return {};
    while (true) {
        skip();
        std::string key, value;
        if (!str(key)) return {};
        skip();
        if (i >= s.size() || s[i++] != ':') return {};
        skip();
        if (i < s.size() && s[i] == '"') {
            if (!str(value)) return {};
        } else {
            const size_t start = i;
            while (i < s.size() &&
                   (std::isdigit(static_cast<unsigned char>(s[i])) ||
                    std::string_view("+-.eE").find(s[i]) != std::string_view::npos)) {
                ++i;
            }
            value = s.substr(start, i - start);
            char* end = nullptr;
            std::strtod(value.c_str(), &end);
            if (value.empty() || *end != '\0') return {};
        }
        out[key] = value;
        skip();
        if (i < s.size() && s[i] == ',') {
            ++i;
            continue;
        }
        if (i < s.size() && s[i] == '}' && i + 1 == s.size()) return out;
        return {};
    }
}

// Whether this CPU runs an ISA level's kernels (as gz::isaSupported decides it).
bool cpuRuns(const std::string& isa) {
    __builtin_cpu_init();
    const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    return isa == "avx2" || isa == "avx2x16" ? avx2
           : isa == "avx512"                 ? avx2 && __builtin_cpu_supports("avx512f")
                                             : true;
}

class Cli : public gzcli::GzrenderTest {
  protected:
    Cli() : GzrenderTest("gz_cli") {}
    void SetUp() override {
        GzrenderTest::SetUp();
        if (!IsSkipped() && !HasFatalFailure()) write(dir_ / "tri.tris", kTriangle);
    }

    // Expects exit 1 with exactly one stderr line that starts with `where` and holds `what`.
    void expectBadInput(const Result& r, const std::string& where, const std::string& what) const {
        EXPECT_EQ(r.code, 1) << r.err;
        const std::vector<std::string> lines = r.errLines();
        ASSERT_EQ(lines.size(), 1u) << r.err;
        EXPECT_EQ(lines[0].rfind(where, 0), 0u) << lines[0];
        EXPECT_NE(lines[0].find(what), std::string::npos) << lines[0];
        EXPECT_TRUE(r.out.empty()) << r.out;
    }

    std::vector<std::string> filesIn(const fs::path& d) const {
        std::vector<std::string> names;
        if (fs::exists(d)) {
            for (const auto& e : fs::directory_iterator(d)) names.push_back(e.path().filename());
        }
        std::sort(names.begin(), names.end());
        return names;
    }
};

TEST_F(Cli, HelpExitsZero) {
    const Result r = run({"--help"});
    EXPECT_EQ(r.code, 0);
    EXPECT_NE(r.out.find("usage: gzrender SCRIPT"), std::string::npos);
    EXPECT_TRUE(r.err.empty());
}

TEST_F(Cli, UsageErrorsExitTwoWithTheUsageLine) {
    const std::string s = script("ok.scene", kFrame + "save a.png\n");
    const std::vector<std::vector<std::string>> bad = {
        {},
        {s, "--frobnicate"},
        {s, "extra.scene"},
        {s, "--backend"},
        {s, "--backend", "gpu"},
        {s, "--threads", "many"},
        {s, "--threads", "-1"},
        {s, "--threads=2x"},
        {s, "--repeat", "-3"},
        {s, "--isa", "neon"},
        {s, "--stats=yes"},
        {s, "--out-dir="},
    };
    for (const auto& args : bad) {
        const Result r = run(args);
        std::string joined;
        for (const auto& a : args) joined += a + " ";
        EXPECT_EQ(r.code, 2) << joined << r.err;
        EXPECT_NE(r.err.find("usage: gzrender SCRIPT"), std::string::npos) << joined << r.err;
        EXPECT_TRUE(r.out.empty()) << joined;
    }
    EXPECT_TRUE(filesIn(dir_) == (std::vector<std::string>{"ok.scene", "tri.tris"}));
}

TEST_F(Cli, RendersAndPrintsStats) {
    const std::string s = script("ok.scene", kFrame + "save a.png\nclear\nsave b.bmp\n");
    const fs::path out = dir_ / "out" / "nested"; // created on demand
    // One thread: more than the machine has makes TBB warn on stderr.
    const Result r = run({s, "--out-dir", out.string(), "--stats", "--repeat", "2", "--threads",
                          "1", "--backend=scalar"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    EXPECT_EQ(filesIn(out), (std::vector<std::string>{"a.png", "b.bmp"}));

    std::istringstream lines(r.out);
    std::vector<std::map<std::string, std::string>> stats;
    for (std::string line; std::getline(lines, line);) {
        stats.push_back(parseFlatJson(line));
        EXPECT_FALSE(stats.back().empty()) << "not a flat JSON object: " << line;
    }
    ASSERT_EQ(stats.size(), 2u) << r.out;
    for (const char* key : {"image", "width", "height", "triangles", "points", "fragments", "lit",
                            "backend", "threads", "ms_best", "ms_median"}) {
        EXPECT_EQ(stats[0].count(key), 1u) << key;
    }
    EXPECT_EQ(stats[0]["image"], (out / "a.png").string());
    EXPECT_EQ(stats[0]["width"], "32");
    EXPECT_EQ(stats[0]["height"], "16");
    EXPECT_EQ(stats[0]["triangles"], "1");
    EXPECT_EQ(stats[0]["points"], "0");
    EXPECT_GT(std::stoull(stats[0]["fragments"]), 0u);
    EXPECT_EQ(stats[0]["lit"], "0"); // no lighting
    EXPECT_EQ(stats[0]["backend"], "scalar");
    EXPECT_EQ(stats[0]["threads"], "1");
    EXPECT_LE(std::stod(stats[0]["ms_best"]), std::stod(stats[0]["ms_median"]));
    EXPECT_EQ(stats[1]["image"], (out / "b.bmp").string());
    EXPECT_EQ(stats[1]["triangles"], "0"); // stats are per frame
}

TEST_F(Cli, DefaultsWriteBesideTheScriptAndReportAllThreads) {
    const std::string s = script("sub/ok.scene", kFrame + "save a.png\n");
    fs::copy_file(dir_ / "tri.tris", dir_ / "sub" / "tri.tris");
    const Result r = run({s, "--stats"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(fs::exists(dir_ / "sub" / "a.png"));
    auto stats = parseFlatJson(r.out.substr(0, r.out.find('\n')));
    EXPECT_EQ(stats["backend"], "simd");
    EXPECT_EQ(std::stoi(stats["threads"]), int(std::max(1u, std::thread::hardware_concurrency())));
    EXPECT_EQ(run({s}).out, ""); // no --stats: quiet
}

TEST_F(Cli, ThreadCountsAreClampedToTheHardware) {
    const std::string s = script("ok.scene", kFrame + "save a.png\n");
    const int hardware = int(std::max(1u, std::thread::hardware_concurrency()));
    for (const int requested : {8}) {
        const Result r = run({s, "--stats", "--threads", std::to_string(requested)});
        ASSERT_EQ(r.code, 0) << r.err;
        EXPECT_TRUE(r.err.empty()) << r.err;
        EXPECT_EQ(std::stoi(parseFlatJson(r.out.substr(0, r.out.find('\n')))["threads"]),
                  std::min(requested, hardware))
            << requested;
    }
}

// Every --isa value: the levels this CPU runs render, the others are bad input naming the
// level. The choice reaches the kernels: the seed's perspective Gouraud teapot differs in a few
// 8-bit values between the baseline (no FMA) and AVX2, and auto renders as the best level.
TEST_F(Cli, EveryIsaValue) {
    const std::string s = script("isa.scene", "initFrameSize 320 240\n"
                                              "clearDepth -100\n"
                                              "enable DEPTH_TEST LIGHTING\n"
                                              "addLight 0 -1 0 1 0.1 0.1\n"
                                              "addLight -1 0 0 0.1 1 0.1\n"
                                              "addLight 0 0 -1 0.1 0.1 1\n"
                                              "material 0.1 0.3 0.6 3\n"
                                              "clear\n"
                                              "lookAt 3 3 3 0 0 0 0 1 0\n"
                                              "perspective 50 1.3333 1 10\n"
                                              "rotate 45 1 0 0\n"
                                              "translate 0 -1 0\n"
                                              "draw " GZ_DATA_DIR "/teapot.tris\n"
                                              "save a.ppm\n");
    std::map<std::string, std::string> images;
    for (const std::string isa : {"auto", "avx512", "avx2", "avx2x16", "baseline"}) {
        const Result r = run({s, "--isa", isa, "--out-dir", (dir_ / isa).string()});
        const bool runs = isa == "auto" || isa == "baseline" || cpuRuns(isa);
        if (!runs) {
            expectBadInput(r, "", isa == "avx512" ? "AVX-512" : "AVX2");
            continue;
        }
        ASSERT_EQ(r.code, 0) << isa << ": " << r.err;
        images[isa] = readAll(dir_ / isa / "a.ppm");
        EXPECT_GT(images[isa].size(), 320u * 240 * 3) << isa;
    }
    const std::string best = cpuRuns("avx512") ? "avx512" : cpuRuns("avx2") ? "avx2" : "baseline";
    EXPECT_TRUE(images["auto"] == images[best]) << "auto renders unlike " << best;
    if (images.count("avx2")) {
        EXPECT_TRUE(images["baseline"] != images["avx2"]) << "--isa did not reach the kernels";
        // 16 lanes from two AVX2 halves compute what 8 AVX2 lanes compute.
        EXPECT_TRUE(images["avx2x16"] == images["avx2"]) << "avx2x16 renders unlike avx2";
    }
}

TEST_F(Cli, MalformedScriptIsOneLineAndWritesNothing) {
    const std::string s = script("bad.scene", kFrame + "save a.png\ntranslate 1 2\n");
    const fs::path out = dir_ / "out";
    expectBadInput(run({s, "--out-dir", out.string()}), s + ":6: ", "expected 3 arguments");
    EXPECT_FALSE(fs::exists(out)); // nothing is created before the script parses
}

TEST_F(Cli, MalformedMeshNamesTheMeshLine) {
    write(dir_ / "broken.tris", "1\n0 0 0 0 0 1 1 1 1 1\n0 0 zero\n");
    const std::string s = script("mesh.scene", kFrame + "draw broken.tris\nsave a.png\n");
    const Result r = run({s});
    expectBadInput(r, s + ":5: ", (dir_ / "broken.tris").string() + ":3: expected a number");
    EXPECT_FALSE(fs::exists(dir_ / "a.png"));
}

TEST_F(Cli, BinaryMeshFixture) {
    const std::string s = script("nul.scene", kFrame + "draw " GZ_TEST_DATA_DIR "/nul_bytes.tris\n"
                                                       "save a.png\n");
    expectBadInput(run({s}), s + ":5: ", "nul_bytes.tris:2: expected a number");
    EXPECT_FALSE(fs::exists(dir_ / "a.png"));
}

TEST_F(Cli, MissingFiles) {
    const std::string missing = (dir_ / "nope.scene").string();
    expectBadInput(run({missing}), missing + ": ", "cannot read");
    const std::string s = script("m.scene", kFrame + "draw nope.tris\nsave a.png\n");
    expectBadInput(run({s}), s + ":5: ", "nope.tris: cannot read");
}

TEST_F(Cli, FailedSaveOrOutDir) {
    const std::string s = script("s.scene", kFrame + "save a.unknownformat\n");
    expectBadInput(run({s}), s + ":5: ", "a.unknownformat");
    write(dir_ / "afile", "x");
    const std::string ok = script("ok.scene", kFrame + "save a.png\n");
    expectBadInput(run({ok, "--out-dir", (dir_ / "afile").string()}), (dir_ / "afile").string(),
                   "cannot create");
    EXPECT_EQ(filesIn(dir_),
              (std::vector<std::string>{"afile", "ok.scene", "s.scene", "tri.tris"}));
}

TEST_F(Cli, FailingRunsDoNotClobberExistingImages) {
    const fs::path out = dir_ / "out";
    write(out / "a.png", "earlier a");
    write(out / "b.png", "earlier b");

    // Fails before its save (a parse error, then a run-time error): a.png stays as it was.
    const std::string parseError = script("p.scene", kFrame + "save a.png\nscale 1\n");
    expectBadInput(run({parseError, "--out-dir", out.string()}), parseError + ":6: ", "expected");
    const std::string runError = script("r.scene", kFrame + "popMatrix\nsave a.png\n");
    expectBadInput(run({runError, "--out-dir", out.string()}),
                   runError + ":5: ", "popMatrix on an empty matrix stack");
    EXPECT_EQ(readAll(out / "a.png"), "earlier a");

    // Saves a.png, then fails before saving b.png: a.png is the new image, b.png untouched.
    const std::string late = script("l.scene", kFrame + "save a.png\npopMatrix\nsave b.png\n");
    expectBadInput(run({late, "--out-dir", out.string()}),
                   late + ":6: ", "popMatrix on an empty matrix stack");
    const std::string a = readAll(out / "a.png");
    EXPECT_EQ(a.substr(1, 3), "PNG");
    EXPECT_EQ(readAll(out / "b.png"), "earlier b");
    EXPECT_EQ(filesIn(out), (std::vector<std::string>{"a.png", "b.png"})); // no temporaries left
}

// --- Mesh files through assimp (Debian's assimp-testmodels) ---------------------------------

const fs::path kModels = "/usr/share/assimp/models";

// The RGB of pixel (x, y) of a binary PPM file, or {-1, -1, -1}.
std::array<int, 3> ppmPixel(const fs::path& p, int x, int y) {
    std::ifstream in(p, std::ios::binary);
    std::string magic;
    int w = 0, h = 0, max = 0;
    in >> magic >> w >> h >> max;
    in.get();
    if (magic != "P6" || max != 255 || x >= w || y >= h) return {-1, -1, -1};
    in.seekg(std::streamoff(3) * (y * w + x), std::ios::cur);
    std::array<int, 3> rgb;
    for (int& c : rgb) c = in.get();
    return rgb;
}

class CliModels : public Cli {
  protected:
    void SetUp() override {
        Cli::SetUp();
        if (!IsSkipped() && !fs::exists(kModels)) GTEST_SKIP() << "no " << kModels;
    }
};

TEST_F(CliModels, ColorsFromTheFileOrTheColorCommand) {
    // triangle.stl covers the center of [-1, 1]^2 and has no colors: `color` applies.
    // float-color.ply has blue vertex colors, which win over `color`.
    const std::string s = script("m.scene", "initFrameSize 32 16\n"
                                            "orthographic -1 1 -1 1 -1 1\n"
                                            "color 1 0.5 0 1\n"
                                            "clear\n"
                                            "draw " +
                                                (kModels / "STL/triangle.stl").string() +
                                                "\n"
                                                "save stl.ppm\n"
                                                "orthographic 0 200 0 200 -1 1\n"
                                                "clear\n"
                                                "draw " +
                                                (kModels / "PLY/float-color.ply").string() +
                                                "\n"
                                                "save ply.ppm\n");
    const Result r = run({s, "--stats"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(ppmPixel(dir_ / "stl.ppm", 16, 8), (std::array<int, 3>{255, 128, 0}));
    EXPECT_EQ(ppmPixel(dir_ / "ply.ppm", 16, 11), (std::array<int, 3>{0, 0, 255}));
}

// A PLY of vertices and no faces draws as points: each one lights the pixel its window
// position falls in, with the file's color, and --stats counts points, not triangles.
TEST_F(Cli, APointCloudDrawsAsPoints) {
    const std::string s = script(
        "p.scene", "initFrameSize 4 4\n"
                   "orthographic -0.5 3.5 -0.5 3.5 -2 2\n" // object (x, y) -> pixel (x, 3 - y)
                   "clear\n"
                   "draw " GZ_TEST_DATA_DIR "/meshes/points_colors.ply\n"
                   "save p.ppm\n");
    const Result r = run({s, "--stats"});
    ASSERT_EQ(r.code, 0) << r.err;
    const auto stats = parseFlatJson(r.out.substr(0, r.out.find('\n')));
    EXPECT_EQ(stats.at("points"), "4");
    EXPECT_EQ(stats.at("triangles"), "0");
    EXPECT_EQ(stats.at("fragments"), "4");
    EXPECT_EQ(ppmPixel(dir_ / "p.ppm", 0, 3), (std::array<int, 3>{255, 0, 0}));     // (0, 0, 0)
    EXPECT_EQ(ppmPixel(dir_ / "p.ppm", 1, 3), (std::array<int, 3>{0, 255, 0}));     // (1, 0, 0)
    EXPECT_EQ(ppmPixel(dir_ / "p.ppm", 0, 2), (std::array<int, 3>{0, 0, 255}));     // (0, 1, 0)
    EXPECT_EQ(ppmPixel(dir_ / "p.ppm", 1, 2), (std::array<int, 3>{255, 255, 255})); // (1, 1, 1)
    EXPECT_EQ(ppmPixel(dir_ / "p.ppm", 2, 2), (std::array<int, 3>{0, 0, 0}));
}

TEST_F(CliModels, IndexedMeshWithMaterials) {
    const std::string s = script(
        "m.scene", kFrame + "draw " + (kModels / "OBJ/spider.obj").string() + "\nsave a.png\n");
    const Result r = run({s, "--stats"});
    ASSERT_EQ(r.code, 0) << r.err;
    // kFrame's triangle and the spider's 1368 less its 56 degenerate ones (4 materials merged).
    EXPECT_EQ(parseFlatJson(r.out.substr(0, r.out.find('\n')))["triangles"], "1313");
}

TEST_F(CliModels, PolygonsAreTriangulated) {
    // box.obj: a cube of 6 quads; cube.ply: of 6 quads as well.
    for (const char* model : {"OBJ/box.obj", "PLY/cube.ply"}) {
        const std::string s = script("m.scene", "initFrameSize 8 8\ndraw " +
                                                    (kModels / model).string() + "\nsave a.png\n");
        const Result r = run({s, "--stats"});
        ASSERT_EQ(r.code, 0) << r.err;
        EXPECT_EQ(parseFlatJson(r.out.substr(0, r.out.find('\n')))["triangles"], "12") << model;
    }
}

TEST_F(CliModels, BadModelsAreOneLineErrors) {
    const auto expectFails = [&](const fs::path& model, const std::string& what) {
        const std::string s =
            script("bad.scene", kFrame + "draw " + model.string() + "\nsave a.png\n");
        expectBadInput(run({s}), s + ":5: " + model.string(), what);
        EXPECT_FALSE(fs::exists(dir_ / "a.png"));
    };
    expectFails(kModels / "invalid/malformed.obj", ": cannot import");
    expectFails(kModels / "invalid/empty.ply", ": cannot import");
    expectFails(kModels / "OBJ/testline.obj",
                ": expected triangles or points, found only 18 lines");
    // Extensions assimp does not know are read as the seed format.
    expectFails(kModels / "invalid/readme.txt", ":2: expected an integer triangle count");
}

TEST_F(Cli, TheImporterIsFoundInAnInstalledLayout) {
    // PREFIX/bin/gzrender finds PREFIX/libexec/gz/gz_import (no GZ_IMPORTER, and no gz_import
    // next to it).
    const fs::path prefix = dir_ / "prefix";
    fs::create_directories(prefix / "bin");
    fs::create_directories(prefix / "libexec/gz");
    fs::copy_file(GZRENDER_PATH, prefix / "bin/gzrender");
    fs::copy_file(GZ_IMPORT_PATH, prefix / "libexec/gz/gz_import");
    write(dir_ / "square.obj", "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3\nf 1 3 4\n");
    const std::string s = script("m.scene", "initFrameSize 8 8\ndraw square.obj\nsave a.ppm\n");
    const std::string cmd = "env -u GZ_IMPORTER " + quote((prefix / "bin/gzrender").string()) +
                            " " + quote(s) + " --stats >" + quote((dir_ / "out.txt").string());
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    const std::string out = readAll(dir_ / "out.txt");
    EXPECT_EQ(parseFlatJson(out.substr(0, out.find('\n')))["triangles"], "2") << out;
}

TEST_F(Cli, AModelThatCrashesAssimpIsBadInput) {
    // glb_segv_null (a fuzz_mesh finding) makes assimp dereference a null pointer: gzrender
    // reports it as bad input, exit 1, and writes nothing.
    const std::string bytes =
        readAll(fs::path(GZ_TEST_DATA_DIR).parent_path() / "fuzz/corpus/mesh/glb_segv_null");
    ASSERT_FALSE(bytes.empty());
    const fs::path model = dir_ / "crash.glb";
    std::ofstream(model, std::ios::binary) << bytes.substr(1); // byte 0 is the fuzzer's
    const std::string s = script("bad.scene", kFrame + "draw crash.glb\nsave a.png\n");
    expectBadInput(run({s}), s + ":5: " + model.string(), ": cannot import: the importer");
    EXPECT_FALSE(fs::exists(dir_ / "a.png"));
}

TEST(CliJson, ParserSelfCheck) {
    EXPECT_EQ(parseFlatJson("{\"a\":1,\"b\":\"x\\\"y\"}").size(), 2u);
    EXPECT_TRUE(parseFlatJson("{\"a\":1,}").empty());
    EXPECT_TRUE(parseFlatJson("{\"a\":nan}").empty());
    EXPECT_TRUE(parseFlatJson("{\"a\":1} trailing").empty());
}

} // namespace

namespace {

// Runs gzrender under a pseudo-terminal (util-linux `script`), so stderr is a terminal.
std::string runOnTerminal(const std::string& command, const fs::path& log) {
    const std::string cmd =
        "script -qefc " + quote(command) + " " + quote(log.string()) + " >/dev/null 2>&1";
    if (std::system(cmd.c_str()) != 0) return "<script failed>";
    return readAll(log);
}

} // namespace

TEST_F(Cli, ProgressOnlyOnATerminalAndNotWithQuiet) {
    if (std::system("command -v script >/dev/null 2>&1") != 0) GTEST_SKIP() << "no `script`";
    const std::string s = script(
        "two.scene", kFrame + "draw tri.tris\nsave a.png\nclear\ndraw tri.tris\nsave b.png\n");
    const std::string base = quote(binary_) + " " + quote(s) + " --repeat 2";
    const std::string shown = runOnTerminal(base, dir_ / "tty.log");
    EXPECT_NE(shown.find("frame 2/2, rendering 3/3"), std::string::npos) << shown;
    const std::string quiet = runOnTerminal(base + " --quiet", dir_ / "quiet.log");
    EXPECT_EQ(quiet.find("frame"), std::string::npos) << quiet;
    // Not a terminal: nothing on stderr.
    const Result r = run({s, "--repeat", "2"});
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
}
