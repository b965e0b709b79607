// script_test.cpp — scene scripts: every command and error class of the parser, and run()'s
// frames, mesh loading, error locations and repeats against the real Gz.
#include "script/script.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <functional>

#include <glm/gtc/matrix_transform.hpp>

namespace gz::script {
namespace {

Command parseOne(const std::string& line) {
    const Script s = parse(line, "one.scene");
    EXPECT_EQ(s.commands.size(), 1u) << line;
    return s.commands.empty() ? Command{} : s.commands[0];
}

std::vector<float> argsOf(const Command& c) { return {c.args, c.args + c.argCount}; }

// parse() must throw a gz::Error: one line, starting with `where`, containing `what`.
void expectParseError(const std::string& text, const std::string& where, const std::string& what) {
    try {
        parse(text, "bad.scene");
        ADD_FAILURE() << "no error for: " << text;
    } catch (const Error& e) {
        const std::string message = e.what();
        EXPECT_EQ(message.rfind(where, 0), 0u) << message;
        EXPECT_NE(message.find(what), std::string::npos) << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
}

TEST(ScriptParse, EveryNumericCommand) {
    struct Case {
        std::string line;
        Op op;
        std::vector<float> args;
    };
    const Case cases[] = {
        {"initFrameSize 320 240", Op::InitFrameSize, {320, 240}},
        {"clearColor 0.1 0.2 0.3 0.4", Op::ClearColor, {0.1f, 0.2f, 0.3f, 0.4f}},
        {"clearColor 0.1 0.2 0.3", Op::ClearColor, {0.1f, 0.2f, 0.3f, 1}},
        {"clearDepth -100", Op::ClearDepth, {-100}},
        {"addLight 0 -1 0 1 0.1 0.1", Op::AddLight, {0, -1, 0, 1, 0.1f, 0.1f}},
        {"clearLights", Op::ClearLights, {}},
        {"material 0.1 0.3 0.6 3", Op::Material, {0.1f, 0.3f, 0.6f, 3}},
        {"lookAt 10 10 10 0 0 0 0 1 0", Op::LookAt, {10, 10, 10, 0, 0, 0, 0, 1, 0}},
        {"orthographic -2.4 2.4 -1.8 1.8 1 30",
         Op::Orthographic,
         {-2.4f, 2.4f, -1.8f, 1.8f, 1, 30}},
        {"perspective 50 1.3333 1 10", Op::Perspective, {50, 1.3333f, 1, 10}},
        {"loadIdentity", Op::LoadIdentity, {}},
        {"pushMatrix", Op::PushMatrix, {}},
        {"popMatrix", Op::PopMatrix, {}},
        {"translate 0 -1 0", Op::Translate, {0, -1, 0}},
        {"rotate 45 1 0 0", Op::Rotate, {45, 1, 0, 0}},
        {"scale 1 2 +3", Op::Scale, {1, 2, 3}},
        {"color 1 0.5 0 0.25", Op::Color, {1, 0.5f, 0, 0.25f}},
        {"color 1 0.5 0", Op::Color, {1, 0.5f, 0, 1}},
    };
    for (const Case& c : cases) {
        const Command cmd = parseOne(c.line);
        EXPECT_EQ(cmd.op, c.op) << c.line;
        EXPECT_EQ(argsOf(cmd), c.args) << c.line;
        EXPECT_EQ(cmd.line, 1) << c.line;
    }
}

TEST(ScriptParse, EnumWordsWithOrWithoutPrefix) {
    EXPECT_EQ(parseOne("enable DEPTH_TEST").flags, unsigned(GZ_DEPTH_TEST));
    EXPECT_EQ(parseOne("enable GZ_LIGHTING").flags, unsigned(GZ_LIGHTING));
    EXPECT_EQ(parseOne("enable DEPTH_TEST GZ_LIGHTING").flags,
              unsigned(GZ_DEPTH_TEST | GZ_LIGHTING));
    const Command d = parseOne("disable LIGHTING");
    EXPECT_EQ(d.op, Op::Disable);
    EXPECT_EQ(d.flags, unsigned(GZ_LIGHTING));
    EXPECT_EQ(parseOne("shadeModel GOURAUD").flags, unsigned(GZ_GOURAUD));
    EXPECT_EQ(parseOne("shadeModel GZ_PHONG").flags, unsigned(GZ_PHONG));
    EXPECT_EQ(parseOne("clear").flags, unsigned(GZ_COLOR_BUFFER | GZ_DEPTH_BUFFER));
    EXPECT_EQ(parseOne("clear COLOR_BUFFER").flags, unsigned(GZ_COLOR_BUFFER));
    EXPECT_EQ(parseOne("clear GZ_DEPTH_BUFFER").flags, unsigned(GZ_DEPTH_BUFFER));
    EXPECT_EQ(parseOne("clear DEPTH_BUFFER COLOR_BUFFER").flags,
              unsigned(GZ_COLOR_BUFFER | GZ_DEPTH_BUFFER));
}

TEST(ScriptParse, CommentsBlankLinesAndLineNumbers) {
    const Script s = parse("\xEF\xBB\xBF# a scene\r\n"
                           "\n"
                           "   initFrameSize 4 2   # trailing comment\r\n"
                           "\t\n"
                           "clear#no space needed\n"
                           "save out.png",
                           "lines.scene");
    ASSERT_EQ(s.commands.size(), 3u);
    EXPECT_EQ(s.commands[0].op, Op::InitFrameSize);
    EXPECT_EQ(s.commands[0].line, 3);
    EXPECT_EQ(s.commands[1].op, Op::Clear);
    EXPECT_EQ(s.commands[1].line, 5);
    EXPECT_EQ(s.commands[2].op, Op::Save);
    EXPECT_EQ(s.commands[2].line, 6);
    EXPECT_EQ(s.file, "lines.scene");
    EXPECT_EQ(s.dir, ".");
}

TEST(ScriptParse, Paths) {
    const Script s = parse("draw teapot.tris\n"
                           "draw \"my models/pot#1.tris\"\n"
                           "draw /abs/pot.tris\n"
                           "save images/Out.bmp\n",
                           "scenes/a.scene");
    ASSERT_EQ(s.commands.size(), 4u);
    EXPECT_EQ(s.dir, "scenes");
    EXPECT_EQ(s.commands[0].path, "scenes/teapot.tris"); // draw: against the script's folder
    EXPECT_EQ(s.commands[1].path, "scenes/my models/pot#1.tris");
    EXPECT_EQ(s.commands[2].path, "/abs/pot.tris");
    EXPECT_EQ(s.commands[3].path, "images/Out.bmp"); // save: as written
    EXPECT_EQ(parseOne("draw teapot.tris").path, "teapot.tris");
}

TEST(ScriptErrors, UnknownCommand) {
    expectParseError("clear\n\nfrobnicate 1 2\n",
                     "bad.scene:3: ", "expected a command, found 'frobnicate'");
    expectParseError("initframesize 1 1", "bad.scene:1: ", "(did you mean 'initFrameSize'?)");
    expectParseError("\"quoted\"", "bad.scene:1: ", "expected a command");
}

TEST(ScriptErrors, WrongArgumentCount) {
    expectParseError("translate 1 2",
                     "bad.scene:1: ", "expected 3 arguments for translate (x y z), found 2");
    expectParseError("clear\ntranslate 1 2 3 4",
                     "bad.scene:2: ", "expected 3 arguments for translate (x y z), found 4");
    expectParseError("clearColor 1 1", "bad.scene:1: ",
                     "expected 3 to 4 arguments for clearColor (r g b [a]), found 2");
    expectParseError("clearLights now",
                     "bad.scene:1: ", "expected no arguments for clearLights, found 1");
    expectParseError("enable", "bad.scene:1: ", "expected at least 1 argument for enable");
    expectParseError("clear COLOR_BUFFER DEPTH_BUFFER COLOR_BUFFER",
                     "bad.scene:1: ", "expected 0 to 2 arguments for clear");
    expectParseError("draw", "bad.scene:1: ", "expected 1 argument for draw (PATH), found 0");
    expectParseError("draw a.tris b.tris", "bad.scene:1: ", "expected 1 argument for draw");
    expectParseError("save", "bad.scene:1: ", "expected 1 argument for save");
}

TEST(ScriptErrors, WordWhereANumberBelongs) {
    expectParseError("\nrotate 45 x 0 0",
                     "bad.scene:2: ", "expected a number for x of rotate, found 'x'");
    expectParseError("clearColor 0 0 0 one",
                     "bad.scene:1: ", "expected a number for a of clearColor");
    expectParseError("clearDepth -1e", "bad.scene:1: ", "expected a number for d of clearDepth");
    expectParseError("scale 1,2 1 1", "bad.scene:1: ", "found '1,2'");
}

TEST(ScriptErrors, NanAndInf) {
    expectParseError("translate 0 nan 0",
                     "bad.scene:1: ", "expected a finite number for y of translate, found 'nan'");
    expectParseError("clearDepth -inf", "bad.scene:1: ", "expected a finite number");
    expectParseError("scale 1e39 1 1", "bad.scene:1: ", "expected a finite number");
}

TEST(ScriptErrors, UnknownEnumWord) {
    expectParseError("enable DEPTH_TEST FOG",
                     "bad.scene:1: ", "expected DEPTH_TEST or LIGHTING for enable, found 'FOG'");
    expectParseError("enable lighting", "bad.scene:1: ", "found 'lighting'");
    expectParseError("shadeModel FLAT",
                     "bad.scene:1: ", "expected GOURAUD or PHONG for shadeModel, found 'FLAT'");
    expectParseError("clear STENCIL_BUFFER",
                     "bad.scene:1: ", "expected COLOR_BUFFER or DEPTH_BUFFER for clear");
    expectParseError("shadeModel GZ_", "bad.scene:1: ", "found 'GZ_'");
}

TEST(ScriptErrors, FrameSizeMustBeAnIntegerInRange) {
    for (const std::string bad : {"0", "8193", "320.5", "-1", "3e2", "big", "99999999999"}) {
        expectParseError("initFrameSize " + bad + " 240", "bad.scene:1: ",
                         "expected an integer 1..8192 for W of initFrameSize, found '" + bad + "'");
    }
    expectParseError("initFrameSize 320 0", "bad.scene:1: ", "for H of initFrameSize");
    EXPECT_EQ(argsOf(parseOne("initFrameSize 8192 1")), (std::vector<float>{8192, 1}));
}

// initFrameSize W H [RGBA8|RGBA32F]: the frame's pixel format, RGBA8 without the word; enum words
// take an optional GZ_ as the others do.
TEST(ScriptParse, InitFrameSizeTakesAPixelFormat) {
    const Command plain = parseOne("initFrameSize 320 240");
    EXPECT_EQ(plain.flags, unsigned(PixelFormat::Rgba8));
    const Command floats = parseOne("initFrameSize 320 240 RGBA32F");
    EXPECT_EQ(floats.op, Op::InitFrameSize);
    EXPECT_EQ(argsOf(floats), (std::vector<float>{320, 240}));
    EXPECT_EQ(floats.flags, unsigned(PixelFormat::Rgba32F));
    EXPECT_EQ(parseOne("initFrameSize 1 2 RGBA8").flags, unsigned(PixelFormat::Rgba8));
    EXPECT_EQ(parseOne("initFrameSize 1 2   GZ_RGBA32F  # floats").flags,
              unsigned(PixelFormat::Rgba32F));
}

TEST(ScriptErrors, AnUnknownPixelFormatNamesTheLine) {
    expectParseError("clear\n\ninitFrameSize 4 4 RGBA16F", "bad.scene:3: ",
                     "expected RGBA8 or RGBA32F for initFrameSize, found 'RGBA16F'");
    expectParseError("initFrameSize 4 4 rgba8", "bad.scene:1: ", "found 'rgba8'");
    expectParseError("initFrameSize 4 4 8", "bad.scene:1: ", "found '8'");
    expectParseError("initFrameSize 4 4 RGBA8 RGBA8", "bad.scene:1: ",
                     "expected 2 to 3 arguments for initFrameSize (W H [RGBA8|RGBA32F]), found 4");
    expectParseError("initFrameSize 4 RGBA8", "bad.scene:1: ",
                     "expected an integer 1..8192 for H of initFrameSize, found 'RGBA8'");
}

TEST(ScriptErrors, RangesCheckedAtParseTime) {
    expectParseError("material 0.1 -0.3 0.6 3", "bad.scene:1: ", "expected kD >= 0, found '-0.3'");
    expectParseError("material 0.1 0.3 0.6 -1", "bad.scene:1: ", "expected s >= 0");
    expectParseError("perspective 0 1 1 10", "bad.scene:1: ", "expected 0 < fovy < 180");
    expectParseError("perspective 180 1 1 10", "bad.scene:1: ", "expected 0 < fovy < 180");
    expectParseError("perspective 50 0 1 10", "bad.scene:1: ", "expected aspect > 0");
    expectParseError("perspective 50 1 0 10", "bad.scene:1: ", "expected n > 0");
    expectParseError("perspective 50 1 10 10", "bad.scene:1: ", "expected f > n");
    expectParseError("orthographic 1 1 -1 1 1 30", "bad.scene:1: ", "expected l != r");
    expectParseError("orthographic -1 1 -1 1 5 5", "bad.scene:1: ", "expected n != f");
    expectParseError("rotate 45 0 0 0", "bad.scene:1: ", "expected a non-zero axis");
    expectParseError("lookAt 1 1 1 1 1 1 0 1 0",
                     "bad.scene:1: ", "expected the eye and the center");
    expectParseError("lookAt 0 5 0 0 0 0 0 1 0", "bad.scene:1: ", "expected an up vector");
    // Mirroring orthographic volumes are legal.
    EXPECT_EQ(parseOne("orthographic 1 -1 1 -1 30 1").op, Op::Orthographic);
}

TEST(ScriptErrors, Paths) {
    expectParseError("draw \"unterminated.tris", "bad.scene:1: ", "expected a closing '\"'");
    expectParseError("draw \"\"", "bad.scene:1: ", "expected a path for draw");
    expectParseError("save image", "bad.scene:1: ",
                     "expected an image path with an extension (.png, .bmp, ...) for save");
}

TEST(ScriptErrors, BinaryJunk) {
    expectParseError(std::string("clear\n\0\0\x01\x02", 10),
                     "bad.scene:2: ", "expected a command, found binary data");
    expectParseError(std::string("translate 1 \x01 1"), "bad.scene:1: ", "found binary data");
}

TEST(ScriptErrors, MissingFile) {
    try {
        load("/nonexistent/x.scene");
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()).rfind("/nonexistent/x.scene: cannot read", 0), 0u);
    }
}

TEST(ScriptErrors, FixtureFile) {
    const std::string fixture = std::string(GZ_TEST_DATA_DIR) + "/bad_command.scene";
    try {
        load(fixture);
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()).rfind(fixture + ":5: expected a command", 0), 0u)
            << e.what();
    }
}

// --- run() against the real Gz --------------------------------------------------------------

Mesh triangle(float alpha = 1) {
    Mesh m;
    m.addVertex(-1, -1, 0, 0, 0, 1, 1, 1, 1, alpha);
    m.addVertex(1, -1, 0, 0, 0, 1, 1, 1, 1, alpha);
    m.addVertex(0, 1, 0, 0, 0, 1, 1, 1, 1, alpha);
    return m;
}

// A host that records what run() asks of it.
struct Recorder {
    std::vector<std::pair<std::string, glm::vec4>> loads;
    std::vector<std::string> saves;
    std::vector<SaveReport> reports;
    std::vector<Image> images;
    Host host() {
        return {[this](const std::string& path, const glm::vec4& color) {
                    loads.emplace_back(path, color);
                    if (path.find("missing") != std::string::npos) {
                        throw Error(path + ": cannot read: No such file or directory");
                    }
                    return triangle(color.a);
                },
                [this](const Image& image, const std::string& path) {
                    saves.push_back(path);
                    images.push_back(image);
                },
                [this](const SaveReport& r) { reports.push_back(r); },
                {}};
    }
};

// run() must throw a gz::Error starting with `where` and containing `what`.
void expectRunError(const std::string& text, const std::string& where, const std::string& what,
                    Recorder& recorder) {
    Gz gz;
    try {
        run(parse(text, "run.scene"), gz, {}, recorder.host());
        ADD_FAILURE() << "no error for: " << text;
    } catch (const Error& e) {
        const std::string message = e.what();
        EXPECT_EQ(message.rfind(where, 0), 0u) << message;
        EXPECT_NE(message.find(what), std::string::npos) << message;
    }
}

const std::string kFrame = "initFrameSize 16 8\n"
                           "orthographic -1 1 -1 1 -1 1\n"
                           "clear\n"
                           "draw tri.tris\n";

TEST(ScriptRun, DrawBeforeInitFrameSizeNamesTheLine) {
    Recorder rec;
    expectRunError("orthographic -1 1 -1 1 -1 1\n\ndraw tri.tris\n",
                   "run.scene:3: ", "draw before initFrameSize", rec);
}

TEST(ScriptRun, PopMatrixOnAnEmptyStackNamesTheLine) {
    Recorder rec;
    expectRunError(kFrame + "pushMatrix\npopMatrix\npopMatrix\n",
                   "run.scene:7: ", "popMatrix on an empty matrix stack", rec);
}

TEST(ScriptRun, MeshErrorsNameTheDrawAndComeBeforeAnyFrame) {
    Recorder rec;
    expectRunError(kFrame + "save a.png\ndraw missing.tris\n",
                   "run.scene:6: ", "missing.tris: cannot read", rec);
    EXPECT_TRUE(rec.saves.empty()); // meshes load before the first frame runs
}

TEST(ScriptRun, LaterErrorsComeAfterEarlierSaves) {
    Recorder rec;
    expectRunError(kFrame + "save a.png\npopMatrix\n",
                   "run.scene:6: ", "popMatrix on an empty matrix stack", rec);
    EXPECT_EQ(rec.saves, (std::vector<std::string>{"a.png"}));
}

TEST(ScriptRun, LoadsEachPathAndColorOnceWithTheColorInEffect) {
    Recorder rec;
    Gz gz;
    run(parse(kFrame + "draw tri.tris\n"
                       "color 1 0 0 0.5\n"
                       "draw tri.tris\n"
                       "draw other.tris\n"
                       "color 1 0 0 0.5\n"
                       "draw tri.tris\n",
              "scenes/run.scene"),
        gz, {}, rec.host());
    ASSERT_EQ(rec.loads.size(), 3u);
    EXPECT_EQ(rec.loads[0].first, "scenes/tri.tris");
    EXPECT_EQ(rec.loads[0].second, glm::vec4(1));
    EXPECT_EQ(rec.loads[1].first, "scenes/tri.tris");
    EXPECT_EQ(rec.loads[1].second, glm::vec4(1, 0, 0, 0.5f));
    EXPECT_EQ(rec.loads[2].first, "scenes/other.tris");
    EXPECT_EQ(rec.loads[2].second, glm::vec4(1, 0, 0, 0.5f));
}

TEST(ScriptRun, SavesIntoTheOutputFolderAndReportsEachFrame) {
    Recorder rec;
    Gz gz;
    const Script s = parse(kFrame + "save one.bmp\n"
                                    "clear\ndraw tri.tris\ndraw tri.tris\n"
                                    "save sub/two.png\n",
                           "scenes/run.scene");
    run(s, gz, {}, rec.host());
    EXPECT_EQ(rec.saves, (std::vector<std::string>{"scenes/one.bmp", "scenes/sub/two.png"}));

    Recorder out;
    Gz gz2;
    RunOptions toOut;
    toOut.outDir = "/tmp/out";
    run(s, gz2, toOut, out.host());
    EXPECT_EQ(out.saves, (std::vector<std::string>{"/tmp/out/one.bmp", "/tmp/out/sub/two.png"}));
    ASSERT_EQ(out.reports.size(), 2u);
    EXPECT_EQ(out.reports[0].image, "/tmp/out/one.bmp");
    EXPECT_EQ(out.reports[0].width, 16);
    EXPECT_EQ(out.reports[0].height, 8);
    // Stats are per frame: the second frame drew two triangles.
    EXPECT_EQ(out.reports[0].triangles, 1u);
    EXPECT_EQ(out.reports[1].triangles, 2u);
    EXPECT_GT(out.reports[0].fragments, 0u);
    EXPECT_EQ(out.images[0].width(), 16);
}

// Each frame's image is in the format its initFrameSize names (RGBA8 without one); the RGBA8
// image of a rendering is its RGBA32F image through toUnorm8.
TEST(ScriptRun, SavedImagesAreInTheFramesFormat) {
    const std::string draw = "orthographic -1 1 -1 1 -1 1\nclearColor 1.5 -0.5 0.3\nclear\n"
                             "draw tri.tris\nsave a.png\n";
    Recorder rec;
    Gz gz;
    run(parse("initFrameSize 16 8 RGBA32F\n" + draw + "initFrameSize 16 8\n" + draw +
                  "initFrameSize 16 8 RGBA8\n" + draw,
              "run.scene"),
        gz, {}, rec.host());
    ASSERT_EQ(rec.images.size(), 3u);
    EXPECT_EQ(rec.images[0].format(), PixelFormat::Rgba32F);
    EXPECT_EQ(rec.images[1].format(), PixelFormat::Rgba8);
    EXPECT_EQ(rec.images[2].format(), PixelFormat::Rgba8);
    EXPECT_EQ(rec.images[0].pixel(0, 0)[0], 1.5f); // the clear color, unclamped
    EXPECT_EQ(rec.images[1].bytes(), rec.images[0].toRgba8());
    EXPECT_EQ(rec.images[2].bytes(), rec.images[0].toRgba8());
    EXPECT_GT(rec.reports[0].fragments, 0u);
}

// Repeats re-render each frame from a snapshot of the state before it. Each frame moves the
// model (translate 0.25 0 0, after an initFrameSize or clear that keeps the model matrix): were
// a repeat to start from the state after the previous rendering, the moves would add up, the
// second frame's triangle would be drawn elsewhere and the model matrix would end past 0.5.
// The times reported are the best and median of the renderings: each rendering lies between two
// progress reports (or the start of run() and the first), so the best is above 0 and at most the
// shortest of those intervals, and the median at most their median.
TEST(ScriptRun, RepeatReRendersEachFrameAndSavesOnce) {
    Recorder once, repeated;
    const Script s = parse(kFrame + "translate 0.25 0 0\ndraw tri.tris\nsave one.png\n"
                                    "clear\ntranslate 0.25 0 0\ndraw tri.tris\nsave two.png\n",
                           "run.scene");
    Gz a, b;
    run(s, a, {}, once.host());
    RunOptions repeat;
    repeat.repeat = 4;
    Host host = repeated.host();
    using Clock = std::chrono::steady_clock;
    std::vector<std::vector<double>> intervals(2); // per frame, ms between progress reports
    auto last = Clock::now();
    int reports = 0;
    host.onProgress = [&](size_t frame, size_t frames, int rendering, int renderings) {
        const auto now = Clock::now();
        EXPECT_EQ(frames, 2u);
        EXPECT_EQ(renderings, 5);
        EXPECT_EQ(rendering, reports % 5 + 1);
        EXPECT_EQ(frame, size_t(reports / 5 + 1));
        intervals[frame - 1].push_back(
            std::chrono::duration<double, std::milli>(now - last).count());
        last = now;
        ++reports;
    };
    run(s, b, repeat, host);
    EXPECT_EQ(reports, 10);
    EXPECT_EQ(repeated.saves, once.saves);
    ASSERT_EQ(repeated.reports.size(), 2u);
    for (size_t i = 0; i < 2; ++i) {
        const SaveReport& r = repeated.reports[i];
        ASSERT_EQ(intervals[i].size(), 5u);
        std::vector<double> sorted = intervals[i];
        std::sort(sorted.begin(), sorted.end());
        EXPECT_GT(r.msBest, 0);
        EXPECT_LE(r.msBest, sorted.front() + 1e-6) << "frame " << i + 1;
        EXPECT_LE(r.msBest, r.msMedian);
        EXPECT_LE(r.msMedian, sorted[2] + 1e-6) << "frame " << i + 1;
        // Stats come from the first rendering, which the repeats do not change.
        EXPECT_EQ(r.triangles, once.reports[i].triangles);
        EXPECT_EQ(r.fragments, once.reports[i].fragments);
        EXPECT_EQ(repeated.images[i].bytes(), once.images[i].bytes()); // RGBA8: the default
    }
    // The second frame's triangle lies 0.5 to the right of where it was drawn untranslated.
    EXPECT_NE(once.images[0].bytes(), once.images[1].bytes());
    const glm::dmat4 moved = glm::translate(glm::dmat4(1.0), glm::dvec3(0.5, 0, 0));
    EXPECT_EQ(a.modelMatrix(), moved);
    EXPECT_EQ(b.modelMatrix(), moved);
}

} // namespace
} // namespace gz::script
