// raster.inl — what is visible in one tile (included by kernels_<isa>.cpp, inside gz::GZ_ISA).
//
// Consumes: a tile's triangles after setup, in submission order, and their draw states.
// Produces: the tile's depth, and its visibility buffer: per pixel the index (in the tile's
// list) of the triangle visible there, and per pair the pixels this pass wrote. fragment.inl
// then shades each written pixel once, from the triangle the buffer names.
//
// Per triangle, each edge is classified once against the region of pairs its bounds touch, in
// int64 (all-out: skip the triangle; all-in: drop the edge). The region is walked by 8x8
// blocks (a pair wide, four pairs tall): a block the remaining edges cover wholly takes no edge
// test at all, one they miss costs nothing, the rest test their pairs lane by lane in int32.
// A wide step covers L::size lanes of a pair; the depth test and the stores run on the whole
// step under its mask. Triangles the depth test would reject at every pixel are skipped before
// any of that, against a per-block lower bound of the stored depth (DepthBounds).

// Up to five half-planes per triangle and tile: the three edges and the frame's right and bottom
// borders, which matter only where pairs reach past the frame (its width is not a multiple of
// the pair width or its height of the pair height); elsewhere the kernel tests the first three
// alone (setup clamps every triangle's bounds to the frame, TriSetup::minX..maxY, so the pairs
// a triangle visits then lie inside it). Each: value = a*px + b*py + c, covered if >= 0.
inline constexpr int kRasterEdges = 5;

// Integer min/max of this ISA's own (std::min/max instantiations would be shared between ISAs;
// for the same reason bits are counted with the builtin, not std::popcount).
inline constexpr int64_t minI(int64_t a, int64_t b) { return a < b ? a : b; }
inline constexpr int64_t maxI(int64_t a, int64_t b) { return a > b ? a : b; }

// A plane's value (a0 + dy*fy) + dx*fx, in two parts: the row's a0 + dy*fy once per row of
// pairs, then + dx*fx per pair. The fragment stage evaluates the planes the same way.
template <class L> inline typename L::F planeRow(const Plane& p, typename L::F fy) {
    using F = typename L::F;
    return L::madd(F(p.dy), fy, F(p.a0));
}
template <class L>
inline typename L::F planeAt(const Plane& p, typename L::F row, typename L::F fx) {
    using F = typename L::F;
    return L::madd(F(p.dx), fx, row);
}

// The visibility buffer of one tile pass: which triangle each pixel shows, and which pixels the
// pass wrote (only those ids are read).
struct Visibility {
    // Per pixel, pair-major: the index of its triangle in the tile's list, as float bits.
    alignas(64) float id[limits::kPixelsPerTile];
    // Per pair, bit j for lane j.
    uint16_t written[limits::kPairsPerTile];
};

// A lower bound of the stored depth in each 8x8-pixel block of a tile, to skip triangles that
// the depth test would reject at every pixel (in a closed mesh drawn in any order, 38-56% of a
// tile's triangles were: the back faces drawn after the front ones, and what they hide). A
// fragment passes only if its depth is greater than the stored one, so stored depths only rise
// and a bound once taken stays a bound; `stale` marks the blocks written since, whose bound is
// taken again before it fails a triangle. A block is a pair wide and four pairs tall.
struct DepthBounds {
    static constexpr int kBlock = 8; // pixels a side
    static constexpr int kPerRow = limits::kTileSize / kBlock;
    static constexpr int kPairRows = kBlock / limits::kPairH;
    static_assert(kPerRow * kPerRow == 64, "one bit per block in `stale`");
    static_assert(kBlock == limits::kPairW, "a block is one pair wide");
    float min[kPerRow * kPerRow];
    uint64_t stale;
    bool off; // TileJob::keepHidden

    // At the start of the tile's pass: its cleared depth bounds every block; depths it holds
    // from earlier passes are unknown, so every bound is taken before it is first used.
    explicit DepthBounds(const TileJob& tile) : off(tile.keepHidden) {
        const bool cleared = tile.lazy & kLazyDepth;
        for (float& m : min) m = cleared ? tile.clearDepth : -INFINITY;
        stale = cleared ? 0 : ~uint64_t(0);
    }

    // The least depth of block b now (a NaN depth rejects every fragment: min keeps the other
    // operand, so it is left out).
    template <class L> void take(const float* depth, int b) {
        using F = typename L::F;
        F m(INFINITY);
        const int pair0 = b / kPerRow * kPairRows * limits::kPairsPerTileRow + b % kPerRow;
        for (int r = 0; r < kPairRows; ++r) {
            const float* d = depth + (pair0 + r * limits::kPairsPerTileRow) * limits::kPairSize;
            for (int lane = 0; lane < limits::kPairSize; lane += L::size)
                m = L::min(L::load(d + lane), m);
        }
        min[b] = L::hmin(m);
        stale &= ~(uint64_t(1) << b);
    }
    // Marks the blocks of pixels [x0, x1] x [y0, y1] (relative to the tile, so >= 0) written.
    void wrote(int x0, int y0, int x1, int y1) {
        const unsigned first = unsigned(x0) / kBlock, count = unsigned(x1) / kBlock - first + 1;
        const uint64_t row = ((uint64_t(1) << count) - 1) << first;
        for (unsigned by = unsigned(y0) / kBlock; by <= unsigned(y1) / kBlock; ++by)
            stale |= row << (by * kPerRow);
    }
    // The first pixel of the triangle's box in the tile, relative to it.
    static void first(const TriSetup& t, const TileJob& tile, int& x0, int& y0) {
        x0 = int(maxI(t.minX - tile.x0, 0)), y0 = int(maxI(t.minY - tile.y0, 0));
    }
    // The triangle's box in the tile, relative to it.
    static void box(const TriSetup& t, const TileJob& tile, int& x0, int& y0, int& x1, int& y1) {
        first(t, tile, x0, y0);
        x1 = int(minI(t.maxX - tile.x0, limits::kTileSize - 1));
        y1 = int(minI(t.maxY - tile.y0, limits::kTileSize - 1));
    }
    // Marks the blocks of the triangle's box written, or only the block of its first pixel.
    void wrote(const TriSetup& t, const TileJob& tile, bool wholeBox) {
        if (!wholeBox) {
            int x, y;
            first(t, tile, x, y);
            wrote(x, y, x, y);
            return;
        }
        int x0, y0, x1, y1;
        box(t, tile, x0, y0, x1, y1);
        wrote(x0, y0, x1, y1);
    }
    // Whether the depth test rejects triangle t at every pixel of its box in the tile (out of
    // line: the tile kernel's loop stays as short for the triangles it does not test).
    template <class L> __attribute__((noinline)) bool hides(const TriSetup& t, const TileJob& tile);
    // Whether depths up to `bound` fail the test in every block of pixels [x0, x1] x [y0, y1]
    // (relative to the tile).
    template <class L>
    bool hides(const float* depth, double bound, int x0, int y0, int x1, int y1) {
        for (int by = y0 / kBlock; by <= y1 / kBlock; ++by)
            for (int bx = x0 / kBlock; bx <= x1 / kBlock; ++bx) {
                const int b = by * kPerRow + bx;
                if (bound <= double(min[b])) continue;
                if (!(stale >> b & 1)) return false;
                take<L>(depth, b);
                if (!(bound <= double(min[b]))) return false;
            }
        return true;
    }
};

// From how many pixels of its box (in the frame) a triangle is tested against the DepthBounds.
inline constexpr int kDepthBoundsArea = DepthBounds::kBlock * DepthBounds::kBlock;

// An upper bound of the depth plane's values at the pixels [x0, x1] x [y0, y1] as the raster
// computes them (planeAt(planeRow), fx and fy exact): its greatest value at a corner of the box,
// in double, plus a margin for the float roundings (two with FMA, four without: each within
// 2^-24 of a magnitude below the sum of the terms' magnitudes, S; the margin is 2^-21 S) and
// for flushing results below 2^-126 to zero. NaN where the plane is not finite (then nothing
// is skipped).
inline double depthBound(const TriSetup& t, int x0, int y0, int x1, int y1) {
    const double fx0 = double(x0) - t.refX, fx1 = double(x1) - t.refX;
    const double fy0 = double(y0) - t.refY, fy1 = double(y1) - t.refY;
    const double dx = t.depth.dx, dy = t.depth.dy, a0 = t.depth.a0;
    const double xLo = dx * fx0, xHi = dx * fx1, yLo = dy * fy0, yHi = dy * fy1;
    const double x = xLo > xHi ? xLo : xHi, y = yLo > yHi ? yLo : yHi;
    const double ax =
        __builtin_fabs(xLo) > __builtin_fabs(xHi) ? __builtin_fabs(xLo) : __builtin_fabs(xHi);
    const double ay =
        __builtin_fabs(yLo) > __builtin_fabs(yHi) ? __builtin_fabs(yLo) : __builtin_fabs(yHi);
    return a0 + x + y + ((__builtin_fabs(a0) + ax + ay) * 0x1p-21 + 0x1p-124);
}

template <class L> bool DepthBounds::hides(const TriSetup& t, const TileJob& tile) {
    if (off) return false;
    int x0, y0, x1, y1;
    box(t, tile, x0, y0, x1, y1);
    if (x0 > x1 || y0 > y1) return false;
    const double bound = depthBound(t, x0 + tile.x0, y0 + tile.y0, x1 + tile.x0, y1 + tile.y0);
    return hides<L>(tile.depth, bound, x0, y0, x1, y1);
}

// The depth test and the visibility stores of one pair (its pixels at fx, the planes' row
// parts in depthRow), lanes in `cover` (Full: every lane, no mask computed). Returns the
// fragments written.
template <class L, bool DepthTest, bool Full, class Cover>
inline uint64_t visiblePair(float* depth, float* id, uint16_t& written, typename L::F tag,
                            const typename L::F (&depthRow)[limits::kPairSize / L::size],
                            const typename L::F (&fx)[limits::kPairSize / L::size],
                            const Plane& depthPlane, const Cover& cover) {
    using F = typename L::F;
    constexpr int W = L::size, steps = limits::kPairSize / W;
    uint64_t count = 0;
    for (int step = 0; step < steps; ++step) {
        const int lane = step * W;
        const F z = planeAt<L>(depthPlane, depthRow[step], fx[step]);
        if constexpr (Full && !DepthTest) {
            L::store(id + lane, tag);
            written = uint16_t(written | (((1u << W) - 1) << lane));
            count += W;
            continue;
        } else {
            typename L::M mask;
            if constexpr (DepthTest) {
                const F old = L::load(depth + lane);
                // One branch on coverage and depth together (a separate one on coverage alone
                // made the teapot's raster 10% slower).
                if constexpr (Full)
                    mask = z > old;
                else
                    mask = cover(step) & (z > old);
                if (!L::any(mask)) continue;
                L::store(depth + lane, L::select(mask, z, old));
            } else {
                mask = cover(step);
                if (!L::any(mask)) continue;
            }
            L::store(id + lane, L::select(mask, tag, L::load(id + lane)));
            const unsigned bits = L::bits(mask);
            written = uint16_t(written | (bits << lane));
            count += uint64_t(__builtin_popcount(bits));
        }
    }
    return count;
}

// Rasterizes triangle t (index `index` in the tile's list) into the tile's depth and
// visibility buffer. Returns the fragments written.
template <class L, bool DepthTest, int Edges>
uint64_t drawTriangle(const TriSetup& t, uint32_t index, const TileJob& tile, Visibility& vis) {
    using F = typename L::F;
    using I = typename L::I;
    constexpr int W = L::size;
    constexpr int steps = limits::kPairSize / W;
    constexpr int kPairW = limits::kPairW, kPairH = limits::kPairH;

    // The pairs the triangle's bounds touch inside this tile, relative to the tile.
    const int x0 = int(maxI(t.minX - tile.x0, 0)), y0 = int(maxI(t.minY - tile.y0, 0));
    const int x1 = int(minI(t.maxX - tile.x0, limits::kTileSize - 1));
    const int y1 = int(minI(t.maxY - tile.y0, limits::kTileSize - 1));
    if (x0 > x1 || y0 > y1) return 0;
    const int px0 = x0 / kPairW, px1 = x1 / kPairW, py0 = y0 / kPairH, py1 = y1 / kPairH;
    const int ox = px0 * kPairW, oy = py0 * kPairH; // the region's first pixel
    const int spanX = (px1 + 1) * kPairW - 1 - ox, spanY = (py1 + 1) * kPairH - 1 - oy;

    int64_t ea[kRasterEdges], eb[kRasterEdges], ec[kRasterEdges];
    for (int e = 0; e < 3; ++e) ea[e] = t.a[e], eb[e] = t.b[e], ec[e] = t.c[e];
    ea[3] = -1, eb[3] = 0, ec[3] = tile.frameW - 1; // px <= frameW - 1
    ea[4] = 0, eb[4] = -1, ec[4] = tile.frameH - 1; // py <= frameH - 1

    // Classify over the region; keep partial edges as int32 (limits.h bounds them), their value
    // at the region's first pixel in e0. An edge all-in over the region is dropped (a = b = e0
    // = 0: always covered).
    int32_t a[Edges], b[Edges], e0[Edges];
    for (int e = 0; e < Edges; ++e) {
        const int64_t base = ea[e] * (tile.x0 + ox) + eb[e] * (tile.y0 + oy) + ec[e];
        const int64_t lo = base + minI(ea[e] * spanX, 0) + minI(eb[e] * spanY, 0);
        const int64_t hi = base + maxI(ea[e] * spanX, 0) + maxI(eb[e] * spanY, 0);
        if (hi < 0) return 0;
        const bool allIn = lo >= 0;
        a[e] = allIn ? 0 : int32_t(ea[e]);
        b[e] = allIn ? 0 : int32_t(eb[e]);
        e0[e] = allIn ? 0 : int32_t(base);
    }
    // Per-lane offsets of each edge inside a pair, and each edge's reach over a block (8x8
    // pixels from its top-left one): the least and greatest of a*dx + b*dy, dx, dy in [0, 7].
    I laneOffset[Edges][steps];
    int32_t blockLo[Edges], blockHi[Edges];
    for (int e = 0; e < Edges; ++e) {
        for (int step = 0; step < steps; ++step)
            laneOffset[e][step] = I(a[e]) * L::loadI(&limits::kPairLaneX[step * W]) +
                                  I(b[e]) * L::loadI(&limits::kPairLaneY[step * W]);
        constexpr int reach = DepthBounds::kBlock - 1;
        blockLo[e] = int32_t(minI(a[e], 0) * reach + minI(b[e], 0) * reach);
        blockHi[e] = int32_t(maxI(a[e], 0) * reach + maxI(b[e], 0) * reach);
    }

    const F refX(t.refX), refY(t.refY);
    const F tag = L::asFloat(I(int32_t(index))); // the triangle, in the visibility buffer
    uint64_t written = 0;
    constexpr int blockPairRows = DepthBounds::kPairRows;
    // Blocks row by row: a block row is four pair rows, of which [r0, r1] lie in the region.
    for (int by = py0 / blockPairRows; by <= py1 / blockPairRows; ++by) {
        const int r0 = int(maxI(py0, by * blockPairRows));
        const int r1 = int(minI(py1, by * blockPairRows + blockPairRows - 1));
        // Each block of the row (one per pair column): full, partial or out, from the edges'
        // values at its top-left pixel.
        uint32_t full = 0, some = 0; // bit (px - px0)
        const int blockY = by * DepthBounds::kBlock - oy;
        for (int px = px0; px <= px1; ++px) {
            const int blockX = px * kPairW - ox;
            bool in = true, out = false;
            for (int e = 0; e < Edges; ++e) {
                const int32_t corner = e0[e] + a[e] * blockX + b[e] * blockY;
                out = out || corner + blockHi[e] < 0;
                in = in && corner + blockLo[e] >= 0;
            }
            if (out) continue;
            (in ? full : some) |= 1u << (px - px0);
        }
        if ((full | some) == 0) continue;

        for (int r = r0; r <= r1; ++r) {
            // The planes' row parts for this pair row, per step (fy exact: an integer in float
            // minus refY, one rounding, as everywhere the planes are evaluated).
            const int py = tile.y0 + r * kPairH;
            F depthRow[steps];
            for (int step = 0; step < steps; ++step) {
                const F fy = (F(float(py)) + L::load(&limits::kPairLaneYf[step * W])) - refY;
                depthRow[step] = planeRow<L>(t.depth, fy);
            }
            const int rowY = r * kPairH - oy;
            for (uint32_t left = full | some; left != 0; left &= left - 1) {
                const int bit = __builtin_ctz(left), px = px0 + bit;
                const int pair = r * limits::kPairsPerTileRow + px;
                float* depth = tile.depth + pair * limits::kPairSize;
                float* id = vis.id + pair * limits::kPairSize;
                F fx[steps];
                for (int step = 0; step < steps; ++step)
                    fx[step] = (F(float(tile.x0 + px * kPairW)) +
                                L::load(&limits::kPairLaneXf[step * W])) -
                               refX;
                if (full >> bit & 1u) {
                    const auto all = [](int) { return true; };
                    written += visiblePair<L, DepthTest, true>(depth, id, vis.written[pair], tag,
                                                               depthRow, fx, t.depth, all);
                    continue;
                }
                // The edges at this pair, in lanes.
                const int pairX = px * kPairW - ox;
                int32_t at[Edges];
                for (int e = 0; e < Edges; ++e) at[e] = e0[e] + a[e] * pairX + b[e] * rowY;
                const auto cover = [&](int step) {
                    I edge = I(at[0]) + laneOffset[0][step];
                    for (int e = 1; e < Edges; ++e) edge = edge | (I(at[e]) + laneOffset[e][step]);
                    return L::nonNegative(edge);
                };
                written += visiblePair<L, DepthTest, false>(depth, id, vis.written[pair], tag,
                                                            depthRow, fx, t.depth, cover);
            }
        }
    }
    return written;
}

template <class L, int Edges>
uint64_t drawTriangleState(const TriSetup& t, uint32_t index, const DrawStateK& ds,
                           const TileJob& tile, Visibility& vis) {
    return ds.depthTest ? drawTriangle<L, true, Edges>(t, index, tile, vis)
                        : drawTriangle<L, false, Edges>(t, index, tile, vis);
}
