// raster.inl — what is visible in one tile (included by kernels_<isa>.cpp, inside gz::GZ_ISA).
//
// Consumes: a tile's triangles after setup, in submission order, and their draw states.
// Produces: the tile's depth; for a Color draw its interpolated colors, in the frame's format,
// as its fragments pass the depth test; for a Phong draw the visibility buffer: per pixel the
// index (in the tile's list) of the triangle visible there, and per pair the pixels whose last
// fragment is a Phong one. fragment.inl then shades each of those once, from the triangle the
// buffer names.
//
// Per triangle, each edge is classified once against the region of units its bounds touch, in
// int64 lanes (all-out: skip the triangle; all-in: drop the edge). A unit is 8x2 pixels at 16
// lanes (a pair) and 4x2 below (a stamp: narrower lanes would waste a pair's second half on
// small triangles). Row by row, each unit is classified in int32 lanes against the remaining
// edges: one they miss costs nothing, one they cover wholly takes no edge test at all, the rest
// test their pixels lane by lane (rows of one or two units skip the classification: it costs
// more than it saves there). A step covers L::size lanes of a unit; the depth test and the
// stores run on the whole step under its mask. Triangles the depth test would reject at every
// pixel are skipped before any of that, against a per-block lower bound of the stored depth
// (DepthBounds).

// Up to five half-planes per triangle and tile: the three edges and the frame's right and bottom
// borders, which matter only where pairs reach past the frame (its width is not a multiple of
// the pair width or its height of the pair height); elsewhere the kernel tests the first three
// alone (setup clamps every triangle's bounds to the frame, TriSetup::minX..maxY, so the pairs
// a triangle visits then lie inside it). Each: value = a*px + b*py + c, covered if >= 0.
inline constexpr int kRasterEdges = 5;

// 0, 1, 2, ... in lanes (the lanes' unit columns when the raster classifies a row's units).
alignas(64) inline constexpr int32_t kLaneIndex[limits::kMaxLanes] = {0, 1, 2,  3,  4,  5,  6,  7,
                                                                      8, 9, 10, 11, 12, 13, 14, 15};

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

// The perspective-correct barycentrics (b1, b2) at fx, from the rows' parts of the 1/w and
// lambda_i/w_i planes (affine on screen): the raster's (Color) and the fragment stage's (Phong)
// are these operations.
template <class L>
inline void barycentrics(const TriSetup& t, typename L::F rwRow, typename L::F q1Row,
                         typename L::F q2Row, typename L::F fx, typename L::F& b1,
                         typename L::F& b2) {
    using F = typename L::F;
    const F invW = reciprocal<L>(planeAt<L>(t.rw, rwRow, fx));
    b1 = planeAt<L>(t.q1, q1Row, fx) * invW;
    b2 = planeAt<L>(t.q2, q2Row, fx) * invW;
}

// A varying at barycentrics (b1, b2) from its v0 and differences d1 = v1 - v0, d2 = v2 - v0:
// v0 + b1 d1 + b2 d2, the same operations wherever a fragment's varyings are interpolated.
template <class L>
inline typename L::F interpolate(typename L::F v0, typename L::F d1, typename L::F d2,
                                 typename L::F b1, typename L::F b2) {
    return L::madd(b2, d2, L::madd(b1, d1, v0));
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

// The depth test of one unit (RasterUnit below: its depths at `depth`, its pixels at fx, the
// depth plane's row part in depthRow), on the lanes in `cover` (Full: every lane, no mask
// computed); write(step, mask, bits) then stores what the triangle leaves on the lanes that
// pass. Returns the fragments written.
template <class L, bool DepthTest, bool Full, class Cover, class Write, int steps>
inline uint64_t visibleUnit(float* depth, const typename L::F (&depthRow)[steps],
                            const typename L::F (&fx)[steps], const Plane& depthPlane,
                            const Cover& cover, const Write& write) {
    using F = typename L::F;
    constexpr int W = L::size;
    uint64_t count = 0;
    for (int step = 0; step < steps; ++step) {
        const int lane = step * W;
        typename L::M mask;
        if constexpr (DepthTest) {
            const F z = planeAt<L>(depthPlane, depthRow[step], fx[step]);
            const F old = L::load(depth + lane);
            // One branch on coverage and depth together (a separate one on coverage alone
            // made the teapot's raster 10% slower).
            if constexpr (Full)
                mask = z > old;
            else
                mask = cover(step) & (z > old);
            if (!L::any(mask)) continue;
            L::store(depth + lane, L::select(mask, z, old));
        } else if constexpr (Full) {
            mask = L::fromBits((1u << W) - 1);
        } else {
            mask = cover(step);
            if (!L::any(mask)) continue;
        }
        const unsigned bits = L::bits(mask);
        write(step, mask, bits);
        count += uint64_t(__builtin_popcount(bits));
    }
    return count;
}

// The raster's unit of work at L's width: a pair (8x2) at 16 lanes, else a stamp (4x2, half a
// pair: a narrower step is not worth a pair's second half where small triangles do not reach
// it), taken in `steps` steps of L::size lanes (the unit's lanes are the first of kPairLane).
template <class L> struct RasterUnit {
    static constexpr int w = L::size >= limits::kPairSize ? limits::kPairW : limits::kStampW;
    static constexpr int h = limits::kPairH;
    static constexpr int lanes = w * h;
    static constexpr int steps = lanes / L::size;
    static constexpr int perRow = limits::kTileSize / w;
    static_assert(lanes % L::size == 0 && perRow <= 32, "whole steps; a row's units in 32 bits");
    static_assert(h == limits::kPairH && limits::kPairW % w == 0,
                  "a row of units is a row of pairs, each pair whole units (drawTriangle)");
};

// Rasterizes triangle t (index `index` in the tile's list) into the tile's depth and
// visibility buffer (a Phong triangle) or its colors (a Color one). Returns the fragments
// written.
template <class L, bool DepthTest, FragMode Mode, ColorFormat Format, int Edges>
uint64_t drawTriangle(const TriSetup& t, uint32_t index, const TileJob& tile, Visibility& vis) {
    using F = typename L::F;
    using I = typename L::I;
    using U = RasterUnit<L>;
    constexpr int W = L::size, steps = U::steps, UW = U::w, UH = U::h;

    // The units the triangle's bounds touch inside this tile, relative to the tile.
    int x0, y0, x1, y1;
    DepthBounds::box(t, tile, x0, y0, x1, y1);
    if (x0 > x1 || y0 > y1) return 0;
    // (0 <= x0 <= x1 and 0 <= y0 <= y1: unsigned, the divisions are shifts.)
    const int ux0 = int(unsigned(x0) / UW), ux1 = int(unsigned(x1) / UW);
    const int uy0 = int(unsigned(y0) / UH), uy1 = int(unsigned(y1) / UH);
    const int ox = ux0 * UW, oy = uy0 * UH; // the region's first pixel
    const int spanX = (ux1 + 1) * UW - 1 - ox, spanY = (uy1 + 1) * UH - 1 - oy;

    // Classify over the region; keep partial edges as int32 (limits.h bounds them), their value
    // at the region's first pixel in e0. An edge all-in over the region is dropped (a = b = e0
    // = 0: always covered). The triangle's three edges at once, in int64 lanes (exact).
    int32_t a[Edges], b[Edges], e0[Edges];
    {
        static_assert(offsetof(TriSetup, b) == offsetof(TriSetup, a) + 12 &&
                          offsetof(TriSetup, c) == offsetof(TriSetup, b) + 12 &&
                          offsetof(TriSetup, minX) == offsetof(TriSetup, c) + 24,
                      "lane 3 of each load reads the next field (ignored)");
        using V = Int64x4;
        const V ca = V::fromInt32(t.a), cb = V::fromInt32(t.b), cc = V::load(t.c);
        const V base = V::add(
            V::add(V::mul32(ca, V::splat(tile.x0 + ox)), V::mul32(cb, V::splat(tile.y0 + oy))), cc);
        const V as = V::mul32(ca, V::splat(spanX)), bs = V::mul32(cb, V::splat(spanY));
        if (V::negative(V::add(base, V::add(V::max0(as), V::max0(bs)))) & 7u) return 0;
        const unsigned partial = V::negative(V::add(base, V::add(V::min0(as), V::min0(bs))));
        alignas(32) int64_t at[4];
        base.store(at);
        for (int e = 0; e < 3; ++e) {
            const bool p = partial >> e & 1u;
            a[e] = p ? t.a[e] : 0;
            b[e] = p ? t.b[e] : 0;
            e0[e] = p ? int32_t(at[e]) : 0;
        }
    }
    // The frame's right and bottom borders: px <= frameW - 1, py <= frameH - 1.
    for (int e = 3; e < Edges; ++e) {
        const int64_t ea = e == 3 ? -1 : 0, eb = e == 3 ? 0 : -1;
        const int64_t ec = e == 3 ? tile.frameW - 1 : tile.frameH - 1;
        const int64_t base = ea * (tile.x0 + ox) + eb * (tile.y0 + oy) + ec;
        const int64_t lo = base + minI(ea * spanX, 0) + minI(eb * spanY, 0);
        const int64_t hi = base + maxI(ea * spanX, 0) + maxI(eb * spanY, 0);
        if (hi < 0) return 0;
        const bool allIn = lo >= 0;
        a[e] = allIn ? 0 : int32_t(ea);
        b[e] = allIn ? 0 : int32_t(eb);
        e0[e] = allIn ? 0 : int32_t(base);
    }
    // Per-lane offsets of each edge inside a unit, and each edge's reach over a unit (from its
    // top-left pixel): the least and greatest of a*dx + b*dy over the unit's pixels.
    I laneOffset[Edges][steps];
    int32_t unitLo[Edges], unitHi[Edges];
    for (int e = 0; e < Edges; ++e) {
        for (int step = 0; step < steps; ++step)
            laneOffset[e][step] = I(a[e]) * L::loadI(&limits::kPairLaneX[step * W]) +
                                  I(b[e]) * L::loadI(&limits::kPairLaneY[step * W]);
        unitLo[e] = int32_t(minI(a[e], 0) * (UW - 1) + minI(b[e], 0) * (UH - 1));
        unitHi[e] = int32_t(maxI(a[e], 0) * (UW - 1) + maxI(b[e], 0) * (UH - 1));
    }
    // A row's units are classified in lanes, lane c for the region's unit column c: each edge
    // at the unit's top-left pixel plus its least (colLo) and greatest (colHi) reach over the
    // unit, OR-ed over the edges (negative where some edge is).
    // A region of one or two units a row is not classified (every unit taken as partial):
    // on small triangles that costs more than it saves.
    constexpr int kChunks = W < U::perRow ? U::perRow / W : 1;
    const bool classify = ux1 - ux0 >= 2;
    I colLo[Edges][kChunks], colHi[Edges][kChunks];
    if (classify)
        for (int e = 0; e < Edges; ++e)
            for (int chunk = 0; chunk < kChunks; ++chunk) {
                const I column = L::loadI(&kLaneIndex[chunk * W]) * I(a[e] * UW);
                colLo[e][chunk] = column + I(unitLo[e]);
                colHi[e][chunk] = column + I(unitHi[e]);
            }
    const uint32_t columns = uint32_t((uint64_t(2) << (ux1 - ux0)) - 1); // the region's units

    const F refX(t.refX), refY(t.refY);
    const F tag = L::asFloat(I(int32_t(index))); // the triangle, in the visibility buffer
    // A Color triangle's colors, v0 and the differences to v1 and v2, in lanes.
    F vv0[4], vd1[4], vd2[4];
    if constexpr (Mode == FragMode::Color) {
        const float* v = t.varyings;
        const int n = t.varyingCount;
        for (int k = kR; k <= kA; ++k)
            vv0[k] = F(v[k]), vd1[k] = F(v[n + k]), vd2[k] = F(v[2 * n + k]);
    }
    I stride[Edges]; // an edge's change from one unit to the next
    for (int e = 0; e < Edges; ++e) stride[e] = I(a[e] * UW);
    const F unitWidth = F(float(UW));
    uint64_t written = 0;
    for (int r = uy0; r <= uy1; ++r) {
        // The row's units classified: out (some edge negative at every pixel), full (every
        // edge non-negative at every pixel: no edge test) or partial. For a convex triangle the
        // units it reaches in a row are contiguous: [first, last].
        int32_t rowAt[Edges]; // the edges at the region's first column, on this row
        for (int e = 0; e < Edges; ++e) rowAt[e] = e0[e] + b[e] * (r * UH - oy);
        uint32_t reached = columns, full = 0; // bit (ux - ux0)
        if (classify) {
            reached = 0;
            for (int chunk = 0; chunk < kChunks; ++chunk) {
                I hi = I(rowAt[0]) + colHi[0][chunk], lo = I(rowAt[0]) + colLo[0][chunk];
                for (int e = 1; e < Edges; ++e) {
                    hi = hi | (I(rowAt[e]) + colHi[e][chunk]);
                    lo = lo | (I(rowAt[e]) + colLo[e][chunk]);
                }
                reached |= L::bits(L::nonNegative(hi)) << (chunk * W);
                full |= L::bits(L::nonNegative(lo)) << (chunk * W);
            }
            reached &= columns, full &= columns;
        }
        if (reached == 0) continue;
        const int first = __builtin_ctz(reached), last = 31 - __builtin_clz(reached);

        // Per step, at the first unit reached: the edges in lanes, the lanes' pixel columns
        // (exact integers in floats, so stepping them by the unit width is exact too), and the
        // planes' row parts (fy exact: an integer minus refY, one rounding, as everywhere the
        // planes are evaluated).
        const int py = tile.y0 + r * UH;
        F depthRow[steps], columnAt[steps], rwRow[steps], q1Row[steps], q2Row[steps];
        I edgeAt[Edges][steps];
        for (int step = 0; step < steps; ++step) {
            const F fy = (F(float(py)) + L::load(&limits::kPairLaneYf[step * W])) - refY;
            depthRow[step] = planeRow<L>(t.depth, fy);
            if constexpr (Mode == FragMode::Color) {
                rwRow[step] = planeRow<L>(t.rw, fy);
                q1Row[step] = planeRow<L>(t.q1, fy);
                q2Row[step] = planeRow<L>(t.q2, fy);
            }
            columnAt[step] =
                F(float(tile.x0 + (ux0 + first) * UW)) + L::load(&limits::kPairLaneXf[step * W]);
            for (int e = 0; e < Edges; ++e)
                edgeAt[e][step] = I(rowAt[e] + a[e] * (first * UW)) + laneOffset[e][step];
        }
        // The row's units follow one another in the tile's pair-major buffers (a pair's two
        // stamps, then the next pair's), U::lanes values apart.
        const unsigned rowAtBuffer = unsigned(r) * limits::kPairsPerTileRow * limits::kPairSize;
        for (int bit = first; bit <= last; ++bit) {
            // Every unit of [first, last] is reached (contiguous, above).
            // The unit's place in the tile's pair-major buffers.
            const unsigned at = rowAtBuffer + unsigned(ux0 + bit) * unsigned(U::lanes);
            const int pair = int(at / limits::kPairSize);
            const int unitLane = int(at % limits::kPairSize);
            float* depth = tile.depth + at;
            uint16_t& pairWritten = vis.written[pair];
            F fx[steps];
            for (int step = 0; step < steps; ++step) fx[step] = columnAt[step] - refX;
            // What a passing fragment leaves: a Phong one its triangle in the visibility
            // buffer, for the fragment stage; a Color one its interpolated color, at once
            // (no fragment stage: the pixel is not pending).
            const auto write = [&](int step, typename L::M mask, unsigned bits) {
                const int lane = unitLane + step * W;
                if constexpr (Mode == FragMode::Phong) {
                    float* id = vis.id + pair * limits::kPairSize + lane;
                    L::store(id, L::select(mask, tag, L::load(id)));
                    pairWritten = uint16_t(pairWritten | (bits << lane));
                } else {
                    F b1, b2;
                    barycentrics<L>(t, rwRow[step], q1Row[step], q2Row[step], fx[step], b1, b2);
                    const auto value = [&](int k) {
                        return interpolate<L>(vv0[k], vd1[k], vd2[k], b1, b2);
                    };
                    storeColor<L, Format>(tile.color + size_t(pair) * colorFloatsPerPair(Format),
                                          lane, mask, value(kR), value(kG), value(kB), value(kA));
                    pairWritten = uint16_t(pairWritten & ~(bits << lane));
                }
            };
            if (full >> bit & 1u) {
                const auto all = [](int) { return true; };
                written +=
                    visibleUnit<L, DepthTest, true>(depth, depthRow, fx, t.depth, all, write);
            } else {
                const auto cover = [&](int step) {
                    I edge = edgeAt[0][step];
                    for (int e = 1; e < Edges; ++e) edge = edge | edgeAt[e][step];
                    return L::nonNegative(edge);
                };
                written +=
                    visibleUnit<L, DepthTest, false>(depth, depthRow, fx, t.depth, cover, write);
            }
            for (int step = 0; step < steps; ++step) {
                for (int e = 0; e < Edges; ++e) edgeAt[e][step] = edgeAt[e][step] + stride[e];
                columnAt[step] = columnAt[step] + unitWidth;
            }
        }
    }
    return written;
}

template <class L, bool DepthTest, ColorFormat Format, int Edges>
uint64_t drawTriangleMode(const TriSetup& t, uint32_t index, const DrawStateK& ds,
                          const TileJob& tile, Visibility& vis) {
    return ds.mode == FragMode::Color
               ? drawTriangle<L, DepthTest, FragMode::Color, Format, Edges>(t, index, tile, vis)
               : drawTriangle<L, DepthTest, FragMode::Phong, Format, Edges>(t, index, tile, vis);
}

template <class L, ColorFormat Format, int Edges>
uint64_t drawTriangleState(const TriSetup& t, uint32_t index, const DrawStateK& ds,
                           const TileJob& tile, Visibility& vis) {
    return ds.depthTest ? drawTriangleMode<L, true, Format, Edges>(t, index, ds, tile, vis)
                        : drawTriangleMode<L, false, Format, Edges>(t, index, ds, tile, vis);
}
