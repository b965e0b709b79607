// vertex.h — the vertex stage's records (vertex.inl is the kernel).
//
// Consumes: object-space SoA attributes. Produces: clip positions and the varyings.
#pragma once

#include "pipeline/shade.h"

#include <cstddef>

namespace gz {

// Interpolated per-vertex values, in this order, after the vertex stage. A triangle's record
// keeps the first ones its fragments read (setup.h TriSetup::varyingCount): the colors, then
// the normal (Phong), then the eye-space position (Phong under perspective).
enum Varying : int { kR, kG, kB, kA, kNx, kNy, kNz, kEx, kEy, kEz, kVaryings };

enum VertexIn : int { kInX, kInY, kInZ, kInNx, kInNy, kInNz, kInR, kInG, kInB, kInA, kVertexIn };
enum VertexOut : int { kOutCx, kOutCy, kOutCz, kOutCw, kOutVaryings, kVertexOut = 4 + kVaryings };

struct VertexJob {
    const float* in[kVertexIn];
    float* out[kVertexOut];
    size_t count;                  // a multiple of limits::kMaxLanes; outputs aligned, inputs any
    float mvp[16], mv[16], nrm[9]; // column-major; nrm = inverse transpose of mat3(mv)
    const ShadeParams* gouraud;    // non-null: light the vertices (Gouraud)
    bool perspective;              // V = -normalize(P_eye) instead of (0,0,1)
};

} // namespace gz
