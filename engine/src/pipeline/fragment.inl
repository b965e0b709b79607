// fragment.inl — the fragment stage: each pixel a tile's pass wrote is shaded once (included by
// kernels_<isa>.cpp, inside gz::GZ_ISA, after raster.inl).
//
// Consumes: the tile's visibility buffer (raster.inl: per pixel its visible triangle, and the
// pixels written) and the triangles' records and varyings. Produces: the tile's colors in the
// frame's format. Lighting a pixel is a function of its visible fragment alone, and without
// blending a pixel's color is its last fragment's, so shading only the visible fragment gives
// every bit shading each fragment as it was drawn would: fragments that later ones hide are
// never interpolated or lit.
//
// The pixels pending here are those a Phong fragment wrote last (a Color fragment's colors are
// interpolated by the raster as it passes the depth test, at the same barycentrics: measured
// faster than a second pass over them, bench/README.md). Per step of a pair, the pending lanes
// of one triangle at a time: the perspective-correct barycentrics from the triangle's planes
// (the raster's own operations), the interpolated varyings and the lighting. A step wholly of
// one triangle is lit in place; one split between triangles has its lanes packed into a
// FragmentQueue, lit on full vectors there and spread back.

// Varying k of triangle t at barycentrics (b1, b2) (raster.inl interpolate).
template <class L>
inline typename L::F interpolate(const TriSetup& t, int k, typename L::F b1, typename L::F b2) {
    using F = typename L::F;
    const float* v = t.varyings;
    const int n = t.varyingCount;
    return interpolate<L>(F(v[k]), F(v[n + k]), F(v[2 * n + k]), b1, b2);
}

// Phong fragments between their varyings and the lighting: the pending lanes of a step that
// belong to one triangle are packed here (small triangles cover few lanes of a pair), so the
// lighting runs on full vectors; lit, they are spread back to their pairs. Fragments of one
// draw state wait here, lit when the queue is full or the next fragment has another state.
template <class L> struct FragmentQueue {
    static constexpr int kCapacity = 256; // fragments, a multiple of every width
    static constexpr int kPad = limits::kMaxLanes;
    static_assert(kCapacity % kPad == 0 && kPad % L::size == 0, "whole vectors, aligned loads");
    // Per varying, the packed fragments and room for one vector past the last one.
    alignas(64) float v[kVaryings][kCapacity + kPad];
    // Per queued step: its pair's colors, its first lane there and its lanes.
    float* color[kCapacity];
    uint8_t lane[kCapacity];
    uint16_t bits[kCapacity];
    const DrawStateK* state = nullptr;
    int fragments = 0, steps = 0;
};

// Lights the queued fragments and spreads them back to their pairs (an RGBA8 frame's words are
// packed on the full vectors, so each step takes one vector back rather than four).
template <class L, ColorFormat Format, bool Perspective> void lightQueued(FragmentQueue<L>& q) {
    using F = typename L::F;
    if (q.steps == 0) return;
    // The last vector's lanes past the last fragment are lit too, and dropped: zeros there.
    for (int k = 0; k < kVaryings; ++k) L::storeu(q.v[k] + q.fragments, F(0.f));
    const ShadeParams& sp = q.state->shade;
    for (int i = 0; i < q.fragments; i += L::size) {
        F ex(0.f), ey(0.f), ez(0.f);
        if constexpr (Perspective)
            ex = L::load(q.v[kEx] + i), ey = L::load(q.v[kEy] + i), ez = L::load(q.v[kEz] + i);
        F r = L::load(q.v[kR] + i), g = L::load(q.v[kG] + i), b = L::load(q.v[kB] + i);
        shadeFragment<L, Perspective>(sp, L::load(q.v[kNx] + i), L::load(q.v[kNy] + i),
                                      L::load(q.v[kNz] + i), ex, ey, ez, r, g, b);
        if constexpr (Format == ColorFormat::Rgba8) { // packed here, on full vectors, into kR
            const F a = L::load(q.v[kA] + i);
            L::store(q.v[kR] + i, L::asFloat(rgba8Word<L>(r, g, b, a)));
        } else {
            L::store(q.v[kR] + i, r);
            L::store(q.v[kG] + i, g);
            L::store(q.v[kB] + i, b);
        }
    }
    for (int step = 0, at = 0; step < q.steps; ++step) {
        const unsigned bits = q.bits[step];
        const auto spread = L::expanding(bits);
        const auto value = [&](int k) { return L::permute(L::loadu(q.v[k] + at), spread); };
        const auto mask = L::fromBits(bits);
        if constexpr (Format == ColorFormat::Rgba8)
            storeRgba8<L>(q.color[step], q.lane[step], mask, L::asInt(value(kR)));
        else
            storeColor<L, Format>(q.color[step], q.lane[step], mask, value(kR), value(kG),
                                  value(kB), value(kA));
        at += __builtin_popcount(bits);
    }
    q.fragments = 0;
    q.steps = 0;
}

template <class L, ColorFormat Format> void flushQueue(FragmentQueue<L>& q) {
    if (q.steps == 0) return;
    if (q.state->perspective)
        lightQueued<L, Format, true>(q);
    else
        lightQueued<L, Format, false>(q);
}

// Fetches the cache lines of pair `pair` of the next tile's planes (TileJob::nextDepth): one
// pair's per pair this pass visits, so the next tile's 32 KiB (RGBA8) of misses overlap this
// tile's lighting instead of stalling that tile's first writes (its lazy fill, its raster).
// Without them sphere_8k was 8% slower at avx512, and spreading them over the triangles' raster
// instead was slower too (bench/README.md).
template <ColorFormat Format> inline void prefetchNextTile(const TileJob& tile, int pair) {
    if (tile.nextDepth == nullptr) return;
    constexpr int kLine = 64 / sizeof(float), colorFloats = colorFloatsPerPair(Format);
    static_assert(limits::kPairSize == kLine && colorFloats % kLine == 0, "whole lines a pair");
    __builtin_prefetch(tile.nextDepth + pair * limits::kPairSize, 1, 3);
    const float* color = tile.nextColor + pair * colorFloats;
    for (int at = 0; at < colorFloats; at += kLine) __builtin_prefetch(color + at, 1, 3);
}

// Shades every pixel the pass wrote. Returns the fragments lit (Phong's).
template <class L, ColorFormat Format>
uint64_t shadeVisible(const TileJob& tile, const Visibility& vis) {
    using F = typename L::F;
    using I = typename L::I;
    using Q = FragmentQueue<L>;
    constexpr int W = L::size, steps = limits::kPairSize / W;
    constexpr unsigned stepLanes = (1u << W) - 1;
    Q queue;
    uint64_t lit = 0;
    for (int pair = 0; pair < limits::kPairsPerTile; ++pair) {
        prefetchNextTile<Format>(tile, pair);
        const unsigned pairBits = vis.written[pair];
        if (pairBits == 0) continue;
        const int x = tile.x0 + pair % limits::kPairsPerTileRow * limits::kPairW;
        const int y = tile.y0 + pair / limits::kPairsPerTileRow * limits::kPairH;
        float* color = tile.color + size_t(pair) * colorFloatsPerPair(Format);
        const float* ids = vis.id + pair * limits::kPairSize;
        for (int step = 0; step < steps; ++step) {
            const int lane = step * W;
            unsigned left = (pairBits >> lane) & stepLanes;
            if (left == 0) continue;
            const I tags = L::asInt(L::load(ids + lane));
            // The lanes' pixel centers as the raster takes them: integers in float, exact.
            const F column = F(float(x)) + L::load(&limits::kPairLaneXf[lane]);
            const F row = F(float(y)) + L::load(&limits::kPairLaneYf[lane]);
            do {
                const auto index = __builtin_bit_cast(int32_t, ids[lane + __builtin_ctz(left)]);
                const unsigned bits = left & L::bits(L::equal(tags, I(index)));
                left &= ~bits;
                const TriSetup& t = *tile.tris[index];
                const DrawStateK& ds = tile.states[t.state];
                const F fx = column - F(t.refX), fy = row - F(t.refY);
                F b1, b2;
                barycentrics<L>(t, planeRow<L>(t.rw, fy), planeRow<L>(t.q1, fy),
                                planeRow<L>(t.q2, fy), fx, b1, b2);
                const auto field = [&](int k) { return interpolate<L>(t, k, b1, b2); };
                lit += unsigned(__builtin_popcount(bits));
                if (bits == stepLanes) { // the whole step: lit in place
                    F r, g, b, a;
                    if (ds.perspective)
                        shadeVaryings<L, true>(ds.shade, field, r, g, b, a);
                    else
                        shadeVaryings<L, false>(ds.shade, field, r, g, b, a);
                    storeColor<L, Format>(color, lane, L::fromBits(bits), r, g, b, a);
                    continue;
                }
                if (queue.state != &ds) {
                    flushQueue<L, Format>(queue);
                    queue.state = &ds;
                }
                if (queue.fragments + W > Q::kCapacity) flushQueue<L, Format>(queue);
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
                queue.color[queue.steps] = color;
                queue.lane[queue.steps] = uint8_t(lane);
                queue.bits[queue.steps] = uint16_t(bits);
                ++queue.steps;
                queue.fragments += __builtin_popcount(bits);
            } while (left != 0);
        }
    }
    flushQueue<L, Format>(queue);
    return lit;
}
