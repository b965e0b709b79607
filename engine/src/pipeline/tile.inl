// tile.inl — one tile's pass (included by kernels_<isa>.cpp, inside gz::GZ_ISA, after
// raster.inl and fragment.inl): its lazy planes filled, its triangles rasterized in submission
// order into its depth and visibility buffer (Color fragments written as they pass the depth
// test), then each visible Phong pixel shaded once.
//
// Consumes: a TileJob (raster.h). Produces: the tile's depth and colors, and FragmentCounts.

// Writes the clear values into the tile's lazy planes, in whole vectors.
template <class L, ColorFormat Format> void fillLazyPlanes(const TileJob& tile) {
    using F = typename L::F;
    using I = typename L::I;
    if (tile.lazy & kLazyDepth) {
        const F d(tile.clearDepth);
        for (int i = 0; i < limits::kPixelsPerTile; i += L::size) L::store(tile.depth + i, d);
    }
    if (!(tile.lazy & kLazyColor)) return;
    const float* c = tile.clearRgba;
    if constexpr (Format == ColorFormat::Rgba32F) {
        for (int pair = 0; pair < limits::kPairsPerTile; ++pair) {
            float* p = tile.color + pair * 4 * limits::kPairSize;
            for (int ch = 0; ch < 4; ++ch)
                for (int lane = 0; lane < limits::kPairSize; lane += L::size)
                    L::store(p + ch * limits::kPairSize + lane, F(c[ch]));
        }
    } else {
        const I word = rgba8Word<L>(F(c[0]), F(c[1]), F(c[2]), F(c[3]));
        for (int i = 0; i < limits::kPixelsPerTile; i += L::size)
            L::store(tile.color + i, L::asFloat(word));
    }
}

template <class L, ColorFormat Format> FragmentCounts renderTileFormat(const TileJob& tile) {
    // A tile's triangles are a sparse, ascending subset of the frame's: each one's record (two
    // cache lines) and its varyings (apart) would be misses to memory where small triangles are
    // many. So the records kAhead triangles ahead are fetched while this one is drawn, and the
    // varyings of those kVaryingsAhead ahead, whose records have arrived by then (their pointer
    // is in the record). (The helpers are inlined by force: GCC 12 judges a function that only
    // prefetches free of effects and drops the calls it does not inline early.)
    constexpr size_t kAhead = 6, kVaryingsAhead = 3;
    const auto prefetch = [&](size_t i) __attribute__((always_inline)) {
        const char* p = reinterpret_cast<const char*>(tile.tris[i]);
        __builtin_prefetch(p);
        __builtin_prefetch(p + 64);
    };
    // The cache lines a record's varyings touch (at most 3: the first, the next and the last,
    // which may repeat one), unless the record follows the one before in memory: the hardware's
    // prefetcher has them then (a mesh's triangles in order), and reading the record's pointer
    // early costs more than it saves.
    const auto prefetchVaryings = [&](size_t i) __attribute__((always_inline)) {
        const TriSetup* t = tile.tris[i];
        if (i > 0 && t == tile.tris[i - 1] + 1) return;
        const char* first = reinterpret_cast<const char*>(t->varyings);
        __builtin_prefetch(first);
        __builtin_prefetch(first + 64);
        __builtin_prefetch(reinterpret_cast<const char*>(t->varyings + 3 * t->varyingCount) - 1);
    };
    for (size_t i = 0; i < kAhead && i < tile.count; ++i) prefetch(i);
    for (size_t i = 0; i < kVaryingsAhead && i < tile.count; ++i) prefetchVaryings(i);
    if (tile.lazy) fillLazyPlanes<L, Format>(tile);
    // The visibility buffer: its ids are read only where `written` says so.
    Visibility vis;
    for (uint16_t& w : vis.written) w = 0;
    DepthBounds bounds(tile);
    FragmentCounts counts{};
    const bool borders = tile.frameW % limits::kPairW != 0 || tile.frameH % limits::kPairH != 0;
    for (size_t i = 0; i < tile.count; ++i) {
        if (i + kAhead < tile.count) prefetch(i + kAhead);
        if (i + kVaryingsAhead < tile.count) prefetchVaryings(i + kVaryingsAhead);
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
        const auto index = uint32_t(i);
        const uint64_t written =
            borders ? drawTriangleState<L, Format, kRasterEdges>(t, index, ds, tile, vis)
                    : drawTriangleState<L, Format, 3>(t, index, ds, tile, vis);
        if (ds.depthTest && written != 0) bounds.wrote(t, tile, big);
        counts.written += written;
    }
    counts.lit = shadeVisible<L, Format>(tile, vis);
    return counts;
}

template <class L> FragmentCounts renderTileKernel(const TileJob& tile) {
    return tile.format == ColorFormat::Rgba8 ? renderTileFormat<L, ColorFormat::Rgba8>(tile)
                                             : renderTileFormat<L, ColorFormat::Rgba32F>(tile);
}
