// seed_program_test.cpp — the seed's application written against gz/seed.h
// (engine/examples/seed_main.cpp) renders what data/seed.scene renders, file for file.
#include "cli_helpers.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using gzcli::quote;
using gzcli::readAll;

class SeedProgram : public ::testing::Test {
  protected:
    void SetUp() override { dir_ = gzcli::testFolder("gz_seed_program"); }
    void TearDown() override { fs::remove_all(dir_); }
    fs::path dir_;
};

TEST_F(SeedProgram, WritesTheSeedScenesFourImagesBitForBit) {
    const fs::path seedOut = dir_ / "seed", sceneOut = dir_ / "scene";
    fs::create_directories(seedOut);
    const gzcli::Result seed =
        gzcli::runShell(quote(GZ_SEED_EXAMPLE_PATH) + " " + quote(GZ_DATA_DIR "/teapot.tris") +
                            " " + quote(seedOut.string()),
                        dir_);
    ASSERT_EQ(seed.code, 0) << seed.err;
    const gzcli::Result scene =
        gzcli::runShell(quote(GZRENDER_PATH) + " " + quote(GZ_DATA_DIR "/seed.scene") +
                            " --out-dir " + quote(sceneOut.string()),
                        dir_);
    ASSERT_EQ(scene.code, 0) << scene.err;
    for (const char* name :
         {"GouraudTeaPot1.bmp", "GouraudTeaPot2.bmp", "PhongTeaPot1.bmp", "PhongTeaPot2.bmp"}) {
        const std::string a = readAll(seedOut / name), b = readAll(sceneOut / name);
        ASSERT_FALSE(b.empty()) << name;
        EXPECT_TRUE(a == b) << name << " differs between seed_main and seed.scene";
    }
}

TEST_F(SeedProgram, ABrokenTrisFileNamesItsLine) {
    const fs::path tris = dir_ / "Tris.txt";
    std::ofstream(tris) << "1\n0 0 0  0 0 1  1 1 1 1\n0 0 0  0 0 1  one 1 1 1\n";
    const gzcli::Result r = gzcli::runShell(quote(GZ_SEED_EXAMPLE_PATH) + " " +
                                                quote(tris.string()) + " " + quote(dir_.string()),
                                            dir_);
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(r.err, tris.string() + ":3: expected x y z nx ny nz r g b a\n");
    EXPECT_FALSE(fs::exists(dir_ / "GouraudTeaPot1.bmp"));
}

} // namespace
