// gltf_faces.cpp — the faces assimp 5.2's glTF 2 importer makes of a document, before drops.
//
// What the count follows in assimp (code/AssetLib/glTF2, checked against Debian's 5.2.5):
// - the JSON is read by rapidjson as far as the first NUL byte (it parses the file in place);
// - LazyDict::Retrieve reads an object the first time it is referenced: the default scene
//   ("scene", else 0) and the nodes under it, then every skin (its joints) and every animation
//   (its channels' target nodes); a node reads its children and its mesh;
// - FindUInt and friends take a member only when it has the type asked for (rapidjson's IsUint:
//   an integer literal 0 .. 2^32 - 1; IsInt for "mode"), the first member of that name;
// - ImportMeshes makes, per primitive, faces of the indices accessor's count (or, without
//   indices, of the POSITION accessor's) as the header says, and SetFaceAndAdvance skips those
//   that name a vertex at or past the POSITION count.
// A document assimp would have rejected (a reference out of range, no "count") gives no count.
#include "io/gltf_faces.h"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

namespace gz::io {
namespace {

// A JSON value as far as the count needs it: objects keep only the members named in
// keptMember(), strings keep no text.
struct Json {
    enum class Type : uint8_t { Null, Bool, Number, String, Array, Object };
    Type type = Type::Null;
    bool integer = false;  // a number without fraction or exponent
    bool negative = false; // written with a minus sign
    bool overflow = false; // an integer above 2^64 - 1 (rapidjson reads it as a double)
    uint64_t magnitude = 0;
    std::vector<Json> items;        // Array: the values; Object: the kept members' values
    std::vector<std::string> names; // Object: the kept members' names, in order

    bool isUint() const {
        return type == Type::Number && integer && !overflow && (magnitude == 0 || !negative) &&
               magnitude <= UINT32_MAX;
    }
    bool isInt() const {
        return type == Type::Number && integer && !overflow &&
               magnitude <= (negative ? uint64_t(INT32_MAX) + 1 : uint64_t(INT32_MAX));
    }
    int64_t value() const { return negative ? -int64_t(magnitude) : int64_t(magnitude); }
    const Json* member(std::string_view name) const {
        if (type != Type::Object) return nullptr;
        for (size_t k = 0; k < names.size(); ++k)
            if (names[k] == name) return &items[k];
        return nullptr;
    }
    const Json* member(std::string_view name, Type t) const {
        const Json* m = member(name);
        return m && m->type == t ? m : nullptr;
    }
    const Json* uintMember(std::string_view name) const {
        const Json* m = member(name);
        return m && m->isUint() ? m : nullptr;
    }
};

bool keptMember(std::string_view key) {
    static constexpr std::array<std::string_view, 18> kKept = {
        "scene",      "scenes", "nodes",      "children",   "mesh",      "meshes",
        "primitives", "mode",   "indices",    "attributes", "accessors", "count",
        "skins",      "joints", "animations", "channels",   "target",    "node"};
    return std::find(kKept.begin(), kKept.end(), key) != kKept.end() ||
           key.substr(0, 8) == "POSITION";
}

// Strict JSON (RFC 8259), as rapidjson's default flags read it: no comments, no trailing
// commas, one value and then only white space. Nesting is limited (a deeper document gives
// no count rather than a deep recursion).
class Parser {
  public:
    explicit Parser(std::string_view text) : s_(text) {}

    bool document(Json& out) {
        space();
        if (!value(out, true, 0)) return false;
        space();
        return at_ == s_.size();
    }

  private:
    static constexpr int kMaxDepth = 512;

    char peek() const { return at_ < s_.size() ? s_[at_] : '\0'; }
    void space() {
        while (at_ < s_.size() &&
               (s_[at_] == ' ' || s_[at_] == '\t' || s_[at_] == '\n' || s_[at_] == '\r'))
            ++at_;
    }

    bool value(Json& out, bool keep, int depth) {
        if (depth > kMaxDepth) return false;
        switch (peek()) {
        case '{':
            return object(out, keep, depth);
        case '[':
            return array(out, keep, depth);
        case '"':
            out.type = Json::Type::String;
            return string(nullptr);
        case 't':
            out.type = Json::Type::Bool;
            return literal("true");
        case 'f':
            out.type = Json::Type::Bool;
            return literal("false");
        case 'n':
            out.type = Json::Type::Null;
            return literal("null");
        default:
            return number(out);
        }
    }

    // An object's members or an array's elements, up to `close`: each kept one parsed into a new
    // item of `out` (with its name, for an object), the others parsed and dropped.
    bool members(Json& out, bool keep, int depth, char close) {
        ++at_;
        space();
        if (peek() == close) {
            ++at_;
            return true;
        }
        for (;;) {
            space();
            bool kept = keep;
            if (close == '}') {
                if (peek() != '"') return false;
                std::string key;
                if (!string(&key)) return false;
                space();
                if (peek() != ':') return false;
                ++at_;
                space();
                kept = keep && keptMember(key);
                if (kept) out.names.push_back(std::move(key));
            }
            if (kept) {
                out.items.emplace_back();
                if (!value(out.items.back(), true, depth + 1)) return false;
            } else {
                Json skipped;
                if (!value(skipped, false, depth + 1)) return false;
            }
            space();
            if (peek() == ',') {
                ++at_;
                continue;
            }
            if (peek() != close) return false;
            ++at_;
            return true;
        }
    }

    bool object(Json& out, bool keep, int depth) {
        out.type = Json::Type::Object;
        return members(out, keep, depth, '}');
    }

    bool array(Json& out, bool keep, int depth) {
        out.type = Json::Type::Array;
        return members(out, keep, depth, ']');
    }

    static int hexDigit(char c) {
        if (c >= '0' && c <= '9') return c - '0';
        if (c >= 'a' && c <= 'f') return c - 'a' + 10;
        if (c >= 'A' && c <= 'F') return c - 'A' + 10;
        return -1;
    }

    bool hex4(unsigned& code) {
        if (s_.size() - at_ < 4) return false;
        code = 0;
        for (int k = 0; k < 4; ++k) {
            const int d = hexDigit(s_[at_++]);
            if (d < 0) return false;
            code = code << 4 | unsigned(d);
        }
        return true;
    }

    static void utf8(unsigned code, std::string& out) {
        if (code < 0x80) {
            out += char(code);
        } else if (code < 0x800) {
            out += char(0xC0 | code >> 6);
            out += char(0x80 | (code & 0x3F));
        } else if (code < 0x10000) {
            out += char(0xE0 | code >> 12);
            out += char(0x80 | (code >> 6 & 0x3F));
            out += char(0x80 | (code & 0x3F));
        } else {
            out += char(0xF0 | code >> 18);
            out += char(0x80 | (code >> 12 & 0x3F));
            out += char(0x80 | (code >> 6 & 0x3F));
            out += char(0x80 | (code & 0x3F));
        }
    }

    // A string at '"'; its text decoded into `out` when given (member names only).
    bool string(std::string* out) {
        ++at_;
        for (;;) {
            if (at_ >= s_.size()) return false;
            const char c = s_[at_++];
            if (c == '"') return true;
            if (static_cast<unsigned char>(c) < 0x20) return false;
            if (c != '\\') {
                if (out) *out += c;
                continue;
            }
            if (at_ >= s_.size()) return false;
            const char e = s_[at_++];
            static constexpr std::string_view kEscapes = "\"\\/bfnrt", kMeans = "\"\\/\b\f\n\r\t";
            if (const size_t k = kEscapes.find(e); k != std::string_view::npos) {
                if (out) *out += kMeans[k];
                continue;
            }
            if (e != 'u') return false;
            unsigned code = 0;
            if (!hex4(code)) return false;
            if (code >= 0xD800 && code <= 0xDBFF) { // a surrogate pair
                unsigned low = 0;
                if (peek() != '\\') return false;
                ++at_;
                if (peek() != 'u') return false;
                ++at_;
                if (!hex4(low) || low < 0xDC00 || low > 0xDFFF) return false;
                code = 0x10000 + ((code - 0xD800) << 10) + (low - 0xDC00);
            }
            if (out) utf8(code, *out);
        }
    }

    bool literal(std::string_view word) {
        if (s_.substr(at_, word.size()) != word) return false;
        at_ += word.size();
        return true;
    }

    bool digits() {
        const size_t start = at_;
        while (at_ < s_.size() && s_[at_] >= '0' && s_[at_] <= '9') ++at_;
        return at_ > start;
    }

    bool number(Json& out) {
        out.type = Json::Type::Number;
        out.integer = true;
        if (peek() == '-') {
            out.negative = true;
            ++at_;
        }
        if (peek() == '0') {
            ++at_;
        } else {
            const size_t start = at_;
            if (!digits()) return false;
            for (size_t k = start; k < at_; ++k) {
                const uint64_t d = uint64_t(s_[k] - '0');
                if (out.magnitude > (UINT64_MAX - d) / 10) out.overflow = true;
                out.magnitude = out.magnitude * 10 + d;
            }
        }
        if (peek() == '.') {
            ++at_;
            out.integer = false;
            if (!digits()) return false;
        }
        if (peek() == 'e' || peek() == 'E') {
            ++at_;
            out.integer = false;
            if (peek() == '+' || peek() == '-') ++at_;
            if (!digits()) return false;
        }
        return true;
    }

    std::string_view s_;
    size_t at_ = 0;
};

uint32_t le32(std::string_view bytes, size_t at) {
    uint32_t v = 0;
    for (int k = 3; k >= 0; --k) v = v << 8 | uint8_t(bytes[at + size_t(k)]);
    return v;
}

// The faces ImportMeshes makes of a primitive of `mode` over `count` indices (or vertices);
// empty where it would fail (a mode it has no faces for, a strip shorter than its first face:
// assimp's count wraps round and the allocation fails).
std::optional<uint64_t> primitiveFaces(int64_t mode, uint64_t count) {
    switch (mode) {
    case 0: // POINTS
        return count;
    case 1: // LINES
        return count / 2;
    case 2: // LINE_LOOP
        return count;
    case 3: // LINE_STRIP
        if (count < 1) return {};
        return count - 1;
    case 4: // TRIANGLES
        return count / 3;
    case 5: // TRIANGLE_STRIP
    case 6: // TRIANGLE_FAN
        if (count < 2) return {};
        return count - 2;
    default:
        return {};
    }
}

} // namespace

std::optional<uint64_t> gltfFacesBeforeDrops(std::string_view file) {
    std::string_view json = file;
    if (file.substr(0, 4) == "glTF") { // GLB: a 12-byte header, then the JSON chunk
        if (file.size() < 20 || le32(file, 4) != 2 || le32(file, 16) != 0x4E4F534Au) return {};
        const uint32_t length = le32(file, 12);
        if (length > file.size() - 20) return {};
        json = file.substr(20, length);
    }
    json = json.substr(0, json.find('\0'));
    Json doc;
    if (!Parser(json).document(doc) || doc.type != Json::Type::Object) return {};

    using Type = Json::Type;
    const Json* nodes = doc.member("nodes", Type::Array);
    const Json* meshes = doc.member("meshes", Type::Array);
    const Json* accessors = doc.member("accessors", Type::Array);
    const auto element = [](const Json* array, const Json& index) -> const Json* {
        if (!array || index.magnitude >= array->items.size()) return nullptr;
        const Json& e = array->items[size_t(index.magnitude)];
        return e.type == Type::Object ? &e : nullptr;
    };

    // The nodes assimp reads, and through them the meshes.
    std::vector<char> nodeRead(nodes ? nodes->items.size() : 0, 0);
    std::vector<char> meshRead(meshes ? meshes->items.size() : 0, 0);
    std::vector<const Json*> pending;
    bool ok = true;
    const auto read = [&](const Json& index) {
        if (!index.isUint()) return; // assimp skips it
        const Json* node = element(nodes, index);
        if (!node) {
            ok = false; // assimp would have failed
            return;
        }
        if (!nodeRead[size_t(index.magnitude)]) {
            nodeRead[size_t(index.magnitude)] = 1;
            pending.push_back(node);
        }
    };
    uint64_t sceneIndex = 0;
    if (const Json* s = doc.uintMember("scene")) sceneIndex = s->magnitude;
    if (const Json* scenes = doc.member("scenes", Type::Array);
        scenes && sceneIndex < scenes->items.size()) {
        const Json& scene = scenes->items[size_t(sceneIndex)];
        if (scene.type != Type::Object) return {};
        if (const Json* roots = scene.member("nodes", Type::Array))
            for (const Json& n : roots->items) read(n);
    }
    if (const Json* skins = doc.member("skins", Type::Array)) {
        for (const Json& skin : skins->items) {
            if (skin.type != Type::Object) return {};
            if (const Json* joints = skin.member("joints", Type::Array))
                for (const Json& n : joints->items) read(n);
        }
    }
    if (const Json* animations = doc.member("animations", Type::Array)) {
        for (const Json& animation : animations->items) {
            if (animation.type != Type::Object) return {};
            if (const Json* channels = animation.member("channels", Type::Array))
                for (const Json& channel : channels->items)
                    if (const Json* target = channel.member("target", Type::Object))
                        if (const Json* n = target->uintMember("node")) read(*n);
        }
    }
    while (ok && !pending.empty()) {
        const Json* node = pending.back();
        pending.pop_back();
        if (const Json* children = node->member("children", Type::Array))
            for (const Json& n : children->items) read(n);
        if (const Json* m = node->uintMember("mesh")) {
            if (!element(meshes, *m)) return {};
            meshRead[size_t(m->magnitude)] = 1;
        }
    }
    if (!ok) return {};

    // The count of accessor `index` (which must exist, with a count).
    const auto accessorCount = [&](const Json& index) -> std::optional<uint64_t> {
        const Json* accessor = element(accessors, index);
        const Json* count = accessor ? accessor->uintMember("count") : nullptr;
        if (!count) return {};
        return count->magnitude;
    };
    uint64_t faces = 0;
    for (size_t m = 0; m < meshRead.size(); ++m) {
        if (!meshRead[m]) continue;
        const Json* primitives = meshes->items[m].member("primitives", Type::Array);
        if (!primitives) continue;
        for (const Json& primitive : primitives->items) {
            int64_t mode = 4; // TRIANGLES
            if (const Json* md = primitive.member("mode"); md && md->isInt()) mode = md->value();
            std::optional<uint64_t> count = 0;
            if (const Json* indices = primitive.uintMember("indices")) {
                count = accessorCount(*indices);
            } else if (const Json* attributes = primitive.member("attributes", Type::Object)) {
                // POSITION, or a name it starts (set 0): the vertex count.
                for (size_t k = 0; k < attributes->names.size(); ++k) {
                    const std::string& name = attributes->names[k];
                    const Json& index = attributes->items[k];
                    if (name.substr(0, 8) != "POSITION" || !index.isUint()) continue;
                    if (name.size() > 8 && name[8] == '_' && std::atoi(name.c_str() + 9) != 0)
                        continue;
                    count = accessorCount(index);
                    break;
                }
            }
            if (!count) return {};
            const std::optional<uint64_t> made = primitiveFaces(mode, *count);
            if (!made) return {};
            faces += *made;
        }
    }
    return faces;
}

} // namespace gz::io
