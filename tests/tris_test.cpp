// tris_test.cpp — the seed's triangle format (parseTris / loadTris), its text helpers, and
// gz::Mesh's own members.
#include "io/tris.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>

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

// Chunk sizes that split even the smallest test file into several chunks (parseTris parses
// chunks in parallel; every chunk size must give the same result), and the default.
const size_t kChunkSizes[] = {1, 5, 64, TrisParse{}.chunkBytes};

Mesh parseChunked(const std::string& text, const std::string& file, size_t chunkBytes) {
    TrisParse how;
    how.chunkBytes = chunkBytes;
    return parseTris(text, file, how);
}

void expectTrisError(const std::string& text, const std::string& where, const std::string& what) {
    for (const size_t chunk : kChunkSizes) {
        SCOPED_TRACE("chunkBytes " + std::to_string(chunk));
        expectError([&] { parseChunked(text, "bad.tris", chunk); }, where, what);
    }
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

// A file of `triangles` triangles, vertex v holding v + k / 10 in field k, laid out with comments,
// blank lines, CRLFs and several vertices on some lines, as people write them.
std::string messyFile(int triangles) {
    std::string text = "# generated\n" + std::to_string(triangles) + " # count\n";
    for (int v = 0; v < 3 * triangles; ++v) {
        for (int k = 0; k < 10; ++k) text += std::to_string(v) + "." + std::to_string(k) + " ";
        text += v % 7 == 0 ? "# vertex " + std::to_string(v) + "\r\n" : v % 3 == 0 ? "\n\n" : "";
    }
    return text;
}

TEST(Tris, EveryChunkSizeReadsTheSameMesh) {
    const std::string text = messyFile(40);
    for (const size_t chunk : kChunkSizes) {
        SCOPED_TRACE("chunkBytes " + std::to_string(chunk));
        const Mesh m = parseChunked(text, "messy.tris", chunk);
        ASSERT_EQ(m.vertexCount(), 120u);
        m.validate();
        const std::vector<float>* fields[10] = {&m.x,  &m.y, &m.z, &m.nx, &m.ny,
                                                &m.nz, &m.r, &m.g, &m.b,  &m.a};
        for (int v = 0; v < 120; ++v)
            for (int k = 0; k < 10; ++k)
                ASSERT_EQ((*fields[k])[v], std::stof(std::to_string(v) + "." + std::to_string(k)))
                    << "vertex " << v << " field " << k;
    }
}

TEST(TrisErrors, LinesAndVerticesAreCountedAcrossChunks) {
    // Vertex 100's nz ("99.5" is 0-based vertex 99, field 5); its line is counted in the text.
    std::string text = messyFile(40);
    const size_t at = text.find(" 99.5 ") + 1;
    const int line = 1 + int(std::count(text.begin(), text.begin() + long(at), '\n'));
    text.replace(at, 4, "9x.5");
    expectTrisError(text, "bad.tris:" + std::to_string(line) + ": ",
                    "expected a number for nz of vertex 100, found '9x.5'");
    // Of two bad numbers, the first one in the file is reported, wherever the chunks split.
    std::string two = text;
    two.replace(two.find(" 110.1 ") + 1, 5, "inf.1");
    two.replace(two.find(" 7.2 ") + 1, 3, "nan");
    const size_t first = two.find(" nan ") + 1;
    expectTrisError(
        two,
        "bad.tris:" + std::to_string(1 + std::count(two.begin(), two.begin() + long(first), '\n')) +
            ": ",
        "expected a finite number for z of vertex 8, found 'nan'");
    // Two on neighbouring lines: in neighbouring chunks of one window at the small chunk
    // sizes, which then fail in parallel; the earlier chunk's is the error.
    std::string near = messyFile(40);
    near.replace(near.find(" 31.3 ") + 1, 4, "31?3");
    near.replace(near.find(" 30.9 ") + 1, 4, "30?9");
    const size_t nearFirst = near.find(" 30?9 ") + 1;
    expectTrisError(
        near,
        "bad.tris:" +
            std::to_string(1 + std::count(near.begin(), near.begin() + long(nearFirst), '\n')) +
            ": ",
        "expected a number for a of vertex 31, found '30?9'");
}

// Windows are announced before they are read and after they are parsed, in file order, and
// together cover everything after the count ("# generated\n100").
TEST(Tris, WindowsCoverTheFileInOrder) {
    const std::string text = messyFile(100);
    const size_t body = text.find("100") + 3;
    for (const size_t chunk : kChunkSizes) {
        SCOPED_TRACE("chunkBytes " + std::to_string(chunk));
        std::vector<std::pair<char, std::pair<size_t, size_t>>> events;
        TrisParse how;
        how.chunkBytes = chunk;
        how.reading = [&](size_t begin, size_t end) { events.push_back({'r', {begin, end}}); };
        how.parsed = [&](size_t begin, size_t end) { events.push_back({'p', {begin, end}}); };
        parseTris(text, "windows.tris", how);
        ASSERT_FALSE(events.empty());
        ASSERT_EQ(events.size() % 2, 0u);
        size_t at = body;
        for (size_t i = 0; i < events.size(); i += 2) {
            EXPECT_EQ(events[i].first, 'r');
            EXPECT_EQ(events[i + 1].first, 'p');
            EXPECT_EQ(events[i].second, events[i + 1].second);
            EXPECT_EQ(events[i].second.first, at);
            EXPECT_LT(events[i].second.first, events[i].second.second);
            at = events[i].second.second;
        }
        EXPECT_EQ(at, text.size());
        if (chunk == 1) {
            EXPECT_GT(events.size(), 2u) << "one window only: the loop is untested";
        }
    }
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

// parseNumber reads common decimals without from_chars; the values must be from_chars' own (the
// correctly rounded float), bit for bit, including halfway cases and the edges of the range.
TEST(TrisText, ParseNumberRoundsLikeFromChars) {
    std::mt19937_64 rng(7);
    // from_chars is the oracle: with parseNumber's one extension, a '+' that no sign follows.
    const auto check = [](const std::string& token) {
        std::string_view t = token;
        if (t.size() > 1 && t[0] == '+' && t[1] != '-' && t[1] != '+') t.remove_prefix(1);
        float want = 0;
        const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), want);
        float got = 0;
        const text::NumberStatus status = text::parseNumber(token, got);
        if (ptr != t.data() + t.size() || ec == std::errc::invalid_argument) {
            ASSERT_EQ(status, text::NumberStatus::NotANumber) << token;
            return;
        }
        if (ec != std::errc() || !std::isfinite(want)) return; // out of range: ParseNumber test
        ASSERT_EQ(status, text::NumberStatus::Ok) << token;
        ASSERT_EQ(std::bit_cast<uint32_t>(got), std::bit_cast<uint32_t>(want)) << token;
    };
    // Ties between two floats (2^24 + odd, and scaled down by powers of ten), FLT_MAX/MIN
    // neighbours, zeros, the edges of the fast path (19 digits, 2^53, 10^22, 3-digit exponents)
    // and shapes it must not accept.
    for (const char* t : {"16777217",
                          "16777219",
                          "33554434",
                          "33554438",
                          "1.6777217e7",
                          "0.16777217e8",
                          "167772170e-1",
                          "3.4028235e38",
                          "3.4028236e38",
                          "1.1754944e-38",
                          "1.1754942e-38",
                          "1e-45",
                          "0",
                          "-0",
                          "+0",
                          "0.0e5",
                          "-0.000",
                          "9007199254740993",
                          "9007199254740993e-10",
                          "1e22",
                          "1e-22",
                          "1e23",
                          "1234567890123456789",
                          "12345678901234567890",
                          "1e0001",
                          "1e001",
                          "5.",
                          "+5.",
                          "-.5",
                          "+.5",
                          ".",
                          "+",
                          "-",
                          "1e",
                          "5e+",
                          "1e-",
                          "1.2.3",
                          "1..2",
                          "--1",
                          "+-1",
                          "1e+-2",
                          "e5",
                          ".e1",
                          "1 ",
                          " 1",
                          "0x10",
                          "1f",
                          "nan",
                          "inf"})
        check(t);
    for (int i = 0; i < 200000; ++i) {
        const int sign = int(rng() % 6);
        std::string t = sign == 0 ? "-" : sign == 1 ? "+" : "";
        const int digits = 1 + int(rng() % 20);
        const int point = int(rng() % (digits + 2)) - 1; // -1: no point; digits: trailing point
        for (int d = 0; d < digits; ++d) {
            if (d == point) t += '.';
            t += char('0' + rng() % 10);
        }
        if (point == digits) t += '.';
        if (rng() % 3 == 0) {
            t += rng() % 2 ? 'e' : 'E';
            const int e = int(rng() % 61) - 30;
            if (e >= 0 && rng() % 2) t += '+';
            t += std::to_string(e);
        }
        check(t);
        // Halfway cases: an odd multiple of half a float ulp, written out exactly.
        const uint32_t mantissa = uint32_t(rng() % (1u << 23)) | (1u << 23);
        check(std::to_string(uint64_t(mantissa) * 2 + 1) + "e0");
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
