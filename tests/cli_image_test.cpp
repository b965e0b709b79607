// cli_image_test.cpp — what gzrender loads to write images: the common 8-bit formats without
// OpenImageIO (or assimp), the others through the gz_image_oiio module, found beside the
// program or in an installed layout; a missing module is a one-line error that names the file
// and the format.
#include "cli_helpers.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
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

const std::vector<std::string> kBuiltin = {"a.png", "a.bmp", "a.tga", "a.jpg", "a.ppm"};

// An EXR file's bytes with its capture date blanked: OpenImageIO writes the time of the save
// (`capDate`, to the second) into the header, so two saves of one image differ when a second
// boundary falls between them.
std::string withoutCapDate(std::string exr) {
    const std::string name("capDate\0string\0", 15);
    const size_t at = exr.find(name);
    if (at == std::string::npos || at + name.size() + 4 > exr.size()) return exr;
    const size_t value = at + name.size() + 4;
    uint32_t size = 0;
    for (int i = 3; i >= 0; --i) size = size << 8 | uint8_t(exr[at + name.size() + size_t(i)]);
    for (size_t i = value; i < value + size && i < exr.size(); ++i) exr[i] = '\0';
    return exr;
}

class CliImages : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = gzcli::testFolder("gz_cli_images");
        write(dir_ / "tri.tris", kTriangle);
    }
    void TearDown() override { fs::remove_all(dir_); }

    // Runs `program` on a script of kFrame and one save per name, in an environment without
    // GZ_OIIO_MODULE plus `env` ("NAME=value ..."); stderr is kept.
    Result render(const std::vector<std::string>& saves, const std::string& env = "",
                  const std::string& program = GZRENDER_PATH) const {
        std::string text = kFrame;
        for (const std::string& s : saves) text += "save " + s + "\n";
        write(dir_ / "s.scene", text);
        return gzcli::runShell("env -u GZ_OIIO_MODULE " + env + " " + quote(program) + " " +
                                   quote((dir_ / "s.scene").string()) + " --quiet",
                               dir_);
    }

    fs::path dir_;
};

bool mentions(const std::string& text, const std::string& what) {
    return text.find(what) != std::string::npos;
}

TEST_F(CliImages, CommonFormatsLoadNeitherOpenImageIONorAssimp) {
    // The dynamic loader lists every object it loads (LD_DEBUG=files), dlopen()ed ones too.
    const Result r = render(kBuiltin, "LD_DEBUG=files");
    ASSERT_EQ(r.code, 0) << r.err;
    for (const std::string& name : kBuiltin) EXPECT_GT(fs::file_size(dir_ / name), 0u) << name;
    EXPECT_TRUE(mentions(r.err, "file=libc.so")) << "LD_DEBUG printed nothing: " << r.err;
    EXPECT_FALSE(mentions(r.err, "OpenImageIO")) << r.err;
    EXPECT_FALSE(mentions(r.err, "assimp")) << r.err;
    EXPECT_FALSE(mentions(r.err, "gz_image_oiio")) << r.err;

    // They do not even look for the module.
    const Result without = render(kBuiltin, "GZ_OIIO_MODULE=" + quote((dir_ / "none.so").string()));
    EXPECT_EQ(without.code, 0) << without.err;
}

TEST_F(CliImages, OtherFormatsLoadTheModule) {
    // The control for the test above: the same run saving an EXR loads the module (found next
    // to gzrender) and OpenImageIO.
    const Result r = render({"a.exr"}, "LD_DEBUG=files");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_GT(fs::file_size(dir_ / "a.exr"), 0u);
    EXPECT_TRUE(mentions(r.err, "gz_image_oiio")) << r.err;
    EXPECT_TRUE(mentions(r.err, "libOpenImageIO")) << r.err;
}

// The frame's format does not change an 8-bit file: the RGBA8 frame (initFrameSize's default)
// and the RGBA32F frame of one rendering write the same PNG, BMP, TGA, JPEG and PPM, byte for
// byte. Float files differ: the RGBA32F frame keeps the clear color's 1.5 and -1, the RGBA8
// frame holds 1 and 0 (its values over 255).
TEST_F(CliImages, EightBitFilesAreTheSameFromEitherFrameFormat) {
    const std::vector<std::string> formats = {"", " RGBA8", " RGBA32F"};
    std::string text;
    for (size_t f = 0; f < formats.size(); ++f) {
        text += "initFrameSize 32 16" + formats[f] +
                "\northographic -1 1 -1 1 -1 1\nclearColor 1.5 0.25 -1 0.5\nclear\n"
                "draw tri.tris\n";
        for (const std::string& name : kBuiltin) text += "save f" + std::to_string(f) + name + "\n";
        text += "save f" + std::to_string(f) + "a.exr\n";
    }
    write(dir_ / "formats.scene", text);
    const Result r = gzcli::runShell("env -u GZ_OIIO_MODULE " + quote(GZRENDER_PATH) + " " +
                                         quote((dir_ / "formats.scene").string()) + " --quiet",
                                     dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    for (const std::string& name : kBuiltin) {
        const std::string plain = readAll(dir_ / ("f0" + name));
        EXPECT_GT(plain.size(), 0u) << name;
        EXPECT_TRUE(readAll(dir_ / ("f1" + name)) == plain) << name << ": RGBA8 named or not";
        EXPECT_TRUE(readAll(dir_ / ("f2" + name)) == plain) << name << ": RGBA32F";
    }
    const std::string exr8 = withoutCapDate(readAll(dir_ / "f0a.exr"));
    EXPECT_GT(exr8.size(), 0u);
    EXPECT_NE(exr8, readAll(dir_ / "f0a.exr")) << "the capture date is found and blanked";
    EXPECT_TRUE(withoutCapDate(readAll(dir_ / "f1a.exr")) == exr8);
    EXPECT_FALSE(withoutCapDate(readAll(dir_ / "f2a.exr")) == exr8)
        << "the RGBA32F frame's EXR keeps 1.5 and -1";
}

TEST_F(CliImages, TheEnvironmentVariableNamesTheModule) {
    fs::create_directories(dir_ / "elsewhere");
    fs::copy_file(GZ_OIIO_MODULE_PATH, dir_ / "elsewhere/m.so");
    const Result r =
        render({"a.tif"}, "GZ_OIIO_MODULE=" + quote((dir_ / "elsewhere/m.so").string()));
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_GT(fs::file_size(dir_ / "a.tif"), 0u);
}

TEST_F(CliImages, AMissingModuleIsAOneLineErrorAndLeavesTheFile) {
    write(dir_ / "a.tif", "an older file\n");
    const std::string script = (dir_ / "s.scene").string();
    const std::string target = (dir_ / "a.tif").string();
    struct Case {
        std::string module, says;
    };
    write(dir_ / "not_a_library.so", "text\n");
    const std::vector<Case> cases = {
        {(dir_ / "none.so").string(), "is not a file"},
        {(dir_ / "not_a_library.so").string(), "which cannot be loaded from"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.module);
        const Result r = render({"a.tif"}, "GZ_OIIO_MODULE=" + quote(c.module));
        EXPECT_EQ(r.code, 1) << r.err;
        // "<script>:5: <out>/a.tif: cannot write .tif files: Gz writes them with OpenImageIO,
        // through its module gz_image_oiio.so, ..."
        EXPECT_EQ(r.err.rfind(script + ":5: " + target + ": cannot write .tif files:", 0), 0u)
            << r.err;
        EXPECT_TRUE(mentions(r.err, c.module)) << r.err;
        EXPECT_TRUE(mentions(r.err, c.says)) << r.err;
        EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
        EXPECT_EQ(readAll(dir_ / "a.tif"), "an older file\n");
    }
}

TEST_F(CliImages, NoModuleAnywhereIsAOneLineErrorSayingWhereItLooked) {
    // gzrender copied where no module is beside it or in ../<libdir>/gz.
    if (fs::exists(GZ_OIIO_MODULE_INSTALLED))
        GTEST_SKIP() << "a module is installed in the configured prefix";
    fs::create_directories(dir_ / "bin");
    fs::copy_file(GZRENDER_PATH, dir_ / "bin/gzrender");
    write(dir_ / "a.exr", "an older file\n");
    const Result r = render({"a.exr"}, "", (dir_ / "bin/gzrender").string());
    EXPECT_EQ(r.code, 1);
    EXPECT_TRUE(mentions(r.err, (dir_ / "a.exr").string() + ": cannot write .exr files:")) << r.err;
    EXPECT_TRUE(mentions(r.err, "which was not found (looked for " +
                                    (dir_ / "bin" / GZ_OIIO_MODULE_NAME).string() + ", "))
        << r.err;
    EXPECT_TRUE(mentions(r.err, "GZ_OIIO_MODULE")) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
    EXPECT_EQ(readAll(dir_ / "a.exr"), "an older file\n");
}

TEST_F(CliImages, TheModuleIsFoundInAnInstalledLayout) {
    // PREFIX/bin/gzrender finds PREFIX/<libdir>/gz/gz_image_oiio.so (not next to it).
    const fs::path prefix = dir_ / "prefix";
    const fs::path module = prefix / GZ_OIIO_MODULE_RELATIVE;
    fs::create_directories(prefix / "bin");
    fs::create_directories(module.parent_path());
    fs::copy_file(GZRENDER_PATH, prefix / "bin/gzrender");
    fs::copy_file(GZ_OIIO_MODULE_PATH, module);
    const Result r = render({"a.exr"}, "LD_DEBUG=files", (prefix / "bin/gzrender").string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_GT(fs::file_size(dir_ / "a.exr"), 0u);
    EXPECT_TRUE(mentions(r.err, "file=" + module.lexically_normal().string())) << r.err;
}

} // namespace
