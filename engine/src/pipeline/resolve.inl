// resolve.inl — a tile's color or depth out to a linear image (included by kernels_<isa>.cpp,
// inside gz::GZ_ISA).
//
// Consumes: a ResolveJob (raster.h): the tile's pair-major plane. Produces: its rows in the
// image, in the image's format: RGBA8 words as 4 bytes per pixel, RGBA32F as 4 floats per
// pixel, depth as one float. A pair's row of 8 pixels is lanes kPairLane.lane[y][0..7]: whole
// pairs copy with those lanes as constants (unrolled), cut ones pixel by pixel.

template <class Put> inline void forEachPairPixel(const ResolveJob& j, Put&& put) {
    constexpr int kW = limits::kPairW, kH = limits::kPairH;
    for (int py = 0; py * kH < j.rows; ++py)
        for (int px = 0; px * kW < j.columns; ++px) {
            const int pair = py * limits::kPairsPerTileRow + px;
            const int x0 = px * kW, y0 = py * kH;
            if (x0 + kW <= j.columns && y0 + kH <= j.rows) {
                for (int y = 0; y < kH; ++y)
                    for (int x = 0; x < kW; ++x)
                        put(pair, limits::kPairLane.lane[y][x], x0 + x, y0 + y);
                continue;
            }
            for (int y = 0; y < kH && y0 + y < j.rows; ++y)
                for (int x = 0; x < kW && x0 + x < j.columns; ++x)
                    put(pair, limits::kPairLane.lane[y][x], x0 + x, y0 + y);
        }
}

template <class L> void resolveKernel(const ResolveJob& j) {
    constexpr int n = limits::kPairSize;
    unsigned char* out = j.out;
    const size_t stride = j.stride;
    if (j.depth) {
        const auto put = [&](int pair, int lane, int x, int y) {
            const float d = j.lazy ? j.clear[0] : j.planes[pair * n + lane];
            __builtin_memcpy(out + size_t(y) * stride + size_t(x) * 4, &d, 4);
        };
        forEachPairPixel(j, put);
    } else if (j.format == ColorFormat::Rgba8) {
        // The clear color's word, as the tile kernel stores it.
        const uint32_t clear =
            j.lazy ? uint32_t(rgba8Word<Scalar>(j.clear[0], j.clear[1], j.clear[2], j.clear[3]))
                   : 0u;
        const auto put = [&](int pair, int lane, int x, int y) {
            uint32_t w = clear;
            if (!j.lazy) __builtin_memcpy(&w, j.planes + pair * n + lane, 4);
            __builtin_memcpy(out + size_t(y) * stride + size_t(x) * 4, &w, 4);
        };
        forEachPairPixel(j, put);
    } else {
        const auto put = [&](int pair, int lane, int x, int y) {
            float rgba[4];
            for (int c = 0; c < 4; ++c)
                rgba[c] = j.lazy ? j.clear[c] : j.planes[pair * 4 * n + c * n + lane];
            __builtin_memcpy(out + size_t(y) * stride + size_t(x) * 16, rgba, 16);
        };
        forEachPairPixel(j, put);
    }
}
