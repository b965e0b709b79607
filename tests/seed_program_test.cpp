// seed_program_test.cpp — the seed's application written against gz/seed.h
// (engine/examples/seed_main.cpp) renders what data/seed.scene renders, file for file.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;

std::string readAll(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

std::string quote(const std::string& s) {
    std::string q = "'";
    for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

int run(const std::string& cmd) {
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

class SeedProgram : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() /
               ("gz_seed_program_" + std::to_string(::getpid()) + "_" +
                testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }
    fs::path dir_;
};

TEST_F(SeedProgram, WritesTheSeedScenesFourImagesBitForBit) {
    const fs::path seedOut = dir_ / "seed", sceneOut = dir_ / "scene";
    fs::create_directories(seedOut);
    ASSERT_EQ(run(quote(GZ_SEED_EXAMPLE_PATH) + " " + quote(GZ_DATA_DIR "/teapot.tris") + " " +
                  quote(seedOut.string()) + " 2>" + quote((dir_ / "err").string())),
              0)
        << readAll(dir_ / "err");
    ASSERT_EQ(run(quote(GZRENDER_PATH) + " " + quote(GZ_DATA_DIR "/seed.scene") + " --out-dir " +
                  quote(sceneOut.string())),
              0);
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
    const fs::path err = dir_ / "err";
    EXPECT_EQ(run(quote(GZ_SEED_EXAMPLE_PATH) + " " + quote(tris.string()) + " " +
                  quote(dir_.string()) + " 2>" + quote(err.string())),
              1);
    EXPECT_EQ(readAll(err), tris.string() + ":3: expected x y z nx ny nz r g b a\n");
    EXPECT_FALSE(fs::exists(dir_ / "GouraudTeaPot1.bmp"));
}

} // namespace
