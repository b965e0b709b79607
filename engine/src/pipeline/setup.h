// setup.h — triangle setup.
//
// Consumes: the vertex stage's clip positions and varyings (SoA), three indices per triangle.
// Produces: TriSetup records (kernels.h) for the rasterizer:
// - Clipping, in homogeneous clip space, against the near plane (z >= -w), the far plane
//   (z <= w) and a guard band 4000 pixels outside the frame (pipeline_limits.h), Sutherland–Hodgman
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
// The scalar code here does all of it in double. Under AVX2 the wide kernels set up the
// triangles that need no clipping four at a time (setup.inl), with the same operations in
// double lanes: the same records (tests/kernel_test.cpp SetupKernel).
#pragma once

#include "pipeline/kernels.h"
#include "pipeline/uninitialized.h"

#include <cstdint>
#include <vector>

namespace gz {

struct SetupTarget {
    int width, height; // the frame
    uint32_t state;    // the draw state the triangles use
};

// Triangle records; growing the list writes nothing, so the setup kernel writes each record once.
using TriList = std::vector<TriSetup, Uninitialized<TriSetup>>;

// Sets up triangles [first, first + count) of `indices` (three per triangle; null: vertex
// 3t, 3t+1, 3t+2) and appends them to `out`. `vertexOut` points at kVertexOut planes.
void setupTriangles(const float* const* vertexOut, const uint32_t* indices, size_t first,
                    size_t count, const SetupTarget& target, TriList& out);

// Points [first, first + count) of `indices` (one per point; null: vertex p) as records: each
// point inside the view volume (-w <= x, y, z <= w) covers the pixel whose square contains its
// window position, (floor(xs), floor(ys)), when that pixel is in the frame, at depth -z/w with
// its vertex's varyings (a triangle inside that pixel with constant planes).
void setupPoints(const float* const* vertexOut, const uint32_t* indices, size_t first, size_t count,
                 const SetupTarget& target, TriList& out);

// The same records, with the triangles that need no clipping set up by kernels.setup (in
// lanes, setup.inl) where the kernels have it.
void setupTriangles(const Kernels& kernels, const float* const* vertexOut, const uint32_t* indices,
                    size_t first, size_t count, const SetupTarget& target, TriList& out);

} // namespace gz
