// kernels.h — the data the kernels consume and produce, and the table that picks them.
//
// The kernels (shade.inl, vertex.inl, raster.inl) are templates over a lane type;
// kernels_avx2.cpp and kernels_sse2.cpp instantiate them at two widths (Wide and Scalar) for one
// ISA level, kernels_avx512.cpp only the lighting (Wide16 and Scalar), which the avx512 level's
// tile kernel (built in kernels_avx2.cpp) calls. Setup's fast path (setup.inl) is AVX2 only, the
// twin of setup.cpp's scalar code rather than of a 1-lane instantiation. The structs here are
// plain data with raw pointers only: they are shared by the ISA builds, so they carry no inline
// code that could be merged between them (ShadeParams' one constructor with code is defined in
// dispatch.cpp, outside the ISA builds).
#pragma once

#include <gz/backend.h>

#include "pipeline/limits.h"

#include <cstddef>
#include <cstdint>

namespace gz {

// Interpolated per-vertex values, in this order, after the vertex stage.
enum Varying : int { kR, kG, kB, kA, kNx, kNy, kNz, kEx, kEy, kEz, kVaryings };

// One light as the kernels use it: L toward the light (unit, eye space) and kD*I, kS*I.
struct LightK {
    float lx, ly, lz;
    float kdR, kdG, kdB;
    float ksR, ksG, ksB;
};

// The largest kD*I or kS*I whose terms need no clamp. lightPhong's diffuse min(max(N.L, 0), 1)
// is at most 1 and its specular at most 1 + 2^-22 (powInteger takes x <= 1; exp2NonPositive
// clamps its exponent to <= 0, where its polynomial is <= 1; 0^0 = 1), so k <= 1 - 2^-14 keeps
// every term below 1 - 2^-15.
inline constexpr float kUnclampedTermMax = 1.f - 0x1p-14f;

// How the lit terms are clamped to [0, 1] (gz/gz.h): both ends (some kD*I or kS*I is negative,
// infinite or NaN), only the upper end (all are finite and >= 0), or not at all (all lie in
// [0, kUnclampedTermMax]; then the clamps cannot act and each term is one multiply-add into
// the sum).
enum class TermClamp : uint8_t { None, Upper, Both };

// A draw's lights and material as the lighting code uses them. The last three members are
// derived from the others by the constructor, once per draw instead of once per fragment.
struct ShadeParams {
    ShadeParams() = default;
    ShadeParams(const LightK* lights, int lightCount, float kA, float s); // dispatch.cpp
    const LightK* lights = nullptr;
    int lightCount = 0;
    float kA = 0, s = 0;
    // x^s for 0 <= x < specularCut is taken to be 0^s. For s > 0 the cut is 2^(-25/s), so what
    // is dropped is below 2^-25 (under half an ulp of 1); for s = 0 it is +inf, since then every
    // x^s is 1 = 0^0: no pow is evaluated at all.
    float specularCut = 0;
    // Which clamps of the lit terms clamp(kD*I*diffuse) and clamp(kS*I*specular) can act.
    TermClamp termClamp = TermClamp::Both;
    // s when it is a whole number in [1, kMaxIntegerPower], else 0: then x^s is computed by
    // repeated squaring (a few multiplies instead of exp2 and log2, and more exact).
    uint32_t integerPower = 0;
};

inline constexpr uint32_t kMaxIntegerPower = 1u << 16;

// The vertex stage: consumes object-space SoA attributes, produces clip positions and varyings.
enum VertexIn : int { kInX, kInY, kInZ, kInNx, kInNy, kInNz, kInR, kInG, kInB, kInA, kVertexIn };
enum VertexOut : int { kOutCx, kOutCy, kOutCz, kOutCw, kOutVaryings, kVertexOut = 4 + kVaryings };

struct VertexJob {
    const float* in[kVertexIn];
    float* out[kVertexOut];
    size_t count;                  // a multiple of 8; outputs 32-byte aligned, inputs any
    float mvp[16], mv[16], nrm[9]; // column-major; nrm = inverse transpose of mat3(mv)
    const ShadeParams* gouraud;    // non-null: light the vertices (Gouraud)
    bool perspective;              // V = -normalize(P_eye) instead of (0,0,1)
};

// An attribute plane: value(px, py) = a0 + dx*fx + dy*fy, fx = px - refX, fy = py - refY.
struct Plane {
    float a0, dx, dy;
};

// One triangle after setup (setup.h explains every field's units).
struct TriSetup {
    int32_t a[3], b[3]; // edge e covers pixel (px,py) when a*px + b*py + c >= 0
    int64_t c[3];
    int32_t minX, minY, maxX, maxY; // pixel bounds, inclusive, inside the frame
    float refX, refY;
    Plane depth, rw, q1, q2;                           // API depth, 1/w, lambda1/w1, lambda2/w2
    float v0[kVaryings], d1[kVaryings], d2[kVaryings]; // v0, v1 - v0, v2 - v0
    uint32_t state;
};

enum class FragMode : uint8_t { Color, Phong };

// Per-draw state the fragment stage reads.
struct DrawStateK {
    ShadeParams shade;
    FragMode mode;
    bool depthTest;
    bool perspective;
};

// The framebuffer's unit: one 4x2 stamp, each plane one 32-byte aligned vector.
struct alignas(32) StampData {
    float d[limits::kStampSize];
    float r[limits::kStampSize], g[limits::kStampSize], b[limits::kStampSize],
        a[limits::kStampSize];
};

// Planes of a tile that logically hold the frame's clear values but have not been written.
enum LazyPlane : uint8_t { kLazyColor = 1, kLazyDepth = 2 };

struct TileJob {
    StampData* stamps; // kStampsPerTile, row-major by stamp
    int x0, y0;        // the tile's top-left pixel
    int frameW, frameH;
    const TriSetup* const* tris; // the tile's triangles in submission order
    size_t count;
    const DrawStateK* states;
    uint8_t lazy;                   // LazyPlane bits: the kernel fills these planes first
    float clearRgba[4], clearDepth; // with these values
    // Draw every triangle, also those the depth test rejects at every pixel (raster.inl
    // DepthBounds skips them otherwise): for tests, the same bits either way.
    bool keepHidden;
};

// Whole stamps (raster.inl: all 8 pixels pending Phong fragments, each stamp's of one triangle)
// of one draw state, lit in place: a stamp's r and g planes hold the barycentrics b1, b2.
struct StampLightJob {
    StampData* const* stamps;
    const TriSetup* const* tris; // per stamp
    size_t count;
    const ShadeParams* params;
    bool perspective;
};

// The embedding API's job (gz/shade.h): shade `count` fragments held in SoA arrays.
struct ShadeJob {
    const float *nx, *ny, *nz, *px, *py, *pz, *r, *g, *b;
    float *outR, *outG, *outB;
    size_t count;
    ShadeParams params;
    bool perspective;
};

// Setup's fast path (setup.inl): the triangles that need no clipping, set up in lanes. The rest
// is setup.cpp's, which calls it (setup.h).
struct SetupJob {
    const float* clip[4];             // the vertex stage's clip-space x, y, z, w planes
    const float* varyings[kVaryings]; // and its varyings
    const uint32_t* indices;          // three per triangle; null: consecutive triples
    size_t first, count;              // the triangles
    int width, height;                // the frame
    double guardX, guardY;            // the guard band: |x| <= guardX w, |y| <= guardY w
    uint32_t state;                   // for the records
    TriSetup* out;                    // room for `count` records
};
// Triangles done from `first` on (up to the first that has a corner outside a clip plane, which
// is left to the caller's clipper), and the records written for them (culled ones have none).
struct SetupDone {
    size_t triangles, records;
};

// What a tile's rendering did: fragments written (covered, in the frame, passing the depth
// test), fragments lit one by one (Phong's, only those still visible at the end), and
// triangles skipped as hidden at every pixel (raster.inl DepthBounds).
struct FragmentCounts {
    uint64_t written, lit, skipped; // (no initializers: an inline constructor would be shared)
};

struct Kernels {
    void (*vertexStage)(const VertexJob&);
    FragmentCounts (*renderTile)(const TileJob&);
    void (*shade)(const ShadeJob&);
    SetupDone (*setup)(const SetupJob&); // null: setup.cpp's scalar code does every triangle
};

// The resolved ISA for a request (Auto: AVX-512, else AVX2+FMA, where the CPU has it, else the
// baseline).
Isa resolveIsa(Isa requested);
// The kernels of a resolved ISA at the backend's width. Throws gz::Error for an ISA the CPU
// does not run.
const Kernels& kernelsFor(Isa isa, Backend backend);

namespace avx2 {
const Kernels& wideKernels();
const Kernels& scalarKernels();
// 16 lanes from two 8-lane halves (the vertex stage and the lighting only, for now).
const Kernels& twiceKernels();
} // namespace avx2
namespace sse2 {
const Kernels& wideKernels();
const Kernels& scalarKernels();
} // namespace sse2
namespace avx512 {
// kernels_avx512.cpp: the embedding API's lighting kernel in 16 lanes, and its scalar twin;
// whole stamps lit in place, two per vector.
void shadeWide(const ShadeJob& job);
void shadeScalar(const ShadeJob& job);
void lightStamps(const StampLightJob& job);
// The AVX-512 level (kernels_avx2.cpp): the AVX2 kernels, Phong fragments lit by the above.
const Kernels& wideKernels();
const Kernels& scalarKernels();
} // namespace avx512

} // namespace gz
