// gzrender — renders a scene script to image files.
//
// Exit codes: 0 success; 1 bad input or I/O (one line on stderr: "file:line: expected ...");
// 2 usage error (a message and the usage line on stderr). What a mesh import dropped or changed
// is told on stderr as "warning: PATH: ..." lines (gz::io::ImportWarning), even with --quiet.
#include "script/json_string.h"
#include "script/script.h"
#include <gz/mesh_io.h>

#include <gz/gz.h>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>

#include <unistd.h>

namespace {

constexpr const char* kUsage =
    "usage: gzrender SCRIPT [--backend simd|scalar] [--threads N] [--out-dir DIR] [--repeat N] "
    "[--stats] [--quiet] [--isa auto|avx512|avx2|avx2x16|baseline]\n";

constexpr const char* kHelp =
    "Renders a Gz scene script; each `save` in it writes an image.\n"
    "\n"
    "  --backend simd|scalar     the 8-lane kernels (default) or their scalar twin\n"
    "  --threads N               shading threads; 0 = all hardware threads (default)\n"
    "  --out-dir DIR             where `save` writes (default: the script's folder; created)\n"
    "  --repeat N                render each saved frame N more times, for timing\n"
    "  --stats                   print one JSON object per saved image to stdout\n"
    "  --quiet                   no progress on stderr (shown only when stderr is a terminal,\n"
    "                            for scripts with several saves or with --repeat); warnings\n"
    "                            of what a mesh import dropped or changed still show\n"
    "  --isa auto|avx512|avx2|avx2x16|baseline\n"
    "                            the kernels' instruction set (default: the best this CPU runs;\n"
    "                            avx2x16: the 16-lane kernels from two AVX2 halves, for tests)\n"
    "  --help                    this text\n"
    "\n"
    "Exit status: 0 success, 1 bad input or I/O error, 2 usage error.\n";

struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct Cli {
    bool help = false;
    std::string script;
    gz::Options gz;
    std::string outDir;
    int repeat = 0;
    bool stats = false;
    bool quiet = false;
};

int parseInt(const std::string& flag, const std::string& value, int lo, int hi) {
    int n = 0;
    const char* end = value.data() + value.size();
    const auto [ptr, ec] = std::from_chars(value.data(), end, n);
    if (value.empty() || ptr != end || ec != std::errc() || n < lo || n > hi) {
        throw UsageError(flag + " expects an integer " + std::to_string(lo) + ".." +
                         std::to_string(hi) + ", found '" + value + "'");
    }
    return n;
}

Cli parseArgs(int argc, char** argv) {
    Cli cli;
    bool positionalOnly = false;
    for (int i = 1; i < argc; ++i) {
        std::string arg = argv[i];
        if (positionalOnly || arg.empty() || arg[0] != '-' || arg == "-") {
            if (!cli.script.empty())
                throw UsageError("one script expected, found '" + arg + "' too");
            cli.script = arg;
            continue;
        }
        if (arg == "--") {
            positionalOnly = true;
            continue;
        }
        // "--flag value" or "--flag=value".
        std::string value;
        bool hasValue = false;
        if (const size_t eq = arg.find('='); eq != std::string::npos) {
            value = arg.substr(eq + 1);
            arg.resize(eq);
            hasValue = true;
        }
        const auto takeValue = [&]() -> const std::string& {
            if (!hasValue) {
                if (i + 1 >= argc) throw UsageError(arg + " expects a value");
                value = argv[++i];
            }
            return value;
        };
        const auto noValue = [&] {
            if (hasValue) throw UsageError(arg + " takes no value");
        };

        if (arg == "--help" || arg == "-h") {
            noValue();
            cli.help = true;
        } else if (arg == "--stats") {
            noValue();
            cli.stats = true;
        } else if (arg == "--quiet") {
            noValue();
            cli.quiet = true;
        } else if (arg == "--backend") {
            const std::string& v = takeValue();
            if (v == "simd")
                cli.gz.backend = gz::Backend::Simd;
            else if (v == "scalar")
                cli.gz.backend = gz::Backend::Scalar;
            else
                throw UsageError("--backend expects simd or scalar, found '" + v + "'");
        } else if (arg == "--isa") {
            const std::string& v = takeValue();
            if (v == "auto")
                cli.gz.isa = gz::Isa::Auto;
            else if (v == "avx512")
                cli.gz.isa = gz::Isa::Avx512;
            else if (v == "avx2")
                cli.gz.isa = gz::Isa::Avx2;
            else if (v == "baseline")
                cli.gz.isa = gz::Isa::Baseline;
            else if (v == "avx2x16")
                cli.gz.isa = gz::Isa::Avx2x16;
            else
                throw UsageError("--isa expects auto, avx512, avx2, avx2x16 or baseline, found '" +
                                 v + "'");
        } else if (arg == "--threads") {
            cli.gz.threads = parseInt(arg, takeValue(), 0, 1024);
        } else if (arg == "--repeat") {
            cli.repeat = parseInt(arg, takeValue(), 0, 100000);
        } else if (arg == "--out-dir") {
            cli.outDir = takeValue();
            if (cli.outDir.empty()) throw UsageError("--out-dir expects a folder");
        } else {
            throw UsageError("unknown option '" + arg + "'");
        }
    }
    if (!cli.help && cli.script.empty()) throw UsageError("a script expected");
    return cli;
}

void printStats(const gz::script::SaveReport& r, const char* backend, int threads) {
    std::printf(
        "{\"image\":%s,\"width\":%d,\"height\":%d,\"triangles\":%llu,\"points\":%llu,"
        "\"fragments\":%llu,"
        "\"lit\":%llu,\"backend\":\"%s\",\"threads\":%d,\"ms_best\":%.3f,\"ms_median\":%.3f}\n",
        gz::jsonString(r.image).c_str(), r.width, r.height, (unsigned long long)r.triangles,
        (unsigned long long)r.points, (unsigned long long)r.fragments, (unsigned long long)r.lit,
        backend, threads, r.msBest, r.msMedian);
    std::fflush(stdout);
}

// Progress on stderr, rewritten in place: only for a person watching a terminal.
class Progress {
  public:
    explicit Progress(bool enabled) : enabled_(enabled) {}
    ~Progress() { done(); }
    void update(size_t frame, size_t frames, int rendering, int renderings) {
        if (!enabled_) return;
        std::fprintf(stderr, "\rgzrender: frame %zu/%zu, rendering %d/%d ", frame, frames,
                     rendering, renderings);
        std::fflush(stderr);
        shown_ = true;
    }
    // Ends the progress line, so what follows (an error) starts on a line of its own.
    void done() {
        if (shown_) std::fputc('\n', stderr);
        shown_ = false;
    }

  private:
    bool enabled_;
    bool shown_ = false;
};

int render(const Cli& cli) {
    // The whole script parses before anything is created or written.
    const gz::script::Script script = gz::script::load(cli.script);
    if (!cli.outDir.empty()) {
        std::error_code ec;
        std::filesystem::create_directories(cli.outDir, ec);
        if (ec) throw gz::Error(cli.outDir + ": cannot create the folder: " + ec.message());
    }

    gz::Gz gz(cli.gz);
    const int threads = gz.threads();
    const char* backend = gz::backendName(gz.backend());

    gz::script::Host host;
    // What an import dropped or changed: "warning: PATH: 1 face dropped (index out of range)",
    // with the path as loadMesh got it (resolved against the script's folder, as in errors),
    // once per file (one drawn in several colors is loaded once per color). Not progress:
    // --quiet keeps them.
    std::set<std::string> warned;
    host.loadMesh = [&warned](const std::string& path, const glm::vec4& color) {
        gz::io::ImportOptions options;
        if (warned.insert(path).second) {
            options.onWarning = [&path](const gz::io::ImportWarning& w) {
                std::fprintf(stderr, "warning: %s: %s\n", path.c_str(), w.text().c_str());
            };
        }
        return gz::io::loadMesh(path, color, options);
    };
    host.save = [](const gz::Image& image, const std::string& path) { image.save(path); };
    if (cli.stats) {
        host.onSave = [&](const gz::script::SaveReport& r) { printStats(r, backend, threads); };
    }
    const size_t saves =
        size_t(std::count_if(script.commands.begin(), script.commands.end(),
                             [](const auto& c) { return c.op == gz::script::Op::Save; }));
    Progress progress(!cli.quiet && isatty(STDERR_FILENO) && (saves > 1 || cli.repeat > 0));
    host.onProgress = [&](size_t frame, size_t frames, int rendering, int renderings) {
        progress.update(frame, frames, rendering, renderings);
    };
    gz::script::RunOptions options;
    options.outDir = cli.outDir;
    options.repeat = cli.repeat;
    gz::script::run(script, gz, options, host);
    return 0;
}

// Error messages are one line, whatever a library put in them.
void printError(std::string message) {
    for (char& c : message) {
        if (c == '\n' || c == '\r') c = ' ';
    }
    std::cerr << message << '\n';
}

} // namespace

int main(int argc, char** argv) {
    Cli cli;
    try {
        cli = parseArgs(argc, argv);
    } catch (const UsageError& e) {
        std::cerr << "gzrender: " << e.what() << '\n' << kUsage;
        return 2;
    }
    if (cli.help) {
        std::cout << kUsage << '\n' << kHelp;
        return 0;
    }
    try {
        return render(cli);
    } catch (const std::bad_alloc&) {
        printError("gzrender: out of memory");
    } catch (const std::exception& e) {
        printError(e.what());
    } catch (...) {
        printError("gzrender: unknown error");
    }
    return 1;
}
