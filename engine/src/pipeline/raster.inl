// raster.inl — coverage and fragment shading of one tile (included by kernels_<isa>.cpp).
//
// Consumes: a tile's triangles after setup (in submission order) and their draw states.
// Produces: the tile's depth and colors, stamp by stamp. Per triangle, each edge is classified
// once against the covered stamp region in int64 (all-out: skip the triangle; all-in: drop the
// edge); the remaining edges are stepped in int32 lanes. A wide step covers L::size lanes of a
// 4x2 stamp: the depth test and interpolation run on the whole step under its mask.
//
// Triangles that the depth test would reject at every pixel are skipped before their edges are
// classified, against a per-block lower bound of the stored depth (DepthBounds).
//
// Phong lighting is deferred to the end of the tile, so fragments that a later one overwrites
// are never lit (a closed mesh drawn in any order overwrites many: a third of the sphere's).
// A Phong fragment that passes the depth test leaves its perspective-correct barycentrics and
// its triangle in its pixel's r, g, b planes (which the lighting overwrites anyway) and sets
// the pixel's pending bit; a Color fragment clears it. Without blending a pixel's color is that
// of its last fragment, and lighting is a function of that fragment alone, so lighting only the
// pending pixels at the end gives every bit the immediate lighting would: resolveDeferred
// interpolates their varyings and lights whole stamps in place, and packs the rest into a
// FragmentQueue, which lights them on full vectors and spreads them back.

// Up to five half-planes per triangle and tile: the three edges and the frame's right and bottom
// borders, which matter only where stamps reach past the frame (its width is not a multiple of
// the stamp width or its height of the stamp height); elsewhere the kernel steps the first
// three alone (setup clamps every triangle's bounds to the frame, TriSetup::minX..maxY, so the
// stamps a triangle visits then lie inside it). Each: value = a*px + b*py + c, covered if >= 0.
inline constexpr int kRasterEdges = 5;

// From how many stamp columns on a triangle's rows are narrowed to the stamps its edges reach.
inline constexpr int kSpanColumns = 3;

// Integer min/max of this ISA's own (std::min/max instantiations would be shared between ISAs;
// for the same reason bits are counted with the builtin, not std::popcount).
inline constexpr int64_t minI(int64_t a, int64_t b) { return a < b ? a : b; }
inline constexpr int64_t maxI(int64_t a, int64_t b) { return a > b ? a : b; }

// A plane's value (a0 + dy*fy) + dx*fx, in two parts: the row's a0 + dy*fy once per stamp row,
// then + dx*fx per stamp.
template <class L> inline typename L::F planeRow(const Plane& p, typename L::F fy) {
    using F = typename L::F;
    return L::madd(F(p.dy), fy, F(p.a0));
}
template <class L>
inline typename L::F planeAt(const Plane& p, typename L::F row, typename L::F fx) {
    using F = typename L::F;
    return L::madd(F(p.dx), fx, row);
}

// Varying k at barycentrics (b1, b2): v0 + b1 (v1 - v0) + b2 (v2 - v0), the same operations
// wherever a fragment's varyings are interpolated.
template <class L>
inline typename L::F interpolate(const TriSetup& t, int k, typename L::F b1, typename L::F b2) {
    using F = typename L::F;
    return L::madd(b2, F(t.d2[k]), L::madd(b1, F(t.d1[k]), F(t.v0[k])));
}

// Pending Phong fragments between their varyings and the lighting. The pending lanes of a step
// that belong to one triangle are packed here (small triangles cover few lanes of a stamp: on
// 5-pixel triangles 38% of a step's lanes were covered), so the lighting runs on full vectors;
// lit, they are spread back to their stamps. Fragments of one draw state wait here, lit when
// the queue is full or the next fragment has another state (every pixel has one pending
// fragment at most, so the order of lighting does not matter).
template <class L> struct FragmentQueue {
    static constexpr int kCapacity = 256; // fragments, a multiple of every lighting width
    static constexpr int kPad = 16;       // the widest lighting vector (Wide16)
    static_assert(kCapacity % kPad == 0 && kPad % L::size == 0, "whole vectors, aligned loads");
    // Per varying, the packed fragments and room for one vector past the last one.
    alignas(64) float v[kVaryings][kCapacity + kPad];
    // Per queued step: its stamp, its first lane there and its covered lanes.
    StampData* stamp[kCapacity];
    uint8_t lane[kCapacity], bits[kCapacity];
    const DrawStateK* state = nullptr;
    int fragments = 0, steps = 0;
};

// Who lights Phong fragments: shade(), the embedding API's kernel, on the queue's arrays, and
// with kStamps, stamps() on whole stamps. OwnLighting is this build's lanes L (whole stamps lit
// in place by lightStep); kernels_avx2.cpp's policies for the avx512 level call another build.
using StampFn = void (*)(const StampLightJob&);
template <class L> struct OwnLighting {
    static constexpr bool kOwn = true, kStamps = false;
    static void shade(const ShadeJob& job) { shadeKernel<L>(job); }
    static void stamps(const StampLightJob&) {}
};

// Whole stamps waiting for a StampFn, of one draw state.
struct StampList {
    static constexpr int kCapacity = 64;
    StampData* stamps[kCapacity];
    const TriSetup* tris[kCapacity];
    const DrawStateK* state = nullptr;
    int count = 0;

    void flush(StampFn light) {
        if (count == 0) return;
        light(StampLightJob{stamps, tris, size_t(count), &state->shade, state->perspective});
        count = 0;
    }
};

// Lights the queued fragments and spreads them back to their stamps.
template <class L, class Lighting> void lightQueued(FragmentQueue<L>& q) {
    using F = typename L::F;
    using Q = FragmentQueue<L>;
    if (q.steps == 0) return;
    // The last vector's lanes past the last fragment are lit too, and dropped: zeros there, up
    // to the lighting's width (another build's lanes may be wider than L's; a scalar twin's are
    // 1), and at least one L vector, which the spread below loads.
    constexpr int width = !Lighting::kOwn && L::size > 1 ? Q::kPad : L::size;
    const int whole = (q.fragments + width - 1) / width * width;
    for (int k = 0; k < kVaryings; ++k)
        for (int i = q.fragments; i < whole || i < q.fragments + L::size; i += L::size)
            L::storeu(q.v[k] + i, F(0.f));
    // In place: every fragment's outputs overwrite its own inputs only.
    Lighting::shade(ShadeJob{q.v[kNx], q.v[kNy], q.v[kNz], q.v[kEx], q.v[kEy], q.v[kEz], q.v[kR],
                             q.v[kG], q.v[kB], q.v[kR], q.v[kG], q.v[kB], size_t(whole),
                             q.state->shade, q.state->perspective});
    for (int step = 0, at = 0; step < q.steps; ++step) {
        const unsigned bits = q.bits[step];
        const auto mask = L::fromBits(bits);
        const auto spread = L::expanding(bits);
        StampData& st = *q.stamp[step];
        const int lane = q.lane[step];
        const auto put = [&](float* plane, int k) {
            const F value = L::permute(L::loadu(q.v[k] + at), spread);
            L::store(plane + lane, L::select(mask, value, L::load(plane + lane)));
        };
        put(st.r, kR);
        put(st.g, kG);
        put(st.b, kB);
        put(st.a, kA);
        at += __builtin_popcount(bits);
    }
    q.fragments = 0;
    q.steps = 0;
}

// The pending bits of a tile's pixels: per stamp, bit j for lane j.
struct PendingBits {
    uint8_t stamp[limits::kStampsPerTile];
};

// A lower bound of the stored depth in each 8x8-pixel block of a tile, to skip triangles that
// the depth test would reject at every pixel (in a closed mesh drawn in any order, 38-56% of a
// tile's triangles were: the back faces drawn after the front ones, and what they hide). A
// fragment passes only if its depth is greater than the stored one, so stored depths only rise
// and a bound once taken stays a bound; `stale` marks the blocks written since, whose bound is
// taken again before it fails a triangle.
struct DepthBounds {
    static constexpr int kBlock = 8; // pixels a side
    static constexpr int kPerRow = limits::kTileSize / kBlock;
    static constexpr int kStampRows = kBlock / limits::kStampH,
                         kStampColumns = kBlock / limits::kStampW;
    static_assert(kPerRow * kPerRow == 64, "one bit per block in `stale`");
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
    template <class L> void take(const StampData* stamps, int b) {
        using F = typename L::F;
        F m(INFINITY);
        const int row0 = b / kPerRow * kStampRows, column0 = b % kPerRow * kStampColumns;
        for (int r = 0; r < kStampRows; ++r)
            for (int c = 0; c < kStampColumns; ++c) {
                const float* d = stamps[(row0 + r) * limits::kStampsPerTileRow + column0 + c].d;
                for (int lane = 0; lane < limits::kStampSize; lane += L::size)
                    m = L::min(L::load(d + lane), m);
            }
        alignas(64) float lanes[L::size];
        L::store(lanes, m);
        float least = lanes[0];
        for (int j = 1; j < L::size; ++j) least = lanes[j] < least ? lanes[j] : least;
        min[b] = least;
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
    bool hides(const StampData* stamps, double bound, int x0, int y0, int x1, int y1) {
        for (int by = y0 / kBlock; by <= y1 / kBlock; ++by)
            for (int bx = x0 / kBlock; bx <= x1 / kBlock; ++bx) {
                const int b = by * kPerRow + bx;
                if (bound <= double(min[b])) continue;
                if (!(stale >> b & 1)) return false;
                take<L>(stamps, b);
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
    return hides<L>(tile.stamps, bound, x0, y0, x1, y1);
}

template <class L, bool DepthTest, FragMode Mode, int Edges>
uint64_t drawTriangle(const TriSetup& t, uint32_t index, const TileJob& tile,
                      PendingBits& pending) {
    using F = typename L::F;
    using I = typename L::I;
    constexpr int W = L::size;
    constexpr int steps = limits::kStampSize / W;

    // The stamps the triangle's bounds touch inside this tile.
    const int x0 = int(maxI(t.minX, tile.x0)) & ~(limits::kStampW - 1);
    const int y0 = int(maxI(t.minY, tile.y0)) & ~(limits::kStampH - 1);
    const int x1 = int(minI(t.maxX, tile.x0 + limits::kTileSize - 1));
    const int y1 = int(minI(t.maxY, tile.y0 + limits::kTileSize - 1));
    if (x0 > x1 || y0 > y1) return 0;
    const int spanX = (x1 | (limits::kStampW - 1)) - x0; // last pixel column of the last stamp
    const int spanY = (y1 | (limits::kStampH - 1)) - y0;

    int64_t ea[kRasterEdges], eb[kRasterEdges], ec[kRasterEdges];
    for (int e = 0; e < 3; ++e) ea[e] = t.a[e], eb[e] = t.b[e], ec[e] = t.c[e];
    ea[3] = -1, eb[3] = 0, ec[3] = tile.frameW - 1; // px <= frameW - 1
    ea[4] = 0, eb[4] = -1, ec[4] = tile.frameH - 1; // py <= frameH - 1

    // Classify over the region; keep partial edges as int32 (pipeline_limits.h bounds them).
    int32_t a[Edges], b[Edges], e0[Edges];
    int firstScalarEdge = 0;
#if GZ_ISA_FMA
    // The triangle's three edges at once in int64 lanes (exact integers, so the same a, b, e0
    // as the scalar loop below, which takes the frame's borders).
    {
        static_assert(offsetof(TriSetup, b) == offsetof(TriSetup, a) + 12 &&
                          offsetof(TriSetup, c) == offsetof(TriSetup, b) + 12 &&
                          offsetof(TriSetup, minX) == offsetof(TriSetup, c) + 24,
                      "lane 3 of each load reads the next field (ignored)");
        const __m256i ca =
            _mm256_cvtepi32_epi64(_mm_loadu_si128(reinterpret_cast<const __m128i*>(t.a)));
        const __m256i cb =
            _mm256_cvtepi32_epi64(_mm_loadu_si128(reinterpret_cast<const __m128i*>(t.b)));
        const __m256i cc = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(t.c));
        const __m256i zero = _mm256_setzero_si256();
        const __m256i base =
            _mm256_add_epi64(_mm256_add_epi64(_mm256_mul_epi32(ca, _mm256_set1_epi64x(x0)),
                                              _mm256_mul_epi32(cb, _mm256_set1_epi64x(y0))),
                             cc);
        const __m256i as = _mm256_mul_epi32(ca, _mm256_set1_epi64x(spanX));
        const __m256i bs = _mm256_mul_epi32(cb, _mm256_set1_epi64x(spanY));
        const __m256i aNeg = _mm256_cmpgt_epi64(zero, as), bNeg = _mm256_cmpgt_epi64(zero, bs);
        const __m256i lo = _mm256_add_epi64(
            base, _mm256_add_epi64(_mm256_and_si256(as, aNeg), _mm256_and_si256(bs, bNeg)));
        const __m256i hi = _mm256_add_epi64(
            base, _mm256_add_epi64(_mm256_andnot_si256(aNeg, as), _mm256_andnot_si256(bNeg, bs)));
        if (_mm256_movemask_pd(_mm256_castsi256_pd(_mm256_cmpgt_epi64(zero, hi))) & 7) return 0;
        const __m256i partial = _mm256_cmpgt_epi64(zero, lo);
        alignas(32) int64_t pa[4], pb[4], pe[4];
        _mm256_store_si256(reinterpret_cast<__m256i*>(pa), _mm256_and_si256(ca, partial));
        _mm256_store_si256(reinterpret_cast<__m256i*>(pb), _mm256_and_si256(cb, partial));
        _mm256_store_si256(reinterpret_cast<__m256i*>(pe), _mm256_and_si256(base, partial));
        for (int e = 0; e < 3; ++e)
            a[e] = int32_t(pa[e]), b[e] = int32_t(pb[e]), e0[e] = int32_t(pe[e]);
        firstScalarEdge = 3;
    }
#endif
    for (int e = firstScalarEdge; e < Edges; ++e) {
        int64_t base = ea[e] * x0 + eb[e] * y0 + ec[e];
        int64_t lo = base + minI(ea[e] * spanX, 0) + minI(eb[e] * spanY, 0);
        int64_t hi = base + maxI(ea[e] * spanX, 0) + maxI(eb[e] * spanY, 0);
        if (hi < 0) return 0;
        bool allIn = lo >= 0;
        a[e] = allIn ? 0 : int32_t(ea[e]);
        b[e] = allIn ? 0 : int32_t(eb[e]);
        e0[e] = allIn ? 0 : int32_t(base);
    }
    // Per-lane offsets of each edge inside a stamp.
    I laneOffset[Edges][steps];
    for (int e = 0; e < Edges; ++e)
        for (int step = 0; step < steps; ++step)
            laneOffset[e][step] = I(a[e]) * L::loadI(&limits::kStampLaneX[step * W]) +
                                  I(b[e]) * L::loadI(&limits::kStampLaneY[step * W]);

    I stride[Edges]; // an edge's change from one stamp column to the next
    for (int e = 0; e < Edges; ++e) stride[e] = I(a[e] * limits::kStampW);
    const F refX(t.refX), refY(t.refY);
    // (Not stampWidth(float(limits::kStampW)): clang parses that as a function declaration.)
    const F stampWidth = F(float(limits::kStampW));
    const F tag = L::asFloat(typename L::I(int32_t(index))); // the triangle, for Phong
    uint64_t written = 0;
    const int lastColumn = (x1 - x0) / limits::kStampW;
    for (int sy = y0; sy <= y1; sy += limits::kStampH) {
        int32_t rowValue[Edges]; // at the row's first stamp
        for (int e = 0; e < Edges; ++e) rowValue[e] = e0[e] + b[e] * (sy - y0);
        // The stamp columns of this row that each edge leaves possibly covered: where its value
        // at the better of the row's pixel rows reaches 0 (exact per edge; the lanes decide).
        // Narrow bounds are cheaper to test stamp by stamp than to divide.
        int first = 0, last = lastColumn;
        if (lastColumn >= kSpanColumns) {
            for (int e = 0; e < Edges; ++e) {
                const int64_t best = int64_t(rowValue[e]) + maxI(b[e], 0) * (limits::kStampH - 1);
                if (a[e] == 0) {
                    if (best < 0) last = -1;
                } else if (a[e] > 0) {
                    if (best < 0) // first pixel column: ceil(-best / a)
                        first = int(maxI(first, ((a[e] - 1 - best) / a[e]) / limits::kStampW));
                } else { // last pixel column: floor(best / -a)
                    last = best < 0 ? -1 : int(minI(last, (best / -a[e]) / limits::kStampW));
                }
            }
            if (first > last) continue;
        }
        // Per step, at the row's first stamp: the edges in lanes, the lanes' pixel columns
        // (exact integers in floats, so stepping them by the stamp width is exact too), and the
        // planes' row parts.
        const int firstX = x0 + first * limits::kStampW;
        I edgeAt[Edges][steps];
        F columnAt[steps], depthRow[steps], rwRow[steps], q1Row[steps], q2Row[steps];
        for (int step = 0; step < steps; ++step) {
            const int lane = step * W;
            for (int e = 0; e < Edges; ++e)
                edgeAt[e][step] =
                    I(rowValue[e] + a[e] * (first * limits::kStampW)) + laneOffset[e][step];
            columnAt[step] = F(float(firstX)) + L::load(&limits::kStampLaneXf[lane]);
            const F fy = (F(float(sy)) + L::load(&limits::kStampLaneYf[lane])) - refY;
            depthRow[step] = planeRow<L>(t.depth, fy);
            rwRow[step] = planeRow<L>(t.rw, fy);
            q1Row[step] = planeRow<L>(t.q1, fy);
            q2Row[step] = planeRow<L>(t.q2, fy);
        }
        // (Offsets inside the tile are >= 0: unsigned division by the stamp size is a shift.)
        StampData* stamp = tile.stamps +
                           unsigned(sy - tile.y0) / limits::kStampH * limits::kStampsPerTileRow +
                           unsigned(firstX - tile.x0) / limits::kStampW;
        for (int sx = firstX; sx <= x0 + last * limits::kStampW; sx += limits::kStampW) {
            StampData& st = *stamp++;
            for (int step = 0; step < steps; ++step) {
                const int lane = step * W;
                I edge = edgeAt[0][step];
                for (int e = 1; e < Edges; ++e) edge = edge | edgeAt[e][step];
                auto mask = L::nonNegative(edge);
                // With the depth test, one branch on coverage and depth together (a separate
                // one on coverage alone made the teapot's raster 10% slower).
                if constexpr (!DepthTest)
                    if (!L::any(mask)) continue;

                const F fx = columnAt[step] - refX;
                F depth = planeAt<L>(t.depth, depthRow[step], fx);
                if constexpr (DepthTest) {
                    F old = L::load(st.d + lane);
                    mask = mask & (depth > old);
                    if (!L::any(mask)) continue;
                    L::store(st.d + lane, L::select(mask, depth, old));
                }

                // Perspective-correct barycentrics: lambda_i/w_i and 1/w are affine on screen.
                F invW = reciprocal<L>(planeAt<L>(t.rw, rwRow[step], fx));
                F b1 = planeAt<L>(t.q1, q1Row[step], fx) * invW;
                F b2 = planeAt<L>(t.q2, q2Row[step], fx) * invW;
                const unsigned bits = L::bits(mask);
                written += uint64_t(__builtin_popcount(bits));
                uint8_t& pendingBits = pending.stamp[&st - tile.stamps];
                if constexpr (Mode == FragMode::Phong) {
                    // Deferred: the barycentrics and the triangle wait in the color planes.
                    L::store(st.r + lane, L::select(mask, b1, L::load(st.r + lane)));
                    L::store(st.g + lane, L::select(mask, b2, L::load(st.g + lane)));
                    L::store(st.b + lane, L::select(mask, tag, L::load(st.b + lane)));
                    pendingBits = uint8_t(pendingBits | (bits << lane));
                    continue;
                }
                pendingBits = uint8_t(pendingBits & ~(bits << lane));
                const auto put = [&](float* plane, int k) {
                    const F value = interpolate<L>(t, k, b1, b2);
                    L::store(plane + lane, L::select(mask, value, L::load(plane + lane)));
                };
                put(st.r, kR);
                put(st.g, kG);
                put(st.b, kB);
                put(st.a, kA);
            }
            for (int step = 0; step < steps; ++step) {
                for (int e = 0; e < Edges; ++e) edgeAt[e][step] = edgeAt[e][step] + stride[e];
                columnAt[step] = columnAt[step] + stampWidth;
            }
        }
    }
    return written;
}

template <class L, bool DepthTest, int Edges>
uint64_t drawTriangleMode(const TriSetup& t, uint32_t index, const DrawStateK& ds,
                          const TileJob& tile, PendingBits& pending) {
    if (ds.mode == FragMode::Color)
        return drawTriangle<L, DepthTest, FragMode::Color, Edges>(t, index, tile, pending);
    return drawTriangle<L, DepthTest, FragMode::Phong, Edges>(t, index, tile, pending);
}

template <class L, int Edges>
uint64_t drawTriangleState(const TriSetup& t, uint32_t index, const DrawStateK& ds,
                           const TileJob& tile, PendingBits& pending) {
    return ds.depthTest ? drawTriangleMode<L, true, Edges>(t, index, ds, tile, pending)
                        : drawTriangleMode<L, false, Edges>(t, index, ds, tile, pending);
}

// A step whose lanes are all one triangle's pending fragments, lit in place (no packing).
template <class L, bool Perspective>
void lightStep(const TriSetup& t, const ShadeParams& sp, StampData& st, int lane, typename L::F b1,
               typename L::F b2) {
    typename L::F r, g, b, a;
    shadeVaryings<L, Perspective>(
        sp, [&](int k) { return interpolate<L>(t, k, b1, b2); }, r, g, b, a);
    L::store(st.r + lane, r);
    L::store(st.g + lane, g);
    L::store(st.b + lane, b);
    L::store(st.a + lane, a);
}

// The Phong draw states of a tile's triangles, for resolveDeferred's passes.
struct PhongStates {
    static constexpr int kMax = 8;
    const DrawStateK* state[kMax];
    int count = 0;
    bool overflow = false; // more than kMax: one pass for all

    void add(const DrawStateK* s) {
        if (count > 0 && state[count - 1] == s) return;
        for (int i = 0; i < count; ++i)
            if (state[i] == s) return;
        if (count == kMax)
            overflow = true;
        else
            state[count++] = s;
    }
};

// Lights the tile's pending Phong fragments (see the top of this file), clearing their bits in
// its copy of `pending`. Per step, the pending lanes of one triangle at a time: lit in place
// when they are the whole step (here, or by Lighting::stamps), else their barycentrics packed and
// their varyings interpolated into the queue (per lane the same operations either way, and as a
// Color fragment's). The queue and the stamp list hold one draw state: where several draws'
// fragments interleave, one pass per state lights them in full batches (past
// PhongStates::kMax states, one pass for all, flushing on each change). Returns the fragments
// lit.
template <class L, class Lighting>
uint64_t resolveDeferred(const TileJob& tile, PendingBits pending, const PhongStates& states) {
    using F = typename L::F;
    using I = typename L::I;
    using Q = FragmentQueue<L>;
    constexpr int W = L::size;
    constexpr unsigned stepLanes = (1u << W) - 1;
    static_assert(!Lighting::kStamps || W == limits::kStampSize, "stamps() takes whole stamps");
    Q queue;
    StampList list;
    uint64_t lit = 0;
    const int passes = states.overflow ? 1 : states.count;
    for (int pass = 0; pass < passes; ++pass) {
        const DrawStateK* only = passes > 1 ? states.state[pass] : nullptr;
        for (int s = 0; s < limits::kStampsPerTile; ++s) {
            const unsigned stampBits = pending.stamp[s];
            if (stampBits == 0) continue;
            StampData& st = tile.stamps[s];
            for (int lane = 0; lane < limits::kStampSize; lane += W) {
                unsigned left = (stampBits >> lane) & stepLanes;
                if (left == 0) continue;
                const I tags = L::asInt(L::load(st.b + lane));
                const F b1 = L::load(st.r + lane), b2 = L::load(st.g + lane);
                do {
                    const auto index =
                        __builtin_bit_cast(int32_t, st.b[lane + __builtin_ctz(left)]);
                    const unsigned bits = left & L::bits(L::equal(tags, I(index)));
                    left &= ~bits;
                    const TriSetup& t = *tile.tris[index];
                    const DrawStateK& ds = tile.states[t.state];
                    if (only != nullptr && &ds != only) continue; // another pass's
                    // Lit from here on (its planes then hold colors, no more barycentrics).
                    pending.stamp[s] = uint8_t(pending.stamp[s] & ~(bits << lane));
                    lit += unsigned(__builtin_popcount(bits));
                    if constexpr (Lighting::kStamps)
                        if (bits == stepLanes) {
                            if (list.state != &ds || list.count == StampList::kCapacity) {
                                list.flush(&Lighting::stamps);
                                list.state = &ds;
                            }
                            list.stamps[list.count] = &st;
                            list.tris[list.count++] = &t;
                            break;
                        }
                    if constexpr (Lighting::kOwn)
                        if (bits == stepLanes) {
                            if (ds.perspective)
                                lightStep<L, true>(t, ds.shade, st, lane, b1, b2);
                            else
                                lightStep<L, false>(t, ds.shade, st, lane, b1, b2);
                            break;
                        }
                    if (queue.state != &ds) {
                        lightQueued<L, Lighting>(queue);
                        queue.state = &ds;
                    }
                    if (queue.fragments + W > Q::kCapacity) lightQueued<L, Lighting>(queue);
                    // The barycentrics packed (two permutes, not one per varying).
                    const auto pack = L::compressing(bits);
                    const F p1 = L::permute(b1, pack), p2 = L::permute(b2, pack);
                    const auto put = [&](int k) {
                        L::storeu(queue.v[k] + queue.fragments, interpolate<L>(t, k, p1, p2));
                    };
                    // (Varyings kR..kNz always, kEx..kEz under perspective: enum order.)
                    for (int k = kR; k <= kNz; ++k) put(k);
                    if (ds.perspective)
                        for (int k = kEx; k <= kEz; ++k) put(k);
                    queue.stamp[queue.steps] = &st;
                    queue.lane[queue.steps] = uint8_t(lane);
                    queue.bits[queue.steps] = uint8_t(bits);
                    ++queue.steps;
                    queue.fragments += __builtin_popcount(bits);
                } while (left != 0);
            }
        }
    }
    lightQueued<L, Lighting>(queue);
    if constexpr (Lighting::kStamps) list.flush(&Lighting::stamps);
    return lit;
}

// Writes the clear values into the tile's lazy planes, in whole vectors.
template <class L> void fillLazyPlanes(const TileJob& tile) {
    using F = typename L::F;
    const F d(tile.clearDepth), r(tile.clearRgba[0]), g(tile.clearRgba[1]), b(tile.clearRgba[2]),
        a(tile.clearRgba[3]);
    const bool depth = tile.lazy & kLazyDepth, color = tile.lazy & kLazyColor;
    for (StampData* st = tile.stamps; st != tile.stamps + limits::kStampsPerTile; ++st)
        for (int lane = 0; lane < limits::kStampSize; lane += L::size) {
            if (depth) L::store(st->d + lane, d);
            if (color) {
                L::store(st->r + lane, r);
                L::store(st->g + lane, g);
                L::store(st->b + lane, b);
                L::store(st->a + lane, a);
            }
        }
}

template <class L, class Lighting> FragmentCounts renderTileKernel(const TileJob& tile) {
    // A tile's triangles are a sparse, ascending subset of the frame's: each one's record
    // (several cache lines) would be a miss to memory where small triangles are many, so the
    // records a few triangles ahead are fetched while this one is drawn.
    constexpr size_t kAhead = 4;
    const auto prefetch = [&](size_t i) {
        const char* p = reinterpret_cast<const char*>(tile.tris[i]);
        // Every line the record touches: records are 8-byte aligned, so one may span five.
        for (size_t at = 0; at < sizeof(TriSetup) + 63; at += 64) __builtin_prefetch(p + at);
    };
    for (size_t i = 0; i < kAhead && i < tile.count; ++i) prefetch(i);
    if (tile.lazy) fillLazyPlanes<L>(tile);
    PendingBits pending{};
    DepthBounds bounds(tile);
    PhongStates phong;
    FragmentCounts counts{};
    const bool borders = tile.frameW % limits::kStampW != 0 || tile.frameH % limits::kStampH != 0;
    for (size_t i = 0; i < tile.count; ++i) {
        if (i + kAhead < tile.count) prefetch(i + kAhead);
        const TriSetup& t = *tile.tris[i];
        const DrawStateK& ds = tile.states[t.state];
        // Triangles whose box (in the frame) is smaller than a block cost less to draw than to
        // test; they mark only the block of their box's first pixel in the tile written (the
        // marks steer when a bound is taken again, not what is drawn).
        const bool big = (t.maxX - t.minX + 1) * (t.maxY - t.minY + 1) >= kDepthBoundsArea;
        if (ds.depthTest && big && bounds.hides<L>(t, tile)) {
            ++counts.skipped;
            continue;
        }
        if (ds.mode == FragMode::Phong) phong.add(&ds);
        const auto index = uint32_t(i);
        const uint64_t written =
            borders ? drawTriangleState<L, kRasterEdges>(t, index, ds, tile, pending)
                    : drawTriangleState<L, 3>(t, index, ds, tile, pending);
        if (ds.depthTest && written != 0) bounds.wrote(t, tile, big);
        counts.written += written;
    }
    if (phong.count > 0) counts.lit = resolveDeferred<L, Lighting>(tile, pending, phong);
    return counts;
}
