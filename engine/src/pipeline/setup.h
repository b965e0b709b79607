// setup.h — triangle setup.
//
// Consumes: the vertex stage's clip positions and varyings (SoA), three indices per triangle.
// Produces: TriSetup records (below) for the rasterizer, and per record its varyings apart:
// - Clipping, in homogeneous clip space, against the near plane (z >= -w), the far plane
//   (z <= w) and a guard band 4000 pixels outside the frame (limits.h), Sutherland–Hodgman
//   with every new vertex computed from the edge's inside end, so two triangles sharing an edge get
//   the same clipped vertex; the polygon is fanned back into triangles.
// - Screen mapping: xs = (x/w + 1) W/2, ys = (1 - y/w) H/2 (row 0 at the top), depth d = -z/w.
// - Snapping to 1/256 pixel (round to nearest even). Triangles are oriented so that the area is
//   positive (vertices 1 and 2 swap otherwise); zero-area ones are dropped.
// - Edges: pixel (px, py) is sampled at (px + 1/2, py + 1/2). With fixed-point vertices
//   (X, Y) and the edge i->j, E = a (PX - Xi) + b (PY - Yi), a = Yi - Yj, b = Xj - Xi, in
//   1/256-pixel units. The top-left rule keeps E == 0 on top edges (a == 0, b > 0) and left
//   edges (a > 0) and drops it elsewhere: E - bias >= 0 with bias 0 or 1. Since
//   PX = 256 px + 128, E - bias = 256 (a px + b py) + C, and for integers that is >= 0 exactly
//   when a px + b py + floor(C / 256) >= 0: the stored (a, b, c) test whole pixel indices.
//   Edge e is the one opposite vertex e.
// - Planes, relative to the snapped vertex 0 (refX = X0/256 - 1/2, so fx = px - refX is the
//   pixel center's offset from it, exact in float): the API depth (linear on screen), 1/w,
//   lambda1/w1 and lambda2/w2 (affine on screen, for perspective-correct barycentrics).
// - Varyings: the first SetupTarget::varyings of the vertex stage's (vertex.h Varying order:
//   those the draw's fragments read), as v0, v1 - v0 and v2 - v0, in their part's array.
// Where it runs: setup.cpp clips (in double) and drives; the rest is setup.inl's, one source
// written over a double-lane type (simd/lanes.h WideD, WideD8, ScalarD) that every kernel table
// instantiates: four triangles at a time in the AVX2 wide kernels, eight in the AVX-512 ones, one
// in the scalar twins and the baseline. The clipper's polygons go through the same kernel. The
// integer steps (snapping, area, bounds, edges) are exact in double, so the records are the ones
// int64 arithmetic gives (tests/kernel_test.cpp SetupKernel holds every table to such an int64
// setup, bit for bit). Points (setupPoints) are setup.cpp's alone, in int64.
#pragma once

#include "pipeline/limits.h"
#include "pipeline/uninitialized.h"
#include "pipeline/vertex.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace gz {

// An attribute plane: value(px, py) = a0 + dx*fx + dy*fy, fx = px - refX, fy = py - refY.
struct Plane {
    float a0, dx, dy;
};

// One triangle after setup: 128 bytes, two cache lines. The first holds what coverage reads
// (edges, bounds, the planes' origin), the second the planes, the draw state and where the
// triangle's varyings are (only those its fragments read, in another array).
struct alignas(64) TriSetup {
    int32_t a[3], b[3]; // edge e covers pixel (px,py) when a*px + b*py + c >= 0
    int64_t c[3];
    int16_t minX, minY, maxX, maxY; // pixel bounds, inclusive, inside the frame (< 8192)
    float refX, refY;
    Plane depth, rw, q1, q2; // API depth, 1/w, lambda1/w1, lambda2/w2
    // v0[n], then v1 - v0 [n], then v2 - v0 [n] for the first n = varyingCount varyings.
    const float* varyings;
    uint32_t state;
    uint16_t varyingCount;
    uint16_t unused;
};
static_assert(sizeof(TriSetup) == 128, "two cache lines");
static_assert(limits::kMaxFrameSize <= 32767, "int16_t bounds");

// One block of set-up triangles (a part): the records and, apart, their varyings. The records'
// varyings pointers are set by link(), once the part is complete (growing the arrays moves
// them); moving a part keeps both arrays where they are.
struct TriList {
    std::vector<TriSetup, Uninitialized<TriSetup>> records;
    std::vector<float, Uninitialized<float>> varyings;
    int varyingCount = kVaryings; // per corner, for every record of the part

    size_t size() const { return records.size(); }
    bool empty() const { return records.empty(); }
    size_t capacity() const { return records.capacity(); }
    const TriSetup& operator[](size_t i) const { return records[i]; }
    const TriSetup* begin() const { return records.data(); }
    const TriSetup* end() const { return records.data() + records.size(); }
    // Empties the part for records of `count` varyings per corner, with room for `reserve`
    // records (a part that grew by doubling would copy what it held at every step).
    void clear(int count, size_t reserve = 0) {
        records.clear();
        varyings.clear();
        varyingCount = count;
        records.reserve(reserve);
        varyings.reserve(reserve * 3 * size_t(count));
    }
    // Room for one more record and its varyings; returns the varyings (3 * varyingCount).
    float* append(const TriSetup& t) {
        records.push_back(t);
        varyings.resize(varyings.size() + 3 * size_t(varyingCount));
        return varyings.data() + varyings.size() - 3 * size_t(varyingCount);
    }
    void link() {
        const size_t stride = 3 * size_t(varyingCount);
        for (size_t i = 0; i < records.size(); ++i) {
            records[i].varyings = varyings.data() + i * stride;
            records[i].varyingCount = uint16_t(varyingCount);
        }
    }
};

struct SetupTarget {
    int width, height; // the frame
    uint32_t state;    // the draw state the triangles use
    int varyings;      // how many varyings the records keep (kR.. in Varying order)
};

// The convex polygon setup.cpp's clipper leaves of a triangle, in double: its corners' clip
// positions (x, y, z, w) and varyings. It is set up as a fan from corner 0: triangle i has the
// corners 0, i + 1 and i + 2.
inline constexpr int kSetupMaxPolygon = 9; // a triangle clipped by six planes
struct SetupPolygon {
    double clip[4][kSetupMaxPolygon];
    double varyings[kVaryings][kSetupMaxPolygon];
};

// A run of triangles for kernels.setup (setup.inl): from the vertex stage, or a clipped polygon.
struct SetupJob {
    const float* clip[4];             // the vertex stage's clip-space x, y, z, w planes
    const float* varyings[kVaryings]; // and its varyings
    const uint32_t* indices;          // three per triangle; null: consecutive triples
    size_t first, count;              // the triangles
    int width, height;                // the frame
    double guardX, guardY;            // the guard band: |x| <= guardX w, |y| <= guardY w
    uint32_t state;                   // for the records
    int varyingCount;                 // per corner
    TriSetup* out;                    // room for `count` records
    float* varyingsOut;               // and for their varyings (3 * varyingCount each)
    // Not null: the triangles are [first, first + count) of this polygon's fan instead, all of
    // them set up (clip, varyings and indices are not read).
    const SetupPolygon* polygon;
};
// Triangles done from `first` on and the records written for them (culled ones have none). From
// the vertex stage, up to the first triangle that has a corner outside a clip plane, which is
// left to the caller's clipper.
struct SetupDone {
    size_t triangles, records;
};

struct Kernels;

// Sets up triangles [first, first + count) of `indices` (three per triangle; null: vertex
// 3t, 3t+1, 3t+2) and appends them to `out` (whose varyingCount the target's must be), with
// kernels.setup: runs of triangles that need no clipping in its lanes, the others clipped here
// and their polygons handed to it. `vertexOut` points at kVertexOut planes.
void setupTriangles(const Kernels& kernels, const float* const* vertexOut, const uint32_t* indices,
                    size_t first, size_t count, const SetupTarget& target, TriList& out);
// The same records with the baseline's scalar kernels (every table gives the same).
void setupTriangles(const float* const* vertexOut, const uint32_t* indices, size_t first,
                    size_t count, const SetupTarget& target, TriList& out);

// Points [first, first + count) of `indices` (one per point; null: vertex p) as records: each
// point inside the view volume (-w <= x, y, z <= w) covers the pixel whose square contains its
// window position, (floor(xs), floor(ys)), when that pixel is in the frame, at depth -z/w with
// its vertex's varyings (a triangle inside that pixel with constant planes).
void setupPoints(const float* const* vertexOut, const uint32_t* indices, size_t first, size_t count,
                 const SetupTarget& target, TriList& out);

} // namespace gz
