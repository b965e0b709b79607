// raster.h — the tile kernel's records: a tile's job and what it reports (raster.inl decides
// what is visible, fragment.inl shades it once per pixel).
//
// Consumes: a tile's triangles after setup, in submission order, and their draw states.
// Produces: the tile's depth and colors in the frame's format.
#pragma once

#include "pipeline/limits.h"
#include "pipeline/setup.h"
#include "pipeline/shade.h"

#include <cstddef>
#include <cstdint>

namespace gz {

enum class FragMode : uint8_t { Color, Phong };

// Per-draw state the fragment stage reads.
struct DrawStateK {
    ShadeParams shade;
    FragMode mode;
    bool depthTest;
    bool perspective;
};

// How many varyings a draw's records keep: its fragments' colors; Phong's normal too; and
// under perspective the eye-space position, for V.
inline constexpr int varyingsFor(FragMode mode, bool perspective) {
    return mode == FragMode::Color ? kNx : perspective ? kVaryings : kEx;
}

// The frame's color storage (as OpenGL's internal formats): 8 bits per channel, the value an
// 8-bit file holds (clamp to [0, 1], then round: gz/image.h toUnorm8), or 32-bit floats.
enum class ColorFormat : uint8_t { Rgba8, Rgba32F };

// A tile's storage is pair-major: a pair is 8x2 pixels (two 4x2 stamps side by side, lanes
// limits::kPairLaneX/Y), a tile's pairs row by row. Per pair: 16 depths (floats); 16 colors,
// as 16 RGBA8 words (r | g << 8 | b << 16 | a << 24, kept in float-typed memory and moved as
// bits) or as 16 r, then 16 g, 16 b, 16 a floats.
inline constexpr size_t colorFloatsPerPair(ColorFormat f) {
    return f == ColorFormat::Rgba8 ? limits::kPairSize : 4 * limits::kPairSize;
}

// Planes of a tile that logically hold the frame's clear values but have not been written.
enum LazyPlane : uint8_t { kLazyColor = 1, kLazyDepth = 2 };

struct TileJob {
    float* depth; // limits::kPixelsPerTile, pair-major
    float* color; // limits::kPairsPerTile * colorFloatsPerPair(format)
    ColorFormat format;
    int x0, y0; // the tile's top-left pixel
    int frameW, frameH;
    const TriSetup* const* tris; // the tile's triangles in submission order
    size_t count;
    const DrawStateK* states;
    uint8_t lazy;                   // LazyPlane bits: the kernel fills these planes first
    float clearRgba[4], clearDepth; // with these values
    // Draw every triangle, also those the depth test rejects at every pixel (raster.inl
    // DepthBounds skips them otherwise): for tests, the same bits either way.
    bool keepHidden;
    // The planes of the tile likely drawn next on this thread (the next one with triangles), or
    // null: the pass fetches their cache lines for writing as it goes (fragment.inl), so that
    // tile's first writes do not wait on memory. A hint only: nothing reads them.
    const float* nextDepth = nullptr;
    const float* nextColor = nullptr;
};

// What a tile's rendering did: fragments written (covered, in the frame, passing the depth
// test), fragments lit one by one (Phong's, only those still visible at the end), and
// triangles skipped as hidden at every pixel (raster.inl DepthBounds).
struct FragmentCounts {
    uint64_t written, lit, skipped; // (no initializers: an inline constructor would be shared)
};

// The frame's tile as an image: rows [0, rows) and columns [0, columns) of the tile, written to
// `out` (row-major, `stride` bytes between rows): RGBA8 as 4 bytes per pixel, RGBA32F as 4
// floats per pixel, depth as one float per pixel.
struct ResolveJob {
    const float* planes; // the tile's color (in `format`) or depth
    ColorFormat format;
    bool depth;     // resolve the depth plane instead
    bool lazy;      // the plane holds the clear value: write that
    float clear[4]; // the clear color (or depth in clear[0])
    int columns, rows;
    unsigned char* out;
    size_t stride;
};

} // namespace gz
