// tris.cpp — the seed's triangle format, the text helpers both parsers share, and gz::Mesh.
#include "tris.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

namespace gz {

// --- gz::Mesh -----------------------------------------------------------------------------------

void Mesh::reserve(size_t vertices) {
    for (auto* v : {&x, &y, &z, &nx, &ny, &nz, &r, &g, &b, &a}) v->reserve(vertices);
}

void Mesh::addVertex(float px, float py, float pz, float qx, float qy, float qz, float cr, float cg,
                     float cb, float ca) {
    x.push_back(px);
    y.push_back(py);
    z.push_back(pz);
    nx.push_back(qx);
    ny.push_back(qy);
    nz.push_back(qz);
    r.push_back(cr);
    g.push_back(cg);
    b.push_back(cb);
    a.push_back(ca);
}

void Mesh::validate() const {
    const size_t n = vertexCount();
    for (const auto* v : {&y, &z, &nx, &ny, &nz, &r, &g, &b, &a}) {
        if (v->size() != n) {
            throw Error("mesh: expected " + std::to_string(n) +
                        " entries in every attribute, found " + std::to_string(v->size()));
        }
    }
    if (indices.empty()) {
        if (n % 3 != 0) {
            throw Error("mesh: expected a multiple of 3 vertices, found " + std::to_string(n));
        }
        return;
    }
    if (indices.size() % 3 != 0) {
        throw Error("mesh: expected a multiple of 3 indices, found " +
                    std::to_string(indices.size()));
    }
    for (size_t i = 0; i < indices.size(); ++i) {
        if (indices[i] >= n) {
            throw Error("mesh: expected indices below " + std::to_string(n) + ", found index " +
                        std::to_string(indices[i]) + " at position " + std::to_string(i));
        }
    }
}

// --- Text helpers -------------------------------------------------------------------------------

namespace text {

namespace {
[[noreturn]] void cannotRead(const std::string& path, const std::string& why) {
    throw Error(path + ": cannot read: " + why);
}
} // namespace

std::string readFile(const std::string& path) {
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
    if (!f) cannotRead(path, std::strerror(errno));
    struct stat info {};
    if (fstat(fileno(f.get()), &info) != 0) cannotRead(path, std::strerror(errno));
    if (S_ISDIR(info.st_mode)) cannotRead(path, std::strerror(EISDIR));
    // Pipes are fine; devices such as /dev/zero would never end.
    if (!S_ISREG(info.st_mode) && !S_ISFIFO(info.st_mode)) {
        cannotRead(path, "not a regular file or a pipe");
    }
    // Reserve once for a regular file; the read loop also serves pipes, whose size is unknown.
    std::string data;
    if (S_ISREG(info.st_mode)) data.reserve(size_t(info.st_size));
    char buffer[1 << 16];
    size_t n;
    while ((n = std::fread(buffer, 1, sizeof buffer, f.get())) > 0) data.append(buffer, n);
    if (std::ferror(f.get())) cannotRead(path, std::strerror(errno));
    return data;
}

FileBytes::FileBytes(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) cannotRead(path, std::strerror(errno));
    struct stat info {};
    const bool mappable = fstat(fd, &info) == 0 && S_ISREG(info.st_mode) && info.st_size > 0;
    if (mappable) {
        void* p = ::mmap(nullptr, size_t(info.st_size), PROT_READ, MAP_PRIVATE, fd, 0);
        if (p != MAP_FAILED) {
            ::madvise(p, size_t(info.st_size), MADV_SEQUENTIAL);
            map_ = p;
            size_ = size_t(info.st_size);
        }
    }
    ::close(fd);
    if (!map_) data_ = readFile(path); // pipes, empty files, or mmap refused: read it
}

void FileBytes::release(size_t bytes) {
    // Whole pages before `bytes` only; they are file-backed, so dropping them loses nothing.
    const size_t page = size_t(sysconf(_SC_PAGESIZE));
    const size_t end = std::min(bytes, size_) / page * page;
    if (map_ && end > released_)
        ::madvise(static_cast<char*>(map_) + released_, end - released_, MADV_DONTNEED);
    released_ = std::max(released_, end);
}

FileBytes::~FileBytes() {
    if (map_) ::munmap(map_, size_);
}

NumberStatus parseNumber(std::string_view token, float& value) {
    // from_chars takes no '+'; skip one, but not before another sign ("+-1").
    if (token.size() > 1 && token[0] == '+' && token[1] != '-' && token[1] != '+') {
        token.remove_prefix(1);
    }
    const char* end = token.data() + token.size();
    auto [ptr, ec] = std::from_chars(token.data(), end, value);
    if (ptr != end || ec == std::errc::invalid_argument) return NumberStatus::NotANumber;
    if (ec == std::errc::result_out_of_range) {
        // Out of float range: in double range and tiny (rounds to zero), or too large.
        double d = 0;
        auto [dptr, dec] = std::from_chars(token.data(), end, d);
        if (dec == std::errc() && std::abs(d) < 1.0) {
            value = float(d);
            return NumberStatus::Ok;
        }
        return NumberStatus::NotFinite;
    }
    return std::isfinite(value) ? NumberStatus::Ok : NumberStatus::NotFinite;
}

std::string describe(std::string_view token) {
    const auto isControl = [](unsigned char c) { return c < 0x20 || c == 0x7f; };
    if (std::any_of(token.begin(), token.end(), isControl)) return "binary data";
    constexpr size_t kMaxShown = 32;
    std::string out = "'";
    for (const unsigned char c : token.substr(0, kMaxShown)) {
        if (c < 0x80) {
            out += char(c);
        } else {
            char hex[5];
            std::snprintf(hex, sizeof hex, "\\x%02x", c);
            out += hex;
        }
    }
    return out + (token.size() > kMaxShown ? "...'" : "'");
}

} // namespace text

// --- The triangle format ------------------------------------------------------------------------

namespace {

bool isSpace(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

// Whitespace-separated tokens with `#` comments; remembers the line of the latest token so that
// errors, including "the file ends here", point at a line the reader can see.
class Tokens {
  public:
    Tokens(std::string_view text, const std::string& file) : text_(text), file_(file) {}

    // The next token, or an empty view at the end of the text.
    std::string_view next() {
        skipSpaceAndComments();
        const size_t start = pos_;
        while (pos_ < text_.size() && !isSpace(text_[pos_]) && text_[pos_] != '#') ++pos_;
        if (pos_ > start) tokenLine_ = line_;
        return text_.substr(start, pos_ - start);
    }

    size_t bytesLeft() const { return text_.size() - pos_; }
    size_t consumed() const { return pos_; }

    [[noreturn]] void fail(const std::string& what) const {
        throw Error(file_ + ":" + std::to_string(tokenLine_) + ": " + what);
    }

  private:
    void skipSpaceAndComments() {
        while (pos_ < text_.size()) {
            const char c = text_[pos_];
            if (c == '#') {
                const size_t eol = text_.find('\n', pos_);
                pos_ = eol == std::string_view::npos ? text_.size() : eol;
            } else if (isSpace(c)) {
                line_ += c == '\n';
                ++pos_;
            } else {
                break;
            }
        }
    }

    std::string_view text_;
    const std::string& file_;
    size_t pos_ = 0;
    int line_ = 1;
    int tokenLine_ = 1;
};

std::string plural(uint64_t n, const char* noun) {
    return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

// Every vertex index must fit the uint32 indices meshes use.
constexpr uint64_t kMaxTriangles = UINT32_MAX / 3;
// The smallest vertex is 10 one-character numbers, each after a separator.
constexpr size_t kMinBytesPerVertex = 10 * 2;

uint64_t readTriangleCount(Tokens& in) {
    const std::string_view token = in.next();
    if (token.empty()) in.fail("expected a triangle count, found the end of the file");
    uint64_t count = 0;
    const char* end = token.data() + token.size();
    const auto [ptr, ec] = std::from_chars(token.data(), end, count);
    if (ptr != end || ec == std::errc::invalid_argument) {
        float number = 0;
        if (text::parseNumber(token, number) == text::NumberStatus::Ok && number < 0) {
            in.fail("expected a non-negative triangle count, found " + text::describe(token));
        }
        in.fail("expected an integer triangle count, found " + text::describe(token));
    }
    if (ec == std::errc::result_out_of_range || count > kMaxTriangles) {
        in.fail("expected a triangle count of at most " + std::to_string(kMaxTriangles) +
                ", found " + text::describe(token));
    }
    return count;
}

} // namespace

Mesh parseTris(std::string_view text, const std::string& file,
               const std::function<void(size_t)>& consumed) {
    static constexpr const char* kField[10] = {"x", "y", "z", "nx", "ny", "nz", "r", "g", "b", "a"};
    Tokens in(text, file);
    const uint64_t triangles = readTriangleCount(in);
    const uint64_t vertices = 3 * triangles;

    // The count is not trusted with memory: reserve only what the rest of the file can hold;
    // a count it cannot hold ends as a truncated file.
    Mesh mesh;
    mesh.reserve(std::min<uint64_t>(vertices, in.bytesLeft() / kMinBytesPerVertex));
    for (uint64_t v = 0; v < vertices; ++v) {
        if (consumed && v % (1 << 16) == 0) consumed(in.consumed());
        float value[10];
        for (int k = 0; k < 10; ++k) {
            const std::string_view token = in.next();
            if (token.empty()) {
                in.fail("expected " + std::to_string(vertices) + " vertices (" +
                        plural(triangles, "triangle") + "), found " + std::to_string(v) +
                        (k > 0 ? " and part of another" : ""));
            }
            switch (text::parseNumber(token, value[k])) {
            case text::NumberStatus::Ok:
                break;
            case text::NumberStatus::NotANumber:
                in.fail("expected a number for " + std::string(kField[k]) + " of vertex " +
                        std::to_string(v + 1) + ", found " + text::describe(token));
            case text::NumberStatus::NotFinite:
                in.fail("expected a finite number for " + std::string(kField[k]) + " of vertex " +
                        std::to_string(v + 1) + ", found " + text::describe(token));
            }
        }
        mesh.addVertex(value[0], value[1], value[2], value[3], value[4], value[5], value[6],
                       value[7], value[8], value[9]);
    }
    if (const std::string_view extra = in.next(); !extra.empty()) {
        in.fail("expected the end of the file after " + plural(triangles, "triangle") + ", found " +
                text::describe(extra));
    }
    return mesh;
}

Mesh loadTris(const std::string& path) {
    text::FileBytes bytes(path);
    // Let go of the text already parsed: memory stays near the mesh's size, not file + mesh.
    return parseTris(bytes.view(), path, [&](size_t done) { bytes.release(done); });
}

} // namespace gz
