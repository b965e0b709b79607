// mesh_import.cpp — mesh files through the seed's reader or, in a process of its own, assimp
// (part of Gz::io).
#include <gz/mesh_io.h>

#include "io/assimp_import.h"
#include "io/import_process.h"
#include "io/package_paths.h"
#include "io/tris.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>
#include <utility>
#include <vector>

#include <unistd.h>

#ifndef GZ_IMPORTER_INSTALLED
#define GZ_IMPORTER_INSTALLED ""
#endif

namespace gz::io {
namespace {

// --- Checks before assimp ------------------------------------------------------------------
// Where assimp (5.2) trusts a file too far, the file is checked first: a PLY header without
// end_header makes its reader loop forever; element counts in PLY, OFF and Collada headers are
// allocated before the data is read, so a tiny file can ask for gigabytes; and the OFF reader
// clamps out-of-range vertex indices into range instead of failing. Each check rejects only
// files that cannot be valid; anything it does not understand it leaves to assimp. The import
// process's limits contain whatever gets past them; the checks give those files an error that
// says what is wrong with them, and spare starting a process for them.

// Counts a file of `bytes` bytes cannot hold, at `perElement` bytes at least per element.
bool tooMany(uint64_t count, uint64_t perElement, uint64_t bytes) {
    return perElement > 0 && count > bytes / perElement;
}

std::string countError(const std::string& path, uint64_t count, const std::string& what,
                       uint64_t bytes) {
    return path + ": expected counts the file can hold, found " + std::to_string(count) + " " +
           what + " in " + std::to_string(bytes) + " bytes";
}

bool parseCount(const std::string& token, uint64_t& value) {
    if (token.empty() || token.size() > 20 ||
        !std::all_of(token.begin(), token.end(), [](char c) { return c >= '0' && c <= '9'; }))
        return false;
    errno = 0;
    value = std::strtoull(token.c_str(), nullptr, 10);
    return errno == 0;
}

// A PLY value type as assimp 5.2 reads it: its size in bytes (0 for a type assimp does not know)
// and how it reads as a number.
struct PlyType {
    uint64_t size = 0;
    bool isSigned = false, isFloat = false;
};

PlyType plyType(const std::string& t) {
    if (t == "char" || t == "int8") return {1, true, false};
    if (t == "uchar" || t == "uint8") return {1, false, false};
    if (t == "short" || t == "int16") return {2, true, false};
    if (t == "ushort" || t == "uint16") return {2, false, false};
    if (t == "int" || t == "int32") return {4, true, false};
    if (t == "uint" || t == "uint32") return {4, false, false};
    if (t == "float" || t == "float32") return {4, true, true};
    if (t == "double" || t == "float64" || t == "double64") return {8, true, true};
    return {};
}

struct PlyProperty {
    std::string name;
    bool list = false;
    PlyType count, type; // a list's count type and entry type; a scalar's type
};

struct PlyElement {
    std::string name;
    uint64_t count = 0, ascii = 0, binary = 0; // as declared; the least bytes per element
    std::vector<PlyProperty> properties;       // those assimp reads (when the header is plain)
};

enum class PlyFormat { Unknown, Ascii, LittleEndian, BigEndian };

// PLY bodies. assimp 5.2 keeps a face of 0 vertex indices (an ASCII face line "0", a binary list
// of count 0) and its triangulation then fails an assertion, which Debian's build keeps: abort().
// (Faces of 1 or 2 indices are fine: dropped as points and lines.) So checkPlyFaces reads the
// body as assimp does (PlyParser.cpp and PlyLoader.cpp, checked against Debian's 5.2.5) up to
// the last face:
// - Faces are the instances of the elements named "face"; a face's vertex indices are its last
//   list property named vertex_index or vertex_indices. Each further "face" element overwrites
//   the faces from the first one on; one with more faces than the first writes past assimp's
//   array of them, so that is an error too. So is a "face" element with a texcoord list but no
//   vertex indices (assimp reads the indices of some of those faces through a null pointer).
// - An element of another name than vertex, face, tristrips, edge and material counts as many
//   instances as the number its name starts with (mostly 0), whatever the header says.
// - ASCII: an instance is one line, as PlyLines cuts them; a count is read as strtoul10 or
//   strtol10 read it, so one that is no number reads as 0.
// - Binary: the values follow one another from the end of the end_header line, one byte further
//   if that byte is '\n' (assimp skips it, even when it is data).
// What the walk does not follow is an error as well (uncheckedPly): a header assimp could read
// otherwise (see checkPly), "tristrips" elements, floating-point counts (and in ASCII,
// floating-point values before the indices), and bodies that end early. (It used to be left to
// assimp, and the fuzzer found aborts there in minutes.)

// The lines of an ASCII PLY body as assimp's IOStreamBuffer::getNextLine cuts them: a line ends
// at \r, \n, \0 or \f; a line end at the start of a line is skipped up to the next \n; at the end
// of the file the last line is read again. (Its 1 MiB blocks matter only for runs of line ends
// across a block boundary.)
class PlyLines {
  public:
    PlyLines(std::string_view bytes, size_t at) : bytes_(bytes), at_(at) {}

    enum Step { Next, Again, Lost };
    // Moves to the next line: a new one, the last one again (at the end of the file), or Lost
    // where assimp would go on in bytes past the file (or in what the header left in its buffer).
    Step next() {
        const size_t n = bytes_.size();
        if (at_ < n && lineEnd(bytes_[at_])) {
            while (at_ < n && bytes_[at_] != '\n') ++at_;
            if (at_ == n) return Lost;
            ++at_;
        }
        if (at_ == n) return begin_ < n ? Again : Lost;
        begin_ = at_;
        while (at_ < n && !lineEnd(bytes_[at_])) ++at_;
        end_ = at_;
        terminated_ = at_ < n;
        if (terminated_) ++at_;
        return Next;
    }
    const char* begin() const { return bytes_.data() + begin_; }
    const char* end() const { return bytes_.data() + end_; }
    // assimp ends the line in its buffer with '\n'; after the last line of a file that does not
    // end in a line end, its buffer holds stale bytes instead.
    bool terminated() const { return terminated_; }

  private:
    static bool lineEnd(char c) { return c == '\r' || c == '\n' || c == '\0' || c == '\f'; }
    std::string_view bytes_;
    size_t at_, begin_ = SIZE_MAX, end_ = 0;
    bool terminated_ = false;
};

enum class FaceIndices { Some, None, Unknown };

// How many vertex indices assimp reads for the face on the current line, from properties[index]
// (a list with an integer count), when every property before it is an integer or a list of
// integers: none, some, or unknown where that depends on assimp's buffer past the line.
FaceIndices asciiFace(const PlyLines& line, const std::vector<PlyProperty>& properties,
                      size_t index) {
    const char *p = line.begin(), *const end = line.end();
    const auto spaces = [&] {
        while (p < end && (*p == ' ' || *p == '\t')) ++p;
    };
    // strtoul10 or strtol10: the digits at p (none: 0), after a sign for signed types, mod 2^32.
    const auto integer = [&](const PlyType& t) {
        const bool negative = t.isSigned && p < end && *p == '-';
        if (t.isSigned && p < end && (*p == '-' || *p == '+')) ++p;
        uint32_t value = 0;
        for (; p < end && unsigned(*p - '0') <= 9; ++p) value = value * 10 + uint32_t(*p - '0');
        return negative ? 0u - value : value;
    };
    // At the end of the line a property fails and holds one value; so do all after it.
    const auto lineEnded = [&] {
        return line.terminated() ? FaceIndices::Some : FaceIndices::Unknown;
    };
    for (size_t k = 0;; ++k) {
        const PlyProperty& property = properties[k];
        spaces();
        if (p == end) return lineEnded();
        uint32_t count = integer(property.list ? property.count : property.type);
        if (k == index) {
            if (p == end && !line.terminated()) return FaceIndices::Unknown; // more digits?
            return count == 0 ? FaceIndices::None : FaceIndices::Some;
        }
        for (; property.list && count > 0; --count) {
            spaces();
            if (p == end) return lineEnded();
            const char* before = p;
            integer(property.type);
            if (p == before) break; // not a number: assimp reads nothing here, again and again
        }
        // After a property assimp skips spaces and line ends: here, past the line.
        spaces();
        if (p == end) return FaceIndices::Unknown;
    }
}

// A binary count of type t (an integer type) at p; signed types widen with their sign, as in
// assimp.
uint32_t binaryCount(const char* p, const PlyType& t, bool bigEndian) {
    uint32_t value = 0;
    for (uint64_t i = 0; i < t.size; ++i)
        value = value << 8 | uint8_t(p[bigEndian ? i : t.size - 1 - i]);
    if (t.isSigned && t.size < 4 && (value >> (8 * t.size - 1)) != 0) value |= ~0u << (8 * t.size);
    return value;
}

// Rejects a body with a face of 0 vertex indices, or a later "face" element longer than the
// first (see above). `body` is where assimp goes on after the header: in ASCII, where its next
// line starts; in binary, the first value.
// What the walk cannot follow is an error too: the fuzzer kept finding files there whose reading
// by assimp ends in faces of no indices (an abort).
[[noreturn]] void uncheckedPly(const std::string& path, const std::string& what) {
    throw Error(path + ": expected a PLY file whose faces can be checked before import, found " +
                what);
}

void checkPlyFaces(const std::string& path, std::string_view file, size_t body, PlyFormat format,
                   const std::vector<PlyElement>& elements) {
    const auto unchecked = [&](const char* what) { uncheckedPly(path, what); };
    constexpr size_t kNone = SIZE_MAX;
    const bool ascii = format == PlyFormat::Ascii;
    // assimp's count of every element, the vertex-index list of each face element, the last of
    // those elements, and the number of faces the first one makes room for.
    std::vector<uint32_t> counts(elements.size(), 0);
    std::vector<size_t> indices(elements.size(), kNone);
    size_t last = kNone;
    uint32_t faces = 0;
    for (size_t e = 0; e < elements.size(); ++e) {
        const PlyElement& element = elements[e];
        static const char* kKnown[] = {"vertex", "face", "tristrips", "edge", "material"};
        if (std::any_of(std::begin(kKnown), std::end(kKnown),
                        [&](const char* k) { return element.name == k; })) {
            counts[e] = uint32_t(element.count);
        } else {
            for (const char c : element.name) {
                if (unsigned(c - '0') > 9) break;
                counts[e] = counts[e] * 10 + uint32_t(c - '0');
            }
        }
        if (counts[e] == 0) continue; // no instances: assimp leaves its faces alone
        size_t index = kNone;
        bool lists = false, texcoords = false;
        for (size_t k = 0; k < element.properties.size(); ++k) {
            const PlyProperty& property = element.properties[k];
            if (!property.list) continue;
            lists = true;
            if (property.name == "vertex_index" || property.name == "vertex_indices") index = k;
            texcoords |= property.name == "texcoord";
        }
        if (element.name == "tristrips" && lists) unchecked("a 'tristrips' element");
        if (element.name != "face" || (index == kNone && !texcoords)) continue; // no faces
        // Texture coordinates for faces without indices: assimp makes the faces without any,
        // then reads them through a null pointer (or its validation rejects the faces).
        if (index == kNone)
            throw Error(path + ": expected vertex indices (vertex_indices) in the PLY 'face' " +
                        "element, found texture coordinates only");
        if (last == kNone) {
            faces = counts[e];
        } else if (counts[e] > faces) {
            throw Error(path + ": expected no more faces in a later 'face' element than the " +
                        "first one's " + std::to_string(faces) + ", found " +
                        std::to_string(counts[e]));
        }
        last = e;
        indices[e] = index;
        // The walk reads counts as integers only, and in ASCII the values before them too.
        const auto isFloat = [](const PlyProperty& p) {
            return p.list ? p.count.isFloat || p.type.isFloat : p.type.isFloat;
        };
        if (element.properties[index].count.isFloat) unchecked("a floating-point face size");
        if (ascii &&
            std::any_of(element.properties.begin(), element.properties.begin() + index, isFloat))
            unchecked("floating-point values before the vertex indices");
    }
    if (last == kNone) return;

    const auto fail = [&](uint64_t face) {
        throw Error(path + ": expected faces of 1 or more vertices, found one of 0 in face " +
                    std::to_string(face));
    };
    PlyLines lines(file, body);
    uint64_t at = body;    // binary: the next value
    uint64_t zero = kNone; // a face of 0 indices of an earlier "face" element
    for (size_t e = 0; e <= last; ++e) {
        const std::vector<PlyProperty>& properties = elements[e].properties;
        const size_t index = indices[e];
        if (index != kNone && zero < counts[e]) zero = kNone; // overwritten
        if (e == last && zero != kNone) fail(zero);
        if (!ascii && index == kNone &&
            std::none_of(properties.begin(), properties.end(),
                         [](const PlyProperty& p) { return p.list; })) {
            // Fixed-size instances: skipped at once.
            uint64_t size = 0;
            for (const PlyProperty& p : properties) size += p.type.size;
            if (size > 0 && counts[e] > (file.size() - at) / size)
                unchecked("a body that ends early");
            at += counts[e] * size;
            continue;
        }
        for (uint32_t i = 0; i < counts[e]; ++i) {
            bool none = false;  // this instance is a face of 0 indices
            bool again = false; // ASCII, at the end of the file: this line read again
            if (ascii) {
                const PlyLines::Step step = lines.next();
                if (step == PlyLines::Lost) unchecked("a body that ends early");
                again = step == PlyLines::Again;
                if (index != kNone) {
                    const FaceIndices face = asciiFace(lines, properties, index);
                    if (face == FaceIndices::Unknown) unchecked("a face line it cannot read");
                    none = face == FaceIndices::None;
                }
            } else {
                for (size_t k = 0; k < properties.size(); ++k) {
                    const PlyProperty& p = properties[k];
                    const uint64_t left = file.size() - at;
                    if (!p.list) {
                        if (p.type.size > left) unchecked("a body that ends early");
                        at += p.type.size;
                        continue;
                    }
                    if (p.count.isFloat || p.count.size > left) unchecked("a body that ends early");
                    const uint32_t n =
                        binaryCount(file.data() + at, p.count, format == PlyFormat::BigEndian);
                    at += p.count.size;
                    if (n > (left - p.count.size) / p.type.size)
                        unchecked("a body that ends early");
                    at += n * p.type.size;
                    none |= k == index && n == 0;
                }
            }
            if (none && e == last) fail(i);
            if (none && again) i = counts[e] - 1; // the element's last face reads this line too
            if (none && (zero == kNone || i > zero)) zero = i;
            if (again) break; // and so does the rest of the element
        }
    }
}

// PLY: the header must end in end_header (within the first MiB), and the elements it declares
// must fit in the rest of the file: in ASCII every value takes a digit and a separator, in
// binary every scalar property its size and every list at least its count. The header must be
// plain enough that assimp reads the same elements and properties from it as checkPlyFaces,
// which then reads the body: lines end in \n or \r\n, no \0, \f or \v bytes, "format" on the
// second line, every property line right after its element line, its properties or comments,
// every type known, counts below 2^32, no "TextureFile" element.
void checkPly(const std::string& path, std::string_view file) {
    constexpr uint64_t kMaxHeader = 1 << 20;
    const uint64_t size = file.size();
    const std::string_view head = file.substr(0, kMaxHeader);
    std::istringstream in{std::string(head)};
    std::string line;
    uint64_t at = 0, lineNumber = 0;
    bool ascii = true, first = true, crlf = false;
    bool inElement = false; // assimp's element takes property lines
    // The first header line that is not plain (see above): its number and text.
    uint64_t unplainNumber = 0;
    std::string unplain;
    const auto notPlain = [&](const std::string& what) {
        if (unplainNumber == 0) unplainNumber = lineNumber, unplain = what;
    };
    std::string lastKind; // the latest line that is no property or comment
    PlyFormat format = PlyFormat::Unknown;
    std::vector<PlyElement> elements;
    for (;;) {
        if (!std::getline(in, line) || in.eof()) { // a line must end in a newline
            if (first) return;                     // not a PLY header: assimp decides
            throw Error(path + ": expected a PLY header ending in end_header, found " +
                        (size > kMaxHeader ? "none in the first MiB" : "the end of the file"));
        }
        at += line.size() + 1;
        ++lineNumber;
        crlf = !line.empty() && line.back() == '\r';
        if (crlf) line.pop_back();
        std::istringstream words(line);
        std::string word;
        words >> word;
        if (first) {
            first = false; // the caller saw assimp's PLY magic: "ply", any case, any suffix
            continue;
        }
        if (word == "end_header") break;
        // assimp ends an element's property lines at the first line that is neither a property
        // nor a comment.
        if (word != "property" && word != "comment") inElement = word == "element";
        if (word == "format") {
            std::string f;
            words >> f;
            ascii = f == "ascii";
            if (lineNumber == 2) { // assimp reads the format from the second line only
                format = f == "ascii"                  ? PlyFormat::Ascii
                         : f == "binary_little_endian" ? PlyFormat::LittleEndian
                         : f == "binary_big_endian"    ? PlyFormat::BigEndian
                                                       : PlyFormat::Unknown;
            }
        } else if (word == "element") {
            PlyElement e;
            std::string count;
            words >> e.name >> count;
            if (!parseCount(count, e.count)) // assimp's reader would read on forever
                throw Error(path + ": expected an element count in the PLY header, found '" +
                            count.substr(0, 20) + "'");
            if (e.count > UINT32_MAX || e.name == "TextureFile") notPlain(line);
            elements.push_back(e);
        } else if (word == "property" && !elements.empty()) {
            PlyProperty property;
            std::string type;
            words >> type;
            if (type == "list") {
                property.list = true;
                words >> type;
                property.count = plyType(type);
                std::string entries;
                words >> entries;
                property.type = plyType(entries);
            } else {
                property.type = plyType(type);
            }
            words >> property.name;
            // The least bytes: a scalar's size, or a list's count's (unknown types: 4).
            const PlyType& least = property.list ? property.count : property.type;
            elements.back().ascii += 2;
            elements.back().binary += least.size > 0 ? least.size : 4;
            if (!inElement || property.name.empty() || property.type.size == 0 ||
                (property.list && property.count.size == 0))
                notPlain(line);
            elements.back().properties.push_back(property);
        } else if (word == "property") {
            notPlain(line); // a property before any element: assimp skips it
        }
        // A property line that assimp does not take as its element's (after a line of another
        // kind) is no PLY, and assimp's reading of what follows can end in faces of no vertex
        // indices, an abort (tests/fuzz/corpus/mesh/ply_abort_header_junk). Lines of other
        // kinds elsewhere are left alone: Blender once wrote "Created by ..." into headers.
        if (word == "property" && !inElement && !elements.empty())
            throw Error(path + ":" + std::to_string(lineNumber) +
                        ": expected property lines right after their element line or its "
                        "properties and comments, found one after " +
                        text::describe(lastKind));
        if (word != "property" && word != "comment") lastKind = line;
    }
    const uint64_t body = size > at ? size - at : 0;
    uint64_t need = 0;
    for (const PlyElement& e : elements) {
        const uint64_t per = ascii ? e.ascii : e.binary;
        // ASCII: the last value of the file needs no separator.
        const uint64_t room = body - std::min(need, body) + (ascii ? 1 : 0);
        if (tooMany(e.count, per, room)) {
            throw Error(countError(path, e.count, "'" + e.name + "' elements", body));
        }
        need += e.count * per;
    }

    for (size_t i = 0; i < at; ++i) {
        const char c = head[i];
        if (c == '\0' || c == '\f' || c == '\v' ||
            (c == '\r' && (i + 1 == at || head[i + 1] != '\n')))
            throw Error(path + ": expected a PLY header of text lines, found byte " +
                        std::to_string(unsigned(uint8_t(c))) + " in it");
    }
    if (unplainNumber != 0)
        throw Error(path + ":" + std::to_string(unplainNumber) +
                    ": expected a PLY header line whose faces can be checked before import "
                    "(property lines right after their element, known types, counts below 2^32), "
                    "found " +
                    text::describe(unplain));
    if (format == PlyFormat::Unknown)
        uncheckedPly(path, "no known format (ascii, binary_little_endian or binary_big_endian) on "
                           "the second line");
    // Where assimp goes on: just past the first line end of the end_header line (\r of \r\n);
    // in binary, past one '\n' more if there is one.
    const size_t next = size_t(at) - (crlf ? 1 : 0);
    const size_t start =
        format == PlyFormat::Ascii ? next : next + (next < size && file[next] == '\n');
    checkPlyFaces(path, file, start, format, elements);
}

// OFF: "[C|N|CN|ST]OFF", then vertex, face (and edge) counts, the vertices one per line, then per
// face line its vertex count and vertex indices. Checks that the counts fit in the file (every
// vertex and face takes two bytes at least) and that every index names a vertex.
void checkOff(const std::string& path, std::istream& in, uint64_t size) {
    std::vector<std::string> line;
    const auto next = [&]() {
        std::string text;
        while (std::getline(in, text)) {
            const size_t hash = text.find('#');
            if (hash != std::string::npos) text.erase(hash);
            std::istringstream words(text);
            line.clear();
            for (std::string w; words >> w;) line.push_back(w);
            if (!line.empty()) return true;
        }
        return false;
    };
    if (!next()) return;
    static const char* kKeywords[] = {"OFF", "COFF", "NOFF", "CNOFF", "NCOFF", "STOFF"};
    if (std::any_of(std::begin(kKeywords), std::end(kKeywords),
                    [&](const char* k) { return line[0] == k; })) {
        line.erase(line.begin());
        if (line.empty() && !next()) return;
    }
    // assimp reads each count as the digits it starts with (wrapping past 2^32): those must fit
    // in the file, whatever follows them.
    for (size_t k = 0; k < 2 && k < line.size(); ++k) {
        const std::string& token = line[k];
        const size_t digits = token.find_first_not_of("0123456789");
        uint64_t count = 0;
        if (digits == 0) continue;
        const char* what = k == 0 ? "vertices" : "faces";
        if (!parseCount(token.substr(0, std::min(digits, token.size())), count))
            throw Error(path + ": expected a count of " + what + " the file can hold, found " +
                        text::describe(token));
        if (tooMany(count, 2, size)) throw Error(countError(path, count, what, size));
    }
    uint64_t vertices = 0, faces = 0;
    if (line.size() < 2 || !parseCount(line[0], vertices) || !parseCount(line[1], faces)) return;
    for (uint64_t v = 0; v < vertices; ++v)
        if (!next()) return;
    for (uint64_t f = 0; f < faces; ++f) {
        if (!next()) return;
        uint64_t n = 0, index = 0;
        if (!parseCount(line[0], n) || n + 1 > line.size()) return; // assimp decides
        for (uint64_t k = 1; k <= n; ++k) {
            if (!parseCount(line[k], index)) return;
            if (index >= vertices) {
                throw Error(path + ": expected vertex indices below " + std::to_string(vertices) +
                            ", found " + std::to_string(index) + " in face " + std::to_string(f));
            }
        }
    }
}

// Collada: every count="N" (arrays, accessors, primitives) counts things written out in the
// file, each a byte at least.
void checkCollada(const std::string& path, std::istream& in, uint64_t size) {
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    const std::string key = "count=\"";
    for (size_t at = text.find(key); at != std::string::npos; at = text.find(key, at + 1)) {
        const size_t begin = at + key.size(), end = text.find('"', begin);
        uint64_t count = 0;
        if (end == std::string::npos || !parseCount(text.substr(begin, end - begin), count))
            continue;
        if (count > size) throw Error(countError(path, count, "items", size));
    }
    // Index lists (<p>, <vcount>, <v>) hold unsigned integers only; anything else made
    // assimp 5.2 allocate until it ran out of memory (corpus seed dae_oom_bad_index).
    for (const char* tag : {"<p>", "<vcount>", "<v>"}) {
        const std::string open = tag, close = "</" + open.substr(1);
        for (size_t at = text.find(open); at != std::string::npos; at = text.find(open, at + 1)) {
            const size_t begin = at + open.size(), end = text.find(close, begin);
            if (end == std::string::npos) break; // assimp reports it
            const size_t bad = text.find_first_not_of("0123456789 \t\r\n", begin);
            if (bad < end)
                throw Error(path + ": expected unsigned integers in " + open + ", found " +
                            text::describe(text.substr(bad, 1)));
        }
    }
}

// GLB (glTF 2): a 12-byte header (magic "glTF", version 2, total length), then chunks (length,
// type, data). assimp trusts the lengths with memory; they must fit in the file.
void checkGlb(const std::string& path, std::istream& in, uint64_t size) {
    unsigned char header[20] = {};
    in.read(reinterpret_cast<char*>(header), sizeof header);
    in.clear();
    in.seekg(0);
    const auto word = [&](int at) {
        return uint32_t(header[at]) | uint32_t(header[at + 1]) << 8 |
               uint32_t(header[at + 2]) << 16 | uint32_t(header[at + 3]) << 24;
    };
    // (glTF 1 binaries have another header; assimp reads those more loosely.)
    if (in.gcount() < 12 || std::memcmp(header, "glTF", 4) != 0 || word(4) != 2) return;
    if (word(8) > size)
        throw Error(path + ": expected a GLB length the file can hold, found " +
                    std::to_string(word(8)) + " bytes in " + std::to_string(size));
    if (size >= 20 && word(12) > size - 20)
        throw Error(path + ": expected a GLB chunk the file can hold, found " +
                    std::to_string(word(12)) + " bytes in " + std::to_string(size));
}

// assimp takes a file as PLY when its first three bytes are "ply" in any case, whatever the
// extension (a reader that declines a file hands it on to one chosen by content).
bool looksLikePly(std::istream& in) {
    char magic[3] = {};
    in.read(magic, 3);
    const bool ply = in.gcount() == 3 && std::tolower(magic[0]) == 'p' &&
                     std::tolower(magic[1]) == 'l' && std::tolower(magic[2]) == 'y';
    in.clear();
    in.seekg(0);
    return ply;
}

void checkBeforeAssimp(const std::string& path) {
    const std::string ext = lowerExtension(path);
    std::ifstream in(path, std::ios::binary);
    std::error_code ec;
    const uint64_t size = std::filesystem::file_size(path, ec);
    if (!in || ec) return; // assimp reports it
    // (Not for .stl: a binary STL's 80-byte header is free text, and assimp reads it as STL.)
    if (ext != ".stl" && looksLikePly(in)) {
        const text::FileBytes bytes(path);
        return checkPly(path, bytes.view());
    }
    if (ext == ".off") checkOff(path, in, size);
    if (ext == ".dae") checkCollada(path, in, size);
    if (ext == ".glb" || ext == ".gltf") checkGlb(path, in, size);
}

// --- The importer ---------------------------------------------------------------------------

constexpr const char* kImporterName = "gz_import";

bool isProgram(const std::filesystem::path& p) {
    std::error_code ec;
    return std::filesystem::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
}

// The folder of the running program, or "" where /proc does not say.
std::filesystem::path programFolder() {
    std::error_code ec;
    const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
    return ec ? std::filesystem::path() : self.parent_path();
}

} // namespace

std::string importerPath(const ImportOptions& options) {
    if (!options.importer.empty()) return isProgram(options.importer) ? options.importer : "";
    if (const char* env = std::getenv("GZ_IMPORTER"); env && *env) return isProgram(env) ? env : "";
    if (const std::filesystem::path folder = programFolder(); !folder.empty()) {
        for (const std::filesystem::path& p :
             {folder / kImporterName, folder / ".." / "libexec" / "gz" / kImporterName})
            if (isProgram(p)) return p.lexically_normal().string();
    }
    if (*packageImporter() && isProgram(packageImporter())) return packageImporter();
    if (*GZ_IMPORTER_INSTALLED && isProgram(GZ_IMPORTER_INSTALLED)) return GZ_IMPORTER_INSTALLED;
    return "";
}

std::string ImportWarning::text() const {
    const auto n = [&](const char* one, const char* many) {
        return std::to_string(count) + " " + (count == 1 ? one : many);
    };
    switch (kind) {
    case Kind::FacesOutOfRange:
        return n("face", "faces") + " dropped (index out of range)";
    case Kind::DegenerateFaces:
        return n("degenerate face", "degenerate faces") + " removed (no area)";
    case Kind::PointsSkipped:
        return n("point", "points") + " skipped (the file has triangles)";
    case Kind::LinesSkipped:
        return n("line", "lines") + " skipped (lines are not drawn)";
    case Kind::NormalsGenerated:
        return n("normal", "normals") + " generated (none in the file)";
    }
    return n("change", "changes") + " (unknown kind " + std::to_string(int(kind)) + ")";
}

bool isSeedFormat(const std::string& path) {
    const std::string ext = lowerExtension(path);
    if (ext.empty() || ext == ".tris" || ext == ".tri" || ext == ".txt") return true;
    return !assimpReadsExtension(ext);
}

Mesh loadMesh(const std::string& path, const glm::vec4& defaultColor,
              const ImportOptions& options) {
    // A FIFO or a device would block the open or the read: files only.
    std::error_code ec;
    if (const auto type = std::filesystem::status(path, ec).type();
        !ec && type != std::filesystem::file_type::regular)
        throw Error(path + ": cannot read: not a regular file");
    if (isSeedFormat(path)) return loadTris(path);
    // Readability first, so a missing file reads the same as for the seed format.
    const uint64_t size = std::filesystem::file_size(path, ec);
    if (std::FILE* f = std::fopen(path.c_str(), "rb")) {
        std::fclose(f);
    } else {
        throw Error(path + ": cannot read: " + std::strerror(errno));
    }
    checkBeforeAssimp(path);

    const std::string program = importerPath(options);
    if (program.empty()) {
        const char* env = std::getenv("GZ_IMPORTER");
        std::string which = "gz_import was not found";
        if (!options.importer.empty() || (env && *env)) {
            which = options.importer.empty() ? "GZ_IMPORTER " : "ImportOptions::importer ";
            which += options.importer.empty() ? env : options.importer.c_str();
            which += " is not a program";
        }
        throw Error(path + ": cannot import: " + which +
                    " (gz_import reads mesh files for Gz; point GZ_IMPORTER or "
                    "gz::io::ImportOptions::importer at it)");
    }
    importer::Request request;
    request.path = path;
    request.color = defaultColor;
    const uint64_t fileBytes = ec ? 0 : size;
    request.seconds = options.seconds > 0 ? options.seconds : 30.0 + double(fileBytes) / 1e6;
    request.memoryBytes =
        options.memoryBytes > 0
            ? options.memoryBytes
            : (uint64_t(1) << 30) + std::min<uint64_t>(fileBytes, 1ull << 40) * 64;
    importer::Imported imported = importer::run(program, request);
    if (options.onWarning)
        for (const ImportWarning& w : imported.warnings) options.onWarning(w);
    return std::move(imported.mesh);
}

Mesh loadMesh(const std::string& path, const glm::vec4& defaultColor) {
    return loadMesh(path, defaultColor, ImportOptions());
}

} // namespace gz::io
