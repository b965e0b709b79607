// cli_helpers.h — what the tests of programs (gz_cli_test) share: files, shell quoting, running a
// command line with its output captured, and a fresh folder per test.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

namespace gzcli {

namespace fs = std::filesystem;

inline std::string readAll(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

inline void write(const fs::path& p, const std::string& text) {
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
}

// One word for sh: 'text', with every ' in it closed, escaped and reopened.
inline std::string quote(const std::string& s) {
    std::string q = "'";
    for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

struct Result {
    int code = -1; // the exit status; -1 when the program did not exit (a signal)
    std::string out, err;
    std::vector<std::string> errLines() const {
        std::vector<std::string> lines;
        std::istringstream in(err);
        for (std::string line; std::getline(in, line);) lines.push_back(line);
        return lines;
    }
};

// Runs a shell command line with its stdout and stderr captured (through files in `dir`).
inline Result runShell(const std::string& command, const fs::path& dir) {
    const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
    const std::string cmd = command + " >" + quote(out.string()) + " 2>" + quote(err.string());
    const int status = std::system(cmd.c_str());
    Result r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = readAll(out);
    r.err = readAll(err);
    fs::remove(out);
    fs::remove(err);
    return r;
}

// An empty folder of its own for the running test: PREFIX_PID_TESTNAME in the temporary folder.
inline fs::path testFolder(const std::string& prefix) {
    const fs::path dir = fs::temp_directory_path() /
                         (prefix + "_" + std::to_string(::getpid()) + "_" +
                          ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

// One triangle covering the middle of a frame with orthographic -1 1 -1 1, and such a frame.
inline const std::string kTriangle = "1\n"
                                     "-1 -1 0  0 0 1  1 0 0 1\n"
                                     " 1 -1 0  0 0 1  0 1 0 1\n"
                                     " 0  1 0  0 0 1  0 0 1 1\n";
inline const std::string kFrame = "initFrameSize 32 16\n"
                                  "orthographic -1 1 -1 1 -1 1\n"
                                  "clear\n"
                                  "draw tri.tris\n";

// A test of gzrender: a folder of its own (named by `prefix`), scripts in it, runs of the
// program with their output captured. The build passes the gzrender it built; the GZRENDER
// environment variable overrides it.
class GzrenderTest : public ::testing::Test {
  protected:
    explicit GzrenderTest(std::string prefix) : prefix_(std::move(prefix)) {}
    void SetUp() override {
        const char* bin = std::getenv("GZRENDER");
        binary_ = bin && *bin ? bin : GZRENDER_PATH;
        ASSERT_TRUE(fs::exists(binary_)) << binary_ << " not found";
        dir_ = testFolder(prefix_);
    }
    void TearDown() override {
        if (!dir_.empty()) fs::remove_all(dir_);
    }

    Result run(const std::vector<std::string>& args) const {
        std::string cmd = quote(binary_);
        for (const std::string& a : args) cmd += " " + quote(a);
        return runShell(cmd, dir_);
    }

    // A script in the test folder; returns its path.
    std::string script(const std::string& name, const std::string& text) const {
        write(dir_ / name, text);
        return (dir_ / name).string();
    }

    std::string prefix_, binary_;
    fs::path dir_;
};

} // namespace gzcli
