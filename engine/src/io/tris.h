// tris.h — the seed's triangle file: a triangle count T, then 3*T vertices, each
// `x y z nx ny nz r g b a` (whitespace separated; `#` starts a comment to the end of the line).
//
// Consumes: bytes. Produces: a gz::Mesh without indices. Every malformed input is a gz::Error
// "file:line: what was expected": a missing or non-numeric count, a negative count or one above
// UINT32_MAX / 3, a word where a number belongs, NaN or Inf, a truncated file (including one
// too small for its count: no allocation is sized from the count, only from the file size),
// data after the last vertex, binary junk.
#pragma once

#include <gz/mesh.h>

#include <functional>
#include <string>
#include <string_view>

namespace gz {

// How parseTris splits its work: chunks of about chunkBytes bytes (ending at line ends) are
// counted and parsed in parallel, a window of 32 chunks at a time. `reading`, if given, is told
// of each window [begin, end) of `text` before it is read, and `parsed` after it is done with
// it (both from the calling thread). The mesh and the errors are the same for every chunk size.
struct TrisParse {
    size_t chunkBytes = size_t(1) << 20;
    std::function<void(size_t begin, size_t end)> reading;
    std::function<void(size_t begin, size_t end)> parsed;
};
Mesh parseTris(std::string_view text, const std::string& file, const TrisParse& how = {});
Mesh loadTris(const std::string& path); // a missing or unreadable file is a gz::Error

// Text helpers shared by the triangle-file and scene-script parsers, so both read numbers and
// report bad tokens the same way.
namespace text {

// The whole file; a missing or unreadable file is a gz::Error "path: cannot read: reason".
std::string readFile(const std::string& path);

// The bytes of a file without copying them: a regular file is memory-mapped (read at the speed
// of the page cache, no heap buffer the size of the file); a pipe is read whole. Errors as
// readFile.
class FileBytes {
  public:
    explicit FileBytes(const std::string& path);
    ~FileBytes();
    FileBytes(const FileBytes&) = delete;
    FileBytes& operator=(const FileBytes&) = delete;
    // Tells the kernel the first `bytes` are not needed now (a mapping's pages are dropped;
    // reading them again is still fine).
    void release(size_t bytes);
    // Tells the kernel bytes [begin, end) are about to be read (a mapping's pages are mapped).
    void populate(size_t begin, size_t end);
    std::string_view view() const {
        return map_ ? std::string_view(static_cast<const char*>(map_), size_) : data_;
    }

  private:
    void* map_ = nullptr;
    size_t size_ = 0, released_ = 0;
    std::string data_;
};

enum class NumberStatus { Ok, NotANumber, NotFinite };
// The whole token as a float (std::from_chars syntax, plus an optional leading '+'). NaN, Inf
// and values beyond the float range are NotFinite; values below it round to zero.
NumberStatus parseNumber(std::string_view token, float& value);

// A non-empty token for an error message: 'token' (shortened, non-ASCII bytes escaped), or
// "binary data" when it holds control bytes.
std::string describe(std::string_view token);

} // namespace text
} // namespace gz
