// script.cpp — scene scripts: parse the whole script, then load its meshes, then run it.
//
// Syntax: one command per line, `#` to the end of the line is a comment, blank lines are fine.
// Command names are exactly as below; enum words are upper case, with or without `GZ_`.
//   initFrameSize W H [FORMAT]     integers 1..8192; FORMAT RGBA8 (the default) or RGBA32F
//   clearColor r g b [a]           clearDepth d
//   enable|disable DEPTH_TEST|LIGHTING ...
//   shadeModel GOURAUD|PHONG       addLight dx dy dz r g b      clearLights
//   material kA kD kS s            all >= 0
//   lookAt ex ey ez cx cy cz ux uy uz
//   orthographic l r b t n f       perspective fovy aspect n f
//   loadIdentity  pushMatrix  popMatrix  translate x y z  rotate deg x y z  scale x y z
//   color r g b [a]                the color of drawn vertices whose file gives none
//   clear [COLOR_BUFFER] [DEPTH_BUFFER]    (no word: both)
//   draw PATH                      relative to the script's folder
//   save PATH                      relative to the output folder; the extension picks the format
// A path is one word, or "double quoted" to hold spaces or `#`.
#include "script/script.h"

#include "io/tris.h"
#include "pipeline/limits.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <chrono>
#include <filesystem>
#include <map>
#include <optional>
#include <span>

namespace gz::script {
namespace {

enum class Kind { Numbers, Words, Path };

struct Spec {
    std::string_view name;
    Op op;
    Kind kind;
    int minArgs, maxArgs;   // maxArgs < 0: no limit
    std::string_view usage; // argument names, for messages
};

constexpr Spec kSpecs[] = {
    {"initFrameSize", Op::InitFrameSize, Kind::Numbers, 2, 3, "W H [RGBA8|RGBA32F]"},
    {"clearColor", Op::ClearColor, Kind::Numbers, 3, 4, "r g b [a]"},
    {"clearDepth", Op::ClearDepth, Kind::Numbers, 1, 1, "d"},
    {"enable", Op::Enable, Kind::Words, 1, -1, "DEPTH_TEST|LIGHTING ..."},
    {"disable", Op::Disable, Kind::Words, 1, -1, "DEPTH_TEST|LIGHTING ..."},
    {"shadeModel", Op::ShadeModel, Kind::Words, 1, 1, "GOURAUD|PHONG"},
    {"addLight", Op::AddLight, Kind::Numbers, 6, 6, "dx dy dz r g b"},
    {"clearLights", Op::ClearLights, Kind::Numbers, 0, 0, ""},
    {"material", Op::Material, Kind::Numbers, 4, 4, "kA kD kS s"},
    {"lookAt", Op::LookAt, Kind::Numbers, 9, 9, "ex ey ez cx cy cz ux uy uz"},
    {"orthographic", Op::Orthographic, Kind::Numbers, 6, 6, "l r b t n f"},
    {"perspective", Op::Perspective, Kind::Numbers, 4, 4, "fovy aspect n f"},
    {"loadIdentity", Op::LoadIdentity, Kind::Numbers, 0, 0, ""},
    {"pushMatrix", Op::PushMatrix, Kind::Numbers, 0, 0, ""},
    {"popMatrix", Op::PopMatrix, Kind::Numbers, 0, 0, ""},
    {"translate", Op::Translate, Kind::Numbers, 3, 3, "x y z"},
    {"rotate", Op::Rotate, Kind::Numbers, 4, 4, "deg x y z"},
    {"scale", Op::Scale, Kind::Numbers, 3, 3, "x y z"},
    {"color", Op::Color, Kind::Numbers, 3, 4, "r g b [a]"},
    {"clear", Op::Clear, Kind::Words, 0, 2, "[COLOR_BUFFER] [DEPTH_BUFFER]"},
    {"draw", Op::Draw, Kind::Path, 1, 1, "PATH"},
    {"save", Op::Save, Kind::Path, 1, 1, "PATH"},
};

struct Word {
    std::string_view name;
    unsigned value;
};
constexpr Word kCapabilities[] = {{"DEPTH_TEST", GZ_DEPTH_TEST}, {"LIGHTING", GZ_LIGHTING}};
constexpr Word kShadeModels[] = {{"GOURAUD", GZ_GOURAUD}, {"PHONG", GZ_PHONG}};
constexpr Word kBuffers[] = {{"COLOR_BUFFER", GZ_COLOR_BUFFER}, {"DEPTH_BUFFER", GZ_DEPTH_BUFFER}};
constexpr Word kFormats[] = {{"RGBA8", unsigned(PixelFormat::Rgba8)},
                             {"RGBA32F", unsigned(PixelFormat::Rgba32F)}};

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

std::string lower(std::string_view s) {
    std::string out(s);
    for (char& c : out) c = char(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

// The i-th argument name in a usage string ("r g b [a]" -> "a" for i = 3).
std::string argName(std::string_view usage, size_t i) {
    size_t start = 0;
    for (; i > 0; --i) start = usage.find(' ', start) + 1;
    std::string name(usage.substr(start, usage.find(' ', start) - start));
    std::erase_if(name, [](char c) { return c == '[' || c == ']'; });
    return name;
}

std::string joinPath(const std::string& dir, const std::string& path) {
    if (dir.empty() || dir == ".") return path;
    return (std::filesystem::path(dir) / path).string();
}

// Parses one line into a Command; fail() reports "file:line: ...".
class LineParser {
  public:
    LineParser(const Script& script, int line) : script_(script), line_(line) {}

    // Returns no command for a blank or comment-only line.
    std::optional<Command> parse(std::string_view text) {
        const std::vector<std::string_view> tokens = split(text);
        if (tokens.empty()) return std::nullopt;
        const Spec& spec = findSpec(tokens[0]);
        const std::vector<std::string_view> args(tokens.begin() + 1, tokens.end());
        checkCount(spec, args.size());

        Command c;
        c.op = spec.op;
        c.line = line_;
        switch (spec.kind) {
        case Kind::Numbers:
            parseNumbers(spec, args, c);
            break;
        case Kind::Words:
            for (const std::string_view word : args) c.flags |= wordValue(spec, word);
            if (spec.op == Op::Clear && args.empty()) c.flags = GZ_COLOR_BUFFER | GZ_DEPTH_BUFFER;
            break;
        case Kind::Path:
            c.path = parsePath(spec, args[0]);
            break;
        }
        return c;
    }

  private:
    [[noreturn]] void fail(const std::string& what) const {
        throw Error(script_.file + ":" + std::to_string(line_) + ": " + what);
    }

    // Words separated by blanks, up to a `#`; a "quoted" word keeps its quotes.
    std::vector<std::string_view> split(std::string_view text) const {
        std::vector<std::string_view> tokens;
        size_t i = 0;
        while (true) {
            while (i < text.size() && isSpace(text[i])) ++i;
            if (i == text.size() || text[i] == '#') return tokens;
            const size_t start = i;
            if (text[i] == '"') {
                i = text.find('"', i + 1);
                if (i == std::string_view::npos) fail("expected a closing '\"'");
                ++i;
            } else {
                while (i < text.size() && !isSpace(text[i]) && text[i] != '#') ++i;
            }
            tokens.push_back(text.substr(start, i - start));
        }
    }

    const Spec& findSpec(std::string_view name) const {
        for (const Spec& spec : kSpecs) {
            if (spec.name == name) return spec;
        }
        for (const Spec& spec : kSpecs) {
            if (lower(spec.name) == lower(name)) {
                fail("expected a command, found " + text::describe(name) + " (did you mean '" +
                     std::string(spec.name) + "'?)");
            }
        }
        fail("expected a command, found " + text::describe(name));
    }

    void checkCount(const Spec& spec, size_t n) const {
        const auto count = [](int k) {
            return std::to_string(k) + (k == 1 ? " argument" : " arguments");
        };
        if (int(n) >= spec.minArgs && (spec.maxArgs < 0 || int(n) <= spec.maxArgs)) return;
        std::string expected;
        if (spec.maxArgs == 0) {
            expected = "no arguments";
        } else if (spec.maxArgs < 0) {
            expected = "at least " + count(spec.minArgs);
        } else if (spec.minArgs == spec.maxArgs) {
            expected = count(spec.minArgs);
        } else {
            expected = std::to_string(spec.minArgs) + " to " + count(spec.maxArgs);
        }
        const std::string usage = spec.usage.empty() ? "" : " (" + std::string(spec.usage) + ")";
        fail("expected " + expected + " for " + std::string(spec.name) + usage + ", found " +
             std::to_string(n));
    }

    void parseNumbers(const Spec& spec, const std::vector<std::string_view>& args, Command& c) {
        const auto what = [&](size_t i) {
            return argName(spec.usage, i) + " of " + std::string(spec.name);
        };
        if (spec.op == Op::InitFrameSize) { // W H [FORMAT]
            for (size_t i = 0; i < 2; ++i) c.args[i] = float(frameSize(args[i], what(i)));
            c.argCount = 2;
            c.flags = args.size() == 3 ? wordValue(spec, args[2]) : unsigned(PixelFormat::Rgba8);
            return;
        }
        for (size_t i = 0; i < args.size(); ++i) {
            switch (text::parseNumber(args[i], c.args[i])) {
            case text::NumberStatus::Ok:
                break;
            case text::NumberStatus::NotANumber:
                fail("expected a number for " + what(i) + ", found " + text::describe(args[i]));
            case text::NumberStatus::NotFinite:
                fail("expected a finite number for " + what(i) + ", found " +
                     text::describe(args[i]));
            }
        }
        c.argCount = int(args.size());
        if ((spec.op == Op::ClearColor || spec.op == Op::Color) && c.argCount == 3) {
            c.args[3] = 1.f;
            c.argCount = 4;
        }
        checkRanges(spec, c, args);
    }

    int frameSize(std::string_view token, const std::string& what) const {
        int value = 0;
        const char* end = token.data() + token.size();
        const auto [ptr, ec] = std::from_chars(token.data(), end, value);
        if (ptr != end || ec != std::errc() || value < 1 || value > limits::kMaxFrameSize) {
            fail("expected an integer 1.." + std::to_string(limits::kMaxFrameSize) + " for " +
                 what + ", found " + text::describe(token));
        }
        return value;
    }

    // What the Gz calls would reject anyway, caught before anything runs.
    void checkRanges(const Spec& spec, const Command& c,
                     const std::vector<std::string_view>& args) const {
        const float* a = c.args;
        const auto found = [&](size_t i) { return ", found " + text::describe(args[i]); };
        switch (c.op) {
        case Op::Material:
            for (size_t i = 0; i < 4; ++i) {
                if (a[i] < 0) fail("expected " + argName(spec.usage, i) + " >= 0" + found(i));
            }
            break;
        case Op::Orthographic:
            for (size_t i = 0; i < 6; i += 2) {
                if (a[i] == a[i + 1]) {
                    fail("expected " + argName(spec.usage, i) +
                         " != " + argName(spec.usage, i + 1) + found(i + 1));
                }
            }
            break;
        case Op::Perspective:
            if (!(a[0] > 0 && a[0] < 180)) fail("expected 0 < fovy < 180" + found(0));
            if (!(a[1] > 0)) fail("expected aspect > 0" + found(1));
            if (!(a[2] > 0)) fail("expected n > 0" + found(2));
            if (!(a[3] > a[2])) fail("expected f > n" + found(3));
            break;
        case Op::Rotate:
            if (a[1] == 0 && a[2] == 0 && a[3] == 0) fail("expected a non-zero axis for rotate");
            break;
        case Op::LookAt: {
            const glm::vec3 eye(a[0], a[1], a[2]), center(a[3], a[4], a[5]), up(a[6], a[7], a[8]);
            if (eye == center) fail("expected the eye and the center of lookAt to differ");
            if (glm::cross(center - eye, up) == glm::vec3(0)) {
                fail("expected an up vector for lookAt that is not parallel to the view");
            }
            break;
        }
        default:
            break;
        }
    }

    unsigned wordValue(const Spec& spec, std::string_view word) const {
        std::span<const Word> words = kCapabilities;
        if (spec.op == Op::ShadeModel) words = kShadeModels;
        if (spec.op == Op::Clear) words = kBuffers;
        if (spec.op == Op::InitFrameSize) words = kFormats;
        const std::string_view bare = word.starts_with("GZ_") ? word.substr(3) : word;
        for (const Word& w : words) {
            if (w.name == bare) return w.value;
        }
        std::string choices;
        for (size_t i = 0; i < words.size(); ++i) {
            choices += (i == 0 ? "" : i + 1 == words.size() ? " or " : ", ");
            choices += words[i].name;
        }
        fail("expected " + choices + " for " + std::string(spec.name) + ", found " +
             text::describe(word));
    }

    std::string parsePath(const Spec& spec, std::string_view token) const {
        if (token.size() >= 2 && token.front() == '"') token = token.substr(1, token.size() - 2);
        if (token.empty()) fail("expected a path for " + std::string(spec.name));
        const std::string path(token);
        if (spec.op == Op::Draw) return joinPath(script_.dir, path);
        if (std::filesystem::path(path).extension().empty()) {
            fail("expected an image path with an extension (.png, .bmp, ...) for save, found " +
                 text::describe(token));
        }
        return path;
    }

    const Script& script_;
    int line_;
};

// --- Running ------------------------------------------------------------------------------------

using Clock = std::chrono::steady_clock;

class Runner {
  public:
    Runner(const Script& script, Gz& gz, const RunOptions& options, const Host& host)
        : script_(script), gz_(gz), options_(options), host_(host),
          meshOf_(script.commands.size()) {}

    // Loads each distinct (path, default color) once, before any frame is timed.
    void loadMeshes() {
        std::map<std::pair<std::string, std::array<float, 4>>, size_t> loaded;
        std::array<float, 4> color = {1, 1, 1, 1};
        for (size_t i = 0; i < script_.commands.size(); ++i) {
            const Command& c = script_.commands[i];
            if (c.op == Op::Color) std::copy_n(c.args, 4, color.begin());
            if (c.op != Op::Draw) continue;
            const auto [it, isNew] = loaded.try_emplace({c.path, color}, meshes_.size());
            if (isNew) {
                atLine(c, [&] {
                    meshes_.push_back(
                        host_.loadMesh(c.path, glm::vec4(color[0], color[1], color[2], color[3])));
                });
            }
            meshOf_[i] = it->second;
        }
    }

    void run() {
        frames_ = size_t(std::count_if(script_.commands.begin(), script_.commands.end(),
                                       [](const Command& c) { return c.op == Op::Save; }));
        size_t frameStart = 0;
        for (size_t i = 0; i < script_.commands.size(); ++i) {
            if (script_.commands[i].op != Op::Save) continue;
            ++frame_;
            renderAndSave(frameStart, i);
            frameStart = i + 1;
        }
        execute(frameStart, script_.commands.size()); // commands after the last save
    }

  private:
    template <class F> void atLine(const Command& c, F&& f) const {
        const std::string where = script_.file + ":" + std::to_string(c.line) + ": ";
        try {
            f();
        } catch (const std::bad_alloc&) {
            throw Error(where + "out of memory");
        } catch (const std::exception& e) {
            throw Error(where + e.what());
        }
    }

    void execute(size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) {
            atLine(script_.commands[i], [&] { apply(i); });
        }
    }

    void apply(size_t i) {
        const Command& c = script_.commands[i];
        const float* a = c.args;
        switch (c.op) {
        case Op::InitFrameSize:
            gz_.initFrameSize(int(a[0]), int(a[1]), PixelFormat(c.flags));
            break;
        case Op::ClearColor:
            gz_.clearColor({a[0], a[1], a[2], a[3]});
            break;
        case Op::ClearDepth:
            gz_.clearDepth(a[0]);
            break;
        case Op::Enable:
            gz_.enable(c.flags);
            break;
        case Op::Disable:
            gz_.disable(c.flags);
            break;
        case Op::ShadeModel:
            gz_.shadeModel(GzShadeModel(c.flags));
            break;
        case Op::AddLight:
            gz_.addLight({a[0], a[1], a[2]}, {a[3], a[4], a[5]});
            break;
        case Op::ClearLights:
            gz_.clearLights();
            break;
        case Op::Material:
            gz_.material(a[0], a[1], a[2], a[3]);
            break;
        case Op::LookAt:
            gz_.lookAt({a[0], a[1], a[2]}, {a[3], a[4], a[5]}, {a[6], a[7], a[8]});
            break;
        case Op::Orthographic:
            gz_.orthographic(a[0], a[1], a[2], a[3], a[4], a[5]);
            break;
        case Op::Perspective:
            gz_.perspective(a[0], a[1], a[2], a[3]);
            break;
        case Op::LoadIdentity:
            gz_.loadIdentity();
            break;
        case Op::PushMatrix:
            gz_.pushMatrix();
            break;
        case Op::PopMatrix:
            gz_.popMatrix();
            break;
        case Op::Translate:
            gz_.translate({a[0], a[1], a[2]});
            break;
        case Op::Rotate:
            gz_.rotate(a[0], {a[1], a[2], a[3]});
            break;
        case Op::Scale:
            gz_.scale({a[0], a[1], a[2]});
            break;
        case Op::Clear:
            gz_.clear(c.flags);
            break;
        case Op::Draw:
            gz_.drawMesh(meshes_[meshOf_[i]]);
            break;
        case Op::Color: // applied when the meshes were loaded
        case Op::Save:  // the frame loop saves
            break;
        }
    }

    // Milliseconds to run commands [begin, end) and finish the rendering. The clock starts after
    // the frame's last initFrameSize: allocating a frame is set-up, not rendering.
    double render(size_t begin, size_t end, const Command& save) {
        size_t timedFrom = begin;
        for (size_t i = begin; i < end; ++i)
            if (script_.commands[i].op == Op::InitFrameSize) timedFrom = i + 1;
        execute(begin, timedFrom);
        gz_.resetStats();
        const auto start = Clock::now();
        execute(timedFrom, end);
        atLine(save, [&] { gz_.finish(); });
        return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    }

    // Frames are the commands since the previous save; repeats re-render from a snapshot of
    // the state before the frame, so every rendering does the same work.
    void renderAndSave(size_t begin, size_t saveIndex) {
        const Command& save = script_.commands[saveIndex];
        std::shared_ptr<const Gz::Snapshot> before;
        if (options_.repeat > 0) atLine(save, [&] { before = gz_.snapshot(); });

        std::vector<double> ms = {render(begin, saveIndex, save)};
        progress(1);
        SaveReport report;
        report.image = joinPath(options_.outDir.empty() ? script_.dir : options_.outDir, save.path);
        atLine(save, [&] {
            const FrameStats stats = gz_.stats();
            const Image image = gz_.toImage();
            report.width = image.width();
            report.height = image.height();
            report.triangles = stats.triangles;
            report.points = stats.points;
            report.fragments = stats.fragments;
            report.lit = stats.lit;
            host_.save(image, report.image);
        });
        for (int r = 0; r < options_.repeat; ++r) {
            atLine(save, [&] { gz_.restore(*before); });
            ms.push_back(render(begin, saveIndex, save));
            progress(r + 2);
        }

        std::sort(ms.begin(), ms.end());
        const size_t mid = ms.size() / 2;
        report.msBest = ms.front();
        report.msMedian = ms.size() % 2 ? ms[mid] : (ms[mid - 1] + ms[mid]) / 2;
        if (host_.onSave) host_.onSave(report);
    }

    void progress(int rendering) const {
        if (host_.onProgress) host_.onProgress(frame_, frames_, rendering, 1 + options_.repeat);
    }

    size_t frame_ = 0, frames_ = 0;
    const Script& script_;
    Gz& gz_;
    const RunOptions& options_;
    const Host& host_;
    std::vector<Mesh> meshes_;
    std::vector<size_t> meshOf_; // per command: its mesh in meshes_ (draws only)
};

} // namespace

Script parse(std::string_view text, const std::string& file) {
    Script script;
    script.file = file;
    script.dir = std::filesystem::path(file).parent_path().string();
    if (script.dir.empty()) script.dir = ".";
    if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3); // a UTF-8 byte order mark

    int line = 0;
    while (!text.empty()) {
        const size_t eol = std::min(text.find('\n'), text.size());
        if (auto c = LineParser(script, ++line).parse(text.substr(0, eol))) {
            script.commands.push_back(std::move(*c));
        }
        text.remove_prefix(std::min(eol + 1, text.size()));
    }
    return script;
}

Script load(const std::string& path) { return parse(text::readFile(path), path); }

void run(const Script& script, Gz& gz, const RunOptions& options, const Host& host) {
    Runner runner(script, gz, options, host);
    runner.loadMeshes();
    runner.run();
}

} // namespace gz::script
