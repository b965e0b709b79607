// tris_test.cpp — the seed's triangle format (parseTris / loadTris), its text helpers, and
// gz::Mesh's own members.
#include "tris.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include <unistd.h>

namespace gz {
namespace {

const std::string kOneTriangle = "1\n"
                                 "0 0 0  0 0 1  1 0 0 1\n"
                                 "1 0 0  0 0 1  0 1 0 1\n"
                                 "0 1 0  0 0 1  0 0 1 0.5\n";

// Runs f, which must throw a gz::Error whose message starts with `where` and contains `what`.
void expectError(const std::function<void()>& f, const std::string& where,
                 const std::string& what) {
    try {
        f();
        ADD_FAILURE() << "no error; expected " << where << " ... " << what;
    } catch (const Error& e) {
        const std::string message = e.what();
        EXPECT_EQ(message.rfind(where, 0), 0u) << message;
        EXPECT_NE(message.find(what), std::string::npos) << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << "not one line: " << message;
    }
}

void expectTrisError(const std::string& text, const std::string& where, const std::string& what) {
    expectError([&] { parseTris(text, "bad.tris"); }, where, what);
}

// A scratch file that removes itself.
struct TempFile {
    std::filesystem::path path;
    TempFile(const std::string& name, const std::string& contents)
        : path(std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_" + name)) {
        std::ofstream(path, std::ios::binary) << contents;
    }
    ~TempFile() { std::filesystem::remove(path); }
};

TEST(Tris, ParsesOneTriangle) {
    const Mesh m = parseTris(kOneTriangle, "one.tris");
    ASSERT_EQ(m.vertexCount(), 3u);
    EXPECT_EQ(m.triangleCount(), 1u);
    EXPECT_TRUE(m.indices.empty());
    EXPECT_EQ(m.x, (std::vector<float>{0, 1, 0}));
    EXPECT_EQ(m.y, (std::vector<float>{0, 0, 1}));
    EXPECT_EQ(m.nz, (std::vector<float>{1, 1, 1}));
    EXPECT_EQ(m.r, (std::vector<float>{1, 0, 0}));
    EXPECT_EQ(m.b, (std::vector<float>{0, 0, 1}));
    EXPECT_EQ(m.a, (std::vector<float>{1, 1, 0.5f}));
    m.validate();
}

TEST(Tris, AcceptsCommentsCrLfSignsExponentsAndAnyLayout) {
    const std::string text = "# a comment line\r\n"
                             "1 # count\r\n"
                             "+1e0 -2.5E-1 .5  0 0 1  1 1 1 1\r\n"
                             "1 0 0 0 0 1 1 1 1 1 1 0 0\t0 0 1 1 1 1 1 # rest on one line\r\n"
                             "# trailing comment, no newline";
    const Mesh m = parseTris(text, "ok.tris");
    ASSERT_EQ(m.vertexCount(), 3u);
    EXPECT_EQ(m.x[0], 1.f);
    EXPECT_EQ(m.y[0], -0.25f);
    EXPECT_EQ(m.z[0], 0.5f);
    EXPECT_EQ(m.x[2], 1.f);
}

TEST(Tris, ZeroTrianglesIsAnEmptyMesh) {
    EXPECT_EQ(parseTris("0\n", "empty.tris").vertexCount(), 0u);
}

TEST(Tris, TinyValuesRoundToZero) {
    std::string text = kOneTriangle;
    text.replace(2, 1, "1e-60");
    EXPECT_EQ(parseTris(text, "tiny.tris").x[0], 0.f);
}

TEST(Tris, LoadsAFile) {
    const TempFile f("load.tris", kOneTriangle);
    EXPECT_EQ(loadTris(f.path.string()).vertexCount(), 3u);
}

TEST(TrisErrors, MissingFileAndDirectory) {
    expectError([] { loadTris("/nonexistent/dir/x.tris"); },
                "/nonexistent/dir/x.tris: ", "cannot read");
    const std::string dir = std::filesystem::temp_directory_path().string();
    expectError([&] { loadTris(dir); }, dir + ": ", "cannot read");
    expectError([] { loadTris("/dev/zero"); }, "/dev/zero: ", "not a regular file or a pipe");
}

TEST(TrisErrors, EmptyOrCommentOnly) {
    expectTrisError("", "bad.tris:1: ", "expected a triangle count, found the end of the file");
    expectTrisError("# nothing\n\n", "bad.tris:1: ", "expected a triangle count");
}

TEST(TrisErrors, BadCount) {
    expectTrisError("\n\nthree\n",
                    "bad.tris:3: ", "expected an integer triangle count, found 'three'");
    expectTrisError("1.5\n", "bad.tris:1: ", "expected an integer triangle count, found '1.5'");
    expectTrisError("-2\n", "bad.tris:1: ", "expected a non-negative triangle count, found '-2'");
}

TEST(TrisErrors, AbsurdCount) {
    expectTrisError("99999999999999999999999\n",
                    "bad.tris:1: ", "expected a triangle count of at most 1431655765");
    expectTrisError("1431655766\n", "bad.tris:1: ", "expected a triangle count of at most");
}

TEST(TrisErrors, CountTheFileCannotHold) {
    // A count far beyond the file's size reserves nothing from it and ends as a truncated file.
    expectTrisError("1431655765\n1 2 3\n", "bad.tris:2: ",
                    "expected 4294967295 vertices (1431655765 triangles), found 0 and part");
    std::string twoClaimed = kOneTriangle;
    twoClaimed[0] = '2';
    expectTrisError(twoClaimed, "bad.tris:4: ", "expected 6 vertices (2 triangles), found 3");
}

TEST(TrisErrors, WordWhereANumberBelongs) {
    std::string text = kOneTriangle;
    text.replace(text.find("0 1 0 1"), 1, "zero"); // vertex 2's r, on line 3
    expectTrisError(text, "bad.tris:3: ", "expected a number for r of vertex 2, found 'zero'");
    expectTrisError("1\n0 0 0 0 0 1 1,0 0 0 1", "bad.tris:2: ", "found '1,0'");
    expectTrisError("1\n0 0 0x1", "bad.tris:2: ", "expected a number for z of vertex 1");
}

TEST(TrisErrors, NanAndInf) {
    for (const std::string bad : {"nan", "NaN", "-nan", "inf", "-Infinity", "1e39", "-1e300"}) {
        std::string text = kOneTriangle;
        text.replace(text.find("1 0 0  0 0 1"), 1, bad); // vertex 2's x, on line 3
        expectTrisError(text, "bad.tris:3: ",
                        "expected a finite number for x of vertex 2, found '" + bad + "'");
    }
}

TEST(TrisErrors, Truncated) {
    const std::string text = kOneTriangle.substr(0, kOneTriangle.find("0 1 0  0 0 1  0 0 1"));
    expectTrisError(text, "bad.tris:3: ", "expected 3 vertices (1 triangle), found 2");
    const std::string partial = kOneTriangle.substr(0, kOneTriangle.rfind(" 0 0 1 0.5"));
    expectTrisError(partial, "bad.tris:4: ", "expected 3 vertices (1 triangle), found 2 and part");
}

TEST(TrisErrors, TrailingData) {
    expectTrisError(kOneTriangle + "\n7\n",
                    "bad.tris:6: ", "expected the end of the file after 1 triangle, found '7'");
}

TEST(TrisErrors, BinaryJunk) {
    std::string text = kOneTriangle;
    text[text.find("0 1 0 1")] = '\0';
    expectTrisError(text, "bad.tris:3: ", "expected a number for r of vertex 2, found binary data");
    expectTrisError(std::string("\x7f"
                                "ELF\x02\x01\x01",
                                7),
                    "bad.tris:1: ", "expected an integer triangle count, found binary data");
    // Non-ASCII bytes are shown escaped, so the message stays one printable line.
    expectTrisError("\xff\xfe"
                    "1\n",
                    "bad.tris:1: ", "found '\\xff\\xfe1'");
}

TEST(TrisErrors, BinaryFixtureFile) {
    const std::filesystem::path fixture =
        std::filesystem::path(GZ_TEST_DATA_DIR) / "nul_bytes.tris";
    expectError([&] { loadTris(fixture.string()); }, fixture.string() + ":2: ", "binary data");
}

TEST(TrisErrors, LongTokensAreShortened) {
    const std::string word(500, 'w');
    try {
        parseTris(word, "long.tris");
        FAIL();
    } catch (const Error& e) {
        EXPECT_LT(std::string(e.what()).size(), 200u);
        EXPECT_NE(std::string(e.what()).find("...'"), std::string::npos);
    }
}

TEST(TrisText, ParseNumber) {
    float v = 0;
    EXPECT_EQ(text::parseNumber("+2", v), text::NumberStatus::Ok);
    EXPECT_EQ(v, 2.f);
    EXPECT_EQ(text::parseNumber("-0.125", v), text::NumberStatus::Ok);
    EXPECT_EQ(v, -0.125f);
    for (const char* bad : {"", "+", "+-1", "++1", "1e", "1.0f", "0x10", "- 1", "1 "}) {
        EXPECT_EQ(text::parseNumber(bad, v), text::NumberStatus::NotANumber) << bad;
    }
    for (const char* bad : {"nan", "inf", "+inf", "1e39", "-3.5e38"}) {
        EXPECT_EQ(text::parseNumber(bad, v), text::NumberStatus::NotFinite) << bad;
    }
}

TEST(MeshMembers, AddVertexFillsEveryArray) {
    Mesh m;
    m.reserve(3);
    for (int i = 0; i < 3; ++i) m.addVertex(1, 2, 3, 4, 5, 6, 7, 8, 9, float(i));
    EXPECT_EQ(m.vertexCount(), 3u);
    EXPECT_EQ(m.nz[1], 6.f);
    EXPECT_EQ(m.a[2], 2.f);
    m.validate();
}

TEST(MeshMembers, ValidateRejectsInconsistentMeshes) {
    Mesh m;
    for (int i = 0; i < 4; ++i) m.addVertex(0, 0, 0, 0, 0, 1, 1, 1, 1, 1);
    expectError([&] { m.validate(); }, "mesh: ", "multiple of 3 vertices");

    m.indices = {0, 1, 2, 3};
    expectError([&] { m.validate(); }, "mesh: ", "multiple of 3 indices");
    m.indices = {0, 1, 4};
    expectError([&] { m.validate(); }, "mesh: ", "expected indices below 4");
    m.indices = {0, 1, 3};
    m.validate();

    m.g.pop_back();
    expectError([&] { m.validate(); }, "mesh: ", "expected 4 entries in every attribute");
}

} // namespace
} // namespace gz
