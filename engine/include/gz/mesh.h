// gz/mesh.h — triangle meshes as structure-of-arrays, and the error type of the Gz API.
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace gz {

// Every Gz error: bad arguments, malformed files, I/O failures. what() is one line; errors about
// a file start with "path:line: ".
class Error : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

// What a mesh's vertices make: triangles (three per primitive) or points (one each).
enum class Primitive : uint8_t { Triangles, Points };

// A triangle or point mesh in structure-of-arrays form, in object space. All attribute arrays
// have vertexCount() entries. For triangles `indices` holds three vertex indices per triangle;
// empty means the vertices are consecutive triples (the seed's triangle format). For points it
// holds one vertex index per point; empty means every vertex is a point.
struct Mesh {
    std::vector<float> x, y, z;    // positions
    std::vector<float> nx, ny, nz; // normals (need not be unit length; zero = unlit, ambient only)
    std::vector<float> r, g, b, a; // linear RGBA colors
    std::vector<uint32_t> indices; // optional
    Primitive primitive = Primitive::Triangles;

    // The ten attribute arrays, in the order above (x y z nx ny nz r g b a).
    std::array<std::vector<float>*, 10> attributes() {
        return {&x, &y, &z, &nx, &ny, &nz, &r, &g, &b, &a};
    }
    std::array<const std::vector<float>*, 10> attributes() const {
        return {&x, &y, &z, &nx, &ny, &nz, &r, &g, &b, &a};
    }

    size_t vertexCount() const { return x.size(); }
    size_t triangleCount() const {
        if (primitive != Primitive::Triangles) return 0;
        return indices.empty() ? x.size() / 3 : indices.size() / 3;
    }
    size_t pointCount() const {
        if (primitive != Primitive::Points) return 0;
        return indices.empty() ? x.size() : indices.size();
    }
    void reserve(size_t vertices);
    void addVertex(float px, float py, float pz, float qx, float qy, float qz, float cr, float cg,
                   float cb, float ca);
    // Throws gz::Error unless every array has vertexCount() entries, for triangles the vertex
    // count (without indices) or the index count is a multiple of 3, and every index is in range.
    void validate() const;
};

} // namespace gz
