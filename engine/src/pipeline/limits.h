// limits.h — every size and precision the pipeline is built around, in one place.
#pragma once

#include <cstdint>

namespace gz::limits {

// Screen tiles: 64x64 pixels (llvmpipe's TILE_ORDER 6). While a tile's triangles are drawn its
// depth (16 KiB) and visible-surface ids (16 KiB) stay in L1/L2, and its color (16 KiB in
// RGBA8): Color draws write it at every fragment that passes the depth test, Phong ones once per
// visible pixel.
inline constexpr int kTileOrder = 6;
inline constexpr int kTileSize = 1 << kTileOrder;

// A stamp is 4x2 pixels: two 2x2 quads side by side, the 8 lanes of one AVX2 step (the raster's
// unit below 16 lanes); two stamps make a pair (below).
inline constexpr int kStampW = 4;
inline constexpr int kStampH = 2;
inline constexpr int kStampSize = kStampW * kStampH;

// Pixel offsets of a stamp's lanes: two 2x2 quads side by side (the kernels' lane order, and
// so the tile buffers' order inside a stamp); the pair tables below are built on it.
//   lane:  0 1 | 4 5
//          2 3 | 6 7
constexpr int32_t kStampLaneX[kStampSize] = {0, 1, 0, 1, 2, 3, 2, 3};
constexpr int32_t kStampLaneY[kStampSize] = {0, 0, 1, 1, 0, 0, 1, 1};

// A pair is two stamps side by side, 8x2 pixels: the raster's and the fragment stage's unit of
// work, 16 lanes (one vector of 16, two of 8, four of 4, or 16 steps of one). A tile's buffers
// are pair-major: pair (px, py) of the tile at index py * kPairsPerTileRow + px, its 16 values
// contiguous in the lane order below (stamp 0's 8 lanes, then stamp 1's).
inline constexpr int kPairW = 2 * kStampW;
inline constexpr int kPairH = kStampH;
inline constexpr int kPairSize = kPairW * kPairH;
inline constexpr int kPairsPerTileRow = kTileSize / kPairW;
inline constexpr int kPairsPerTile = kTileSize * kTileSize / kPairSize;
inline constexpr int kPixelsPerTile = kTileSize * kTileSize;
// The widest lane type (AVX-512's 16 floats): vertex arrays are padded to a multiple of it.
inline constexpr int kMaxLanes = kPairSize;

// A pair's lanes, as (x, y) offsets in int32 and float. (Not inline: the kernels load these by
// address, and an inline variable would be a weak symbol that the ISA kernels' objects share
// with the rest; as plain constexpr each translation unit keeps its own copy.
// tests/check_isa_symbols.cmake checks the objects.)
alignas(64) constexpr int32_t kPairLaneX[kPairSize] = {0, 1, 0, 1, 2, 3, 2, 3,
                                                       4, 5, 4, 5, 6, 7, 6, 7};
alignas(64) constexpr int32_t kPairLaneY[kPairSize] = {0, 0, 1, 1, 0, 0, 1, 1,
                                                       0, 0, 1, 1, 0, 0, 1, 1};
alignas(64) constexpr float kPairLaneXf[kPairSize] = {0, 1, 0, 1, 2, 3, 2, 3,
                                                      4, 5, 4, 5, 6, 7, 6, 7};
alignas(64) constexpr float kPairLaneYf[kPairSize] = {0, 0, 1, 1, 0, 0, 1, 1,
                                                      0, 0, 1, 1, 0, 0, 1, 1};
// The inverse: the lane of the pair's pixel (x, y), as kPairLane.lane[y][x].
struct PairLanes {
    int8_t lane[kPairH][kPairW];
};
consteval PairLanes makePairLanes() {
    PairLanes s{};
    for (int lane = 0; lane < kPairSize; ++lane)
        s.lane[kPairLaneY[lane]][kPairLaneX[lane]] = int8_t(lane);
    return s;
}
constexpr PairLanes kPairLane = makePairLanes();
// One layout: a pair's first 8 lanes are a stamp's, its last 8 the next stamp's, 4 pixels on;
// the float tables equal the int ones; each lane a distinct pixel (the inverse gives it back).
consteval bool pairLanesAgree() {
    for (int lane = 0; lane < kPairSize; ++lane) {
        const int stamp = lane / kStampSize, inStamp = lane % kStampSize;
        if (kPairLaneX[lane] != kStampLaneX[inStamp] + stamp * kStampW) return false;
        if (kPairLaneY[lane] != kStampLaneY[inStamp]) return false;
        if (float(kPairLaneX[lane]) != kPairLaneXf[lane]) return false;
        if (float(kPairLaneY[lane]) != kPairLaneYf[lane]) return false;
        if (kPairLane.lane[kPairLaneY[lane]][kPairLaneX[lane]] != lane) return false;
    }
    return true;
}
static_assert(pairLanesAgree());

// Vertices snap to 1/256 pixel (8 sub-pixel bits).
inline constexpr int kSubPixelBits = 8;
inline constexpr int kSubPixel = 1 << kSubPixelBits;

// Frames are at most 8192 pixels a side, and triangles are clipped to a guard band 4000 pixels
// beyond the frame on every side. So snapped coordinates lie in [-2^20, 3*2^20) and an edge's
// coefficients (differences of two coordinates) are below 2^22 in magnitude. Per tile, an edge
// that is neither all-in nor all-out has |E| <= 2 * 2^22 * 63 < 2^30 at every pixel of the
// tile (E in units of 1/256 pixel, see setup.h), so the per-unit coverage test runs in int32
// lanes; the triangle-level constants stay in int64.
inline constexpr int kMaxFrameSize = 8192;
inline constexpr float kGuardBandPixels = 4000.f;

static_assert(kTileSize % kStampW == 0 && kTileSize % kStampH == 0);
static_assert(kStampSize == 8, "the wide kernels and the framebuffer layout assume 8-pixel stamps");
static_assert((int64_t(1) << 22) * 2 * (kTileSize - 1) < (int64_t(1) << 30));
static_assert((kMaxFrameSize + int64_t(kGuardBandPixels)) * kSubPixel <= (int64_t(3) << 20));
static_assert(int64_t(kGuardBandPixels) * kSubPixel <= (int64_t(1) << 20));

// Triangles pending before the frame is rendered on its own: bounds the setup memory (16 MiB of
// 128-byte records and up to 15 MiB of varyings; rendered parts are kept for reuse up to twice
// that, bin.cpp). Each rendering
// of the pending triangles is a pass over the tiles with a barrier at its end; 2^17 against 2^16
// made a 500k-triangle frame 4% faster on two threads, 2% on one.
inline constexpr int kMaxPendingTriangles = 1 << 17;

} // namespace gz::limits
