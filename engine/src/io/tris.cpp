// tris.cpp — the seed's triangle format, the text helpers both parsers share, and gz::Mesh.
#include "io/tris.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>

#include <tbb/parallel_for.h>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

namespace gz {

// --- gz::Mesh -----------------------------------------------------------------------------------

void Mesh::reserve(size_t vertices) {
    for (std::vector<float>* v : attributes()) v->reserve(vertices);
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
    for (const std::vector<float>* v : attributes()) {
        if (v->size() != n) {
            throw Error("mesh: expected " + std::to_string(n) +
                        " entries in every attribute, found " + std::to_string(v->size()));
        }
    }
    const bool triangles = primitive == Primitive::Triangles;
    if (indices.empty()) {
        if (triangles && n % 3 != 0) {
            throw Error("mesh: expected a multiple of 3 vertices, found " + std::to_string(n));
        }
        return;
    }
    if (triangles && indices.size() % 3 != 0) {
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
    // Whole pages before `bytes` only; they are file-backed, so dropping them loses nothing (a
    // later read maps them again from the page cache).
    const size_t page = size_t(sysconf(_SC_PAGESIZE));
    const size_t end = std::min(bytes, size_) / page * page;
    if (map_ && end > released_)
        ::madvise(static_cast<char*>(map_) + released_, end - released_, MADV_DONTNEED);
    released_ = std::max(released_, end);
}

void FileBytes::populate(size_t begin, size_t end) {
    // One system call maps the range (instead of a page fault per few pages); kernels before
    // 5.14 refuse MADV_POPULATE_READ, and then the pages fault in as they are read.
#ifdef MADV_POPULATE_READ
    const size_t page = size_t(sysconf(_SC_PAGESIZE));
    begin = begin / page * page;
    end = std::min(end, size_);
    if (map_ && end > begin)
        ::madvise(static_cast<char*>(map_) + begin, end - begin, MADV_POPULATE_READ);
#else
    (void)begin, (void)end;
#endif
}

FileBytes::~FileBytes() {
    if (map_) ::munmap(map_, size_);
}

namespace {

// The common case of parseNumber, exactly: [sign] digits [. digits] [e|E [sign] digits] with at
// most 19 digits. With the digits as an integer m < 2^53 and a power of ten 10^e, |e| <= 22,
// both exact doubles, one multiplication or division rounds m * 10^e correctly to double
// (Clinger's fast path); rounding that double to float is then correct too unless it lies
// exactly halfway between two floats (the result is inside the normal float range). Returns
// false for those and for any other syntax: then from_chars decides.
bool parseSimpleDecimal(std::string_view token, float& value) {
    static constexpr double kPow10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                          1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                          1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
    const char* p = token.data();
    const char* const end = p + token.size();
    const bool negative = p < end && *p == '-';
    if (p < end && (*p == '-' || *p == '+')) ++p;
    uint64_t m = 0;
    int digits = 0, exponent = 0;
    const auto digit = [&](const char* at) { return at < end && unsigned(*at - '0') <= 9; };
    for (; digit(p); ++p, ++digits) m = m * 10 + uint64_t(*p - '0');
    if (p < end && *p == '.') {
        for (++p; digit(p); ++p, ++digits, --exponent) m = m * 10 + uint64_t(*p - '0');
    }
    if (digits == 0 || digits > 19) return false;
    if (p < end && (*p == 'e' || *p == 'E')) {
        ++p;
        const bool down = p < end && *p == '-';
        if (p < end && (*p == '-' || *p == '+')) ++p;
        int e = 0, eDigits = 0;
        for (; digit(p) && eDigits < 4; ++p, ++eDigits) e = e * 10 + (*p - '0');
        if (eDigits == 0 || eDigits == 4) return false;
        exponent += down ? -e : e;
    }
    if (p != end || m > (uint64_t(1) << 53) || exponent < -22 || exponent > 22) return false;
    double d = double(m);
    d = exponent < 0 ? d / kPow10[-exponent] : d * kPow10[exponent];
    // 0 or in [1e-22, 2^53 1e22]: inside the normal float range, so only ties remain.
    uint64_t bits;
    std::memcpy(&bits, &d, sizeof bits);
    constexpr uint64_t kDropped = (uint64_t(1) << 29) - 1;      // double bits a float does not keep
    if ((bits & kDropped) == (uint64_t(1) << 28)) return false; // a tie: double rounding
    value = negative ? -float(d) : float(d);
    return true;
}

} // namespace

NumberStatus parseNumber(std::string_view token, float& value) {
    if (parseSimpleDecimal(token, value)) return NumberStatus::Ok;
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
//
// Parsed in chunks of about TrisParse::chunkBytes that start at line starts (a token or a comment
// never spans a newline, so every chunk tokenizes on its own), in two parallel passes: the first
// counts each chunk's tokens and newlines, the second parses each token straight into its slot of
// the mesh's arrays (token g of the body is field g % 10 of vertex g / 10). Errors are the ones a
// front-to-back reading meets first: the earliest bad number, else a file too short or too long
// for its count, each on the line of the token it names.

namespace {

enum CharClass : uint8_t { kWord, kSpace, kNewline, kHash };

constexpr std::array<CharClass, 256> kCharClass = [] {
    std::array<CharClass, 256> table{};
    for (const char c : {' ', '\t', '\r', '\v', '\f'}) table[uint8_t(c)] = kSpace;
    table[uint8_t('\n')] = kNewline;
    table[uint8_t('#')] = kHash;
    return table;
}();

// Calls token(text, line) for each token of text[begin, end) in order, line counted from 0 at
// `begin`, until it returns false. Returns the newlines seen (all of them if none returned false).
template <class F>
uint64_t forEachToken(std::string_view text, size_t begin, size_t end, F&& token) {
    const char* p = text.data() + begin;
    const char* const stop = text.data() + end;
    uint64_t newlines = 0;
    while (p < stop) {
        switch (kCharClass[uint8_t(*p)]) {
        case kWord: {
            const char* const first = p;
            while (++p < stop && kCharClass[uint8_t(*p)] == kWord) {
            }
            if (!token(std::string_view(first, size_t(p - first)), newlines)) return newlines;
            break;
        }
        case kNewline:
            ++newlines;
            ++p;
            break;
        case kHash: {
            const void* eol = std::memchr(p, '\n', size_t(stop - p));
            p = eol ? static_cast<const char*>(eol) : stop;
            break;
        }
        case kSpace:
            ++p;
            break;
        }
    }
    return newlines;
}

std::string plural(uint64_t n, const char* noun) {
    return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

// Every vertex index must fit the uint32 indices meshes use.
constexpr uint64_t kMaxTriangles = UINT32_MAX / 3;
constexpr int kFields = 10;
constexpr const char* kField[kFields] = {"x", "y", "z", "nx", "ny", "nz", "r", "g", "b", "a"};

struct Chunk {
    size_t begin = 0, end = 0;
    uint64_t tokens = 0, newlines = 0;      // pass 1
    uint64_t firstToken = 0, firstLine = 0; // prefix sums (lines 1-based)
    uint64_t badToken = 0, badLine = 0;     // pass 2: the chunk's first bad number
    text::NumberStatus badStatus = text::NumberStatus::Ok;
    std::string_view badText;
};

// Chunks of about `bytes` bytes covering text[begin, end), each ending just after a newline
// (or at the end).
std::vector<Chunk> splitLines(std::string_view text, size_t begin, size_t bytes) {
    std::vector<Chunk> chunks;
    while (begin < text.size()) {
        size_t end = text.size();
        if (text.size() - begin > bytes) {
            const size_t eol = text.find('\n', begin + bytes - 1);
            end = eol == std::string_view::npos ? text.size() : eol + 1;
        }
        Chunk& c = chunks.emplace_back();
        c.begin = begin;
        c.end = end;
        begin = end;
    }
    return chunks;
}

// v.reserve(n) for a fresh v (address space only: pages are touched as v grows), asking for
// transparent huge pages: first touches of 4 KiB pages (page faults) cost as much as parsing
// the numbers on a virtual machine.
void reserveHuge(std::vector<float>& v, size_t n) {
    v.reserve(n);
    constexpr uintptr_t kHuge = uintptr_t(2) << 20;
    const uintptr_t begin = (reinterpret_cast<uintptr_t>(v.data()) + kHuge - 1) & ~(kHuge - 1);
    const uintptr_t end = reinterpret_cast<uintptr_t>(v.data() + n) & ~(kHuge - 1);
    if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

// Pass 1 for one chunk: its tokens and newlines. Without comments, a token starts at each word
// byte after a non-word byte (a chunk starts after a separator), which the compiler vectorizes.
void countTokens(std::string_view text, Chunk& c) {
    const char* p = text.data() + c.begin;
    const size_t n = c.end - c.begin;
    if (std::memchr(p, '#', n)) {
        c.newlines = forEachToken(text, c.begin, c.end, [&](std::string_view, uint64_t) {
            ++c.tokens;
            return true;
        });
        return;
    }
    const auto word = [](char ch) {
        return !(ch == ' ' || uint8_t(uint8_t(ch) - uint8_t('\t')) <= uint8_t('\r' - '\t'));
    };
    uint64_t tokens = n > 0 && word(p[0]), newlines = n > 0 && p[0] == '\n';
    for (size_t i = 1; i < n; ++i) {
        tokens += unsigned(word(p[i])) & unsigned(!word(p[i - 1])); // no branch: vectorizes
        newlines += p[i] == '\n';
    }
    c.tokens = tokens;
    c.newlines = newlines;
}

// The token at body index `index` (< the tokens of `chunk`) and its 1-based line.
std::pair<std::string_view, uint64_t> tokenAt(std::string_view text, const Chunk& chunk,
                                              uint64_t index) {
    std::pair<std::string_view, uint64_t> found;
    uint64_t at = chunk.firstToken;
    forEachToken(text, chunk.begin, chunk.end, [&](std::string_view token, uint64_t line) {
        found = {token, chunk.firstLine + line};
        return at++ < index;
    });
    return found;
}

} // namespace

Mesh parseTris(std::string_view text, const std::string& file, const TrisParse& how) {
    const auto fail = [&](uint64_t line, const std::string& what) {
        throw Error(file + ":" + std::to_string(line) + ": " + what);
    };

    // The count: the first token. The body starts right after it, on its line.
    std::string_view countToken;
    uint64_t countLine = 1;
    forEachToken(text, 0, text.size(), [&](std::string_view token, uint64_t line) {
        countToken = token;
        countLine += line;
        return false;
    });
    if (countToken.empty()) fail(1, "expected a triangle count, found the end of the file");
    uint64_t triangles = 0;
    {
        const char* end = countToken.data() + countToken.size();
        const auto [ptr, ec] = std::from_chars(countToken.data(), end, triangles);
        if (ptr != end || ec == std::errc::invalid_argument) {
            float number = 0;
            if (text::parseNumber(countToken, number) == text::NumberStatus::Ok && number < 0) {
                fail(countLine,
                     "expected a non-negative triangle count, found " + text::describe(countToken));
            }
            fail(countLine,
                 "expected an integer triangle count, found " + text::describe(countToken));
        }
        if (ec == std::errc::result_out_of_range || triangles > kMaxTriangles) {
            fail(countLine, "expected a triangle count of at most " +
                                std::to_string(kMaxTriangles) + ", found " +
                                text::describe(countToken));
        }
    }
    const uint64_t vertices = 3 * triangles, wanted = kFields * vertices;

    // The body in windows of kWindowChunks chunks, one after the other; in each, pass 1 counts
    // the tokens and newlines of its chunks and pass 2 parses them, so the window's pages are
    // mapped once and then let go of. The count is not trusted with memory: the arrays reserve
    // address space for as many vertices as the body can hold at most (a token takes a byte and
    // a separator), or as the count asks if fewer, and grow window by window only by the
    // vertices that window's tokens make.
    const size_t bodyBegin = size_t(countToken.data() + countToken.size() - text.data());
    std::vector<Chunk> chunks = splitLines(text, bodyBegin, std::max<size_t>(how.chunkBytes, 1));
    Mesh mesh;
    const std::array<std::vector<float>*, kFields> arrays = mesh.attributes();
    const size_t room = size_t(std::min<uint64_t>(vertices, (text.size() - bodyBegin) / 20)) + 1;
    for (std::vector<float>* v : arrays) reserveHuge(*v, room);
    constexpr size_t kWindowChunks = 32;
    uint64_t tokens = 0, lines = countLine;
    size_t counted = 0; // chunks with their prefix sums
    std::atomic<size_t> firstBad = chunks.size();
    while (counted < chunks.size() && firstBad.load() == chunks.size() && tokens <= wanted) {
        const size_t w = counted, end = std::min(chunks.size(), w + kWindowChunks);
        if (how.reading) how.reading(chunks[w].begin, chunks[end - 1].end);
        tbb::parallel_for(w, end, [&](size_t i) { countTokens(text, chunks[i]); });
        for (; counted < end; ++counted) {
            chunks[counted].firstToken = tokens;
            chunks[counted].firstLine = lines;
            tokens += chunks[counted].tokens;
            lines += chunks[counted].newlines;
        }
        // Room for this window's vertices (one more for a partial one): within the reserve, so
        // the arrays do not move; only what pass 2 writes is touched.
        const size_t grown = size_t(std::min(tokens, wanted) / kFields) + 1;
        tbb::parallel_for(0, kFields, [&](int k) { arrays[k]->resize(grown); });

        // Pass 2: the numbers, each into its place (token g is field g % 10 of vertex g / 10),
        // up to the last one the count asks for. A chunk stops at its first bad number; chunks
        // after one that failed need not run, and neither do later windows.
        tbb::parallel_for(w, end, [&](size_t i) {
            Chunk& c = chunks[i];
            if (c.firstToken >= wanted || i > firstBad.load(std::memory_order_relaxed)) return;
            const uint64_t stop = std::min(wanted, c.firstToken + c.tokens);
            float* out[kFields];
            for (int k = 0; k < kFields; ++k) out[k] = arrays[k]->data();
            uint64_t g = c.firstToken;
            size_t vertex = size_t(g / kFields);
            int field = int(g % kFields);
            forEachToken(text, c.begin, c.end, [&](std::string_view token, uint64_t line) {
                if (g == stop) return false;
                const text::NumberStatus status = text::parseNumber(token, out[field][vertex]);
                if (status != text::NumberStatus::Ok) {
                    c.badToken = g;
                    c.badLine = c.firstLine + line;
                    c.badStatus = status;
                    c.badText = token;
                    size_t seen = firstBad.load(std::memory_order_relaxed);
                    while (i < seen && !firstBad.compare_exchange_weak(seen, i)) {
                    }
                    return false;
                }
                ++g;
                if (++field == kFields) field = 0, ++vertex;
                return true;
            });
        });
        if (how.parsed) how.parsed(chunks[w].begin, chunks[end - 1].end);
    }

    if (const size_t i = firstBad.load(); i < chunks.size()) {
        const Chunk& c = chunks[i];
        const std::string what = std::string(kField[c.badToken % kFields]) + " of vertex " +
                                 std::to_string(c.badToken / kFields + 1) + ", found " +
                                 text::describe(c.badText);
        fail(c.badLine, c.badStatus == text::NumberStatus::NotFinite
                            ? "expected a finite number for " + what
                            : "expected a number for " + what);
    }
    // The chunk that holds body token `index` (< tokens), among those counted.
    const auto chunkOf = [&](uint64_t index) -> const Chunk& {
        return *std::prev(
            std::upper_bound(chunks.begin(), chunks.begin() + long(counted), index,
                             [](uint64_t t, const Chunk& c) { return t < c.firstToken; }));
    };
    if (tokens < wanted) {
        // On the line of the last token (of the count if there is none).
        const uint64_t line =
            tokens == 0 ? countLine : tokenAt(text, chunkOf(tokens - 1), tokens - 1).second;
        fail(line, "expected " + std::to_string(vertices) + " vertices (" +
                       plural(triangles, "triangle") + "), found " +
                       std::to_string(tokens / kFields) +
                       (tokens % kFields > 0 ? " and part of another" : ""));
    }
    if (tokens > wanted) {
        const auto [extra, line] = tokenAt(text, chunkOf(wanted), wanted);
        fail(line, "expected the end of the file after " + plural(triangles, "triangle") +
                       ", found " + text::describe(extra));
    }
    for (std::vector<float>* v : arrays) v->resize(size_t(vertices));
    return mesh;
}

Mesh loadTris(const std::string& path) {
    text::FileBytes bytes(path);
    // Let go of the text already parsed: memory stays near the mesh's size, not file + mesh.
    TrisParse how;
    how.reading = [&](size_t begin, size_t end) { bytes.populate(begin, end); };
    how.parsed = [&](size_t, size_t end) { bytes.release(end); };
    return parseTris(bytes.view(), path, how);
}

} // namespace gz
