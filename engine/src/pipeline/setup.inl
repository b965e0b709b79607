// setup.inl — the fast path of triangle setup in AVX2 double lanes (included by kernels_avx2.cpp).
//
// Consumes: a SetupJob (kernels.h). Produces: the records of the triangles from job.first on, in
// order, up to the first triangle with a corner outside a clip plane (setup.cpp clips or culls
// it and calls again). Four
// triangles at a time, with the operations of setup.cpp's scalar emitter in the same order, in
// IEEE double lanes: the records have the same bits. Where the scalar code computes in int64
// (snapped coordinates, edge constants, area, bounds), the lanes compute in double on integers
// below 2^53, where every sum, product and division by 256 is exact (pipeline_limits.h bounds
// snapped coordinates by 3*2^20, so products stay below 2^46), and llrint is the round-to-
// nearest-even of a magic-number add.

namespace setup4 {

using D = __m256d;

inline D splat(double v) { return _mm256_set1_pd(v); }
inline D add(D a, D b) { return _mm256_add_pd(a, b); }
inline D sub(D a, D b) { return _mm256_sub_pd(a, b); }
inline D mul(D a, D b) { return _mm256_mul_pd(a, b); }
inline D div(D a, D b) { return _mm256_div_pd(a, b); }
inline D minD(D a, D b) { return _mm256_min_pd(a, b); }
inline D maxD(D a, D b) { return _mm256_max_pd(a, b); }
inline D ge(D a, D b) { return _mm256_cmp_pd(a, b, _CMP_GE_OQ); }
inline D gt(D a, D b) { return _mm256_cmp_pd(a, b, _CMP_GT_OQ); }
inline D eq(D a, D b) { return _mm256_cmp_pd(a, b, _CMP_EQ_OQ); }
inline D lt(D a, D b) { return _mm256_cmp_pd(a, b, _CMP_LT_OQ); }
inline D both(D a, D b) { return _mm256_and_pd(a, b); }
inline D either(D a, D b) { return _mm256_or_pd(a, b); }
inline D pick(D mask, D a, D b) { return _mm256_blendv_pd(b, a, mask); }
inline unsigned bits(D mask) { return unsigned(_mm256_movemask_pd(mask)); }
// Finite: |v| < inf (false for NaN).
inline D finite(D v) {
    const D abs = _mm256_andnot_pd(splat(-0.0), v);
    return lt(abs, splat(INFINITY));
}
// llrint for |v| < 2^51, in the default rounding mode (round to nearest even).
inline D rint(D v) {
    const D magic = splat(6755399441055744.0); // 1.5 * 2^52
    return sub(add(v, magic), magic);
}
// v / 256, exactly: a multiply by the power of two 2^-8 (a division takes several times as long).
inline D div256(D v) { return mul(v, splat(1.0 / 256.0)); }
// floorDiv(v, 256) of setup.cpp for integer-valued v: v / 256 is exact, then floor.
inline D floorDiv256(D v) { return _mm256_floor_pd(div256(v)); }

// PlaneBasis::of of setup.cpp, lane by lane.
struct Basis {
    D dx1, dy1, dx2, dy2, invDet;
    void of(const D f[3], D& a0, D& dx, D& dy) const {
        const D df1 = sub(f[1], f[0]), df2 = sub(f[2], f[0]);
        a0 = f[0];
        dx = mul(sub(mul(df1, dy2), mul(df2, dy1)), invDet);
        dy = mul(sub(mul(df2, dx1), mul(df1, dx2)), invDet);
    }
};

// The record's varyings where corners c, c + 1 and c + 2 lie side by side in every plane (meshes
// without indices): each plane's three values in one load, transposed to one vector per corner
// (lane k: varying k), and the same float subtractions as the lane-by-lane loop, so the same bits.
// All kVaryings of v0, d1 and d2 land in `out` (v0 at out[0], d1 at out[16], d2 at out[32]).
inline void consecutiveVaryings(const float* const* plane, size_t c, bool swapped, float* out) {
    float* const v0 = out;
    float* const d1 = out + 16;
    float* const d2 = out + 32;
    static_assert(kVaryings == 10, "two groups of four in 256 bits, then two");
    const __m128i three = _mm_setr_epi32(-1, -1, -1, 0); // the fourth value may lie past a plane
    const auto row = [&](int k) { return _mm_maskload_ps(plane[k] + c, three); };
    // Row i: varying i's corners (low half) and varying 4 + i's (high half). Transposed per half:
    // (r0[j], r1[j], r2[j], r3[j]) is corner j.
    __m256 r[4];
    for (int i = 0; i < 4; ++i) r[i] = _mm256_set_m128(row(4 + i), row(i));
    const __m256 t0 = _mm256_unpacklo_ps(r[0], r[1]), t1 = _mm256_unpackhi_ps(r[0], r[1]);
    const __m256 t2 = _mm256_unpacklo_ps(r[2], r[3]), t3 = _mm256_unpackhi_ps(r[2], r[3]);
    const __m256 c0 = _mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(1, 0, 1, 0));
    const __m256 c1 = _mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(3, 2, 3, 2));
    const __m256 c2 = _mm256_shuffle_ps(t1, t3, _MM_SHUFFLE(1, 0, 1, 0));
    const __m256 swap = _mm256_castsi256_ps(_mm256_set1_epi32(swapped ? -1 : 0));
    _mm256_storeu_ps(v0, c0);
    _mm256_storeu_ps(d1, _mm256_sub_ps(_mm256_blendv_ps(c1, c2, swap), c0));
    _mm256_storeu_ps(d2, _mm256_sub_ps(_mm256_blendv_ps(c2, c1, swap), c0));
    // Varyings 8 and 9: (a0, b0, a1, b1) and (a2, b2, ...), the low two lanes per corner.
    const __m128 r8 = row(8), r9 = row(9);
    const __m128 lo = _mm_unpacklo_ps(r8, r9), hi = _mm_unpackhi_ps(r8, r9);
    const __m128 e1 = _mm_movehl_ps(lo, lo), e2 = hi;
    const __m128 swap4 = _mm256_castps256_ps128(swap);
    _mm_storel_pi(reinterpret_cast<__m64*>(v0 + 8), lo);
    _mm_storel_pi(reinterpret_cast<__m64*>(d1 + 8), _mm_sub_ps(_mm_blendv_ps(e1, e2, swap4), lo));
    _mm_storel_pi(reinterpret_cast<__m64*>(d2 + 8), _mm_sub_ps(_mm_blendv_ps(e2, e1, swap4), lo));
}

} // namespace setup4

inline SetupDone setupKernel(const SetupJob& job) {
    using namespace setup4;
    const double halfW = 0.5 * job.width, halfH = 0.5 * job.height;
    const D gx = splat(job.guardX), gy = splat(job.guardY), zero = splat(0.0);
    size_t written = 0;
    for (size_t g = 0; g < job.count; g += 4) {
        const size_t lanes = job.count - g < 4 ? job.count - g : 4;
        // Clip positions of corner k, component c (x, y, z, w), lane j; a short group repeats
        // its last triangle.
        // (Inserted lane by lane into registers: four scalar stores read back as one vector
        // would stall on store forwarding.)
        size_t vi[3][4];
        for (size_t j = 0; j < 4; ++j) {
            const size_t t = job.first + g + (j < lanes ? j : lanes - 1);
            for (int k = 0; k < 3; ++k) vi[k][j] = job.indices ? job.indices[3 * t + k] : 3 * t + k;
        }
        D p[3][4];
        for (int k = 0; k < 3; ++k)
            for (int c = 0; c < 4; ++c) {
                const float* plane = job.clip[c];
                p[k][c] = _mm256_cvtps_pd(_mm_setr_ps(plane[vi[k][0]], plane[vi[k][1]],
                                                      plane[vi[k][2]], plane[vi[k][3]]));
            }

        // Inside every clip plane (ClipPlanes::distance >= 0), corner by corner.
        D inside = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
        for (int k = 0; k < 3; ++k) {
            const D x = p[k][0], y = p[k][1], z = p[k][2], w = p[k][3];
            const D in6[6] = {add(w, z),          sub(w, z),          add(mul(gx, w), x),
                              sub(mul(gx, w), x), add(mul(gy, w), y), sub(mul(gy, w), y)};
            for (const D d : in6) inside = both(inside, ge(d, zero));
        }
        // The group's first triangle is the clipper's: back to the caller before any more work.
        if (!(bits(inside) & 1u)) return {g, written};

        // TriangleEmitter::emit: project and snap.
        D keep = inside;
        D X[3], Y[3], depth[3], invW[3];
        for (int k = 0; k < 3; ++k) {
            const D w = p[k][3];
            keep = both(keep, gt(w, zero));
            invW[k] = div(splat(1.0), w);
            const D xs = mul(add(mul(p[k][0], invW[k]), splat(1.0)), splat(halfW));
            const D ys = mul(sub(splat(1.0), mul(p[k][1], invW[k])), splat(halfH));
            depth[k] = mul(_mm256_xor_pd(p[k][2], splat(-0.0)), invW[k]);
            keep = both(keep, both(both(finite(xs), finite(ys)), finite(depth[k])));
            // Lanes not kept may hold anything here; they are masked below.
            X[k] = rint(mul(pick(keep, xs, zero), splat(limits::kSubPixel)));
            Y[k] = rint(mul(pick(keep, ys, zero), splat(limits::kSubPixel)));
        }
        const D area =
            add(mul(sub(Y[0], Y[1]), sub(X[2], X[0])), mul(sub(X[1], X[0]), sub(Y[2], Y[0])));
        keep = both(keep, _mm256_cmp_pd(area, zero, _CMP_NEQ_OQ));
        const D swap = lt(area, zero);
        const auto swap12 = [&](D(&v)[3]) {
            const D v1 = v[1];
            v[1] = pick(swap, v[2], v[1]);
            v[2] = pick(swap, v1, v[2]);
        };
        swap12(X), swap12(Y), swap12(depth), swap12(invW);

        // Bounds: pixels whose centers can lie inside.
        const D minX = minD(minD(X[0], X[1]), X[2]), maxX = maxD(maxD(X[0], X[1]), X[2]);
        const D minY = minD(minD(Y[0], Y[1]), Y[2]), maxY = maxD(maxD(Y[0], Y[1]), Y[2]);
        const D bx0 = maxD(floorDiv256(add(minX, splat(-128.0 + 255.0))), zero);
        const D by0 = maxD(floorDiv256(add(minY, splat(-128.0 + 255.0))), zero);
        const D bx1 = minD(floorDiv256(sub(maxX, splat(128.0))), splat(job.width - 1.0));
        const D by1 = minD(floorDiv256(sub(maxY, splat(128.0))), splat(job.height - 1.0));
        keep = both(keep,
                    both(_mm256_cmp_pd(bx0, bx1, _CMP_LE_OQ), _mm256_cmp_pd(by0, by1, _CMP_LE_OQ)));

        // Edges: edge e is opposite corner e.
        D ea[3], eb[3], ec[3];
        for (int e = 0; e < 3; ++e) {
            const int i = (e + 1) % 3, j = (e + 2) % 3;
            ea[e] = sub(Y[i], Y[j]);
            eb[e] = sub(X[j], X[i]);
            const D topLeft = either(gt(ea[e], zero), both(eq(ea[e], zero), gt(eb[e], zero)));
            const D C =
                sub(add(mul(ea[e], sub(splat(128.0), X[i])), mul(eb[e], sub(splat(128.0), Y[i]))),
                    pick(topLeft, zero, splat(1.0)));
            ec[e] = floorDiv256(C);
        }

        // Planes relative to the snapped corner 0.
        static_assert(limits::kSubPixel == 256);
        D x[3], y[3];
        for (int k = 0; k < 3; ++k) {
            x[k] = div256(X[k]);
            y[k] = div256(Y[k]);
        }
        Basis basis{sub(x[1], x[0]), sub(y[1], y[0]), sub(x[2], x[0]), sub(y[2], y[0]), zero};
        basis.invDet = div(splat(1.0), sub(mul(basis.dx1, basis.dy2), mul(basis.dx2, basis.dy1)));
        const D q1[3] = {zero, invW[1], zero}, q2[3] = {zero, zero, invW[2]};
        D plane[4][3]; // depth, rw, q1, q2: a0, dx, dy
        basis.of(depth, plane[0][0], plane[0][1], plane[0][2]);
        basis.of(invW, plane[1][0], plane[1][1], plane[1][2]);
        basis.of(q1, plane[2][0], plane[2][1], plane[2][2]);
        basis.of(q2, plane[3][0], plane[3][1], plane[3][2]);

        // Out, lane by lane.
        alignas(16) int32_t ia[3][4], ib[3][4], bounds[4][4];
        alignas(32) double dc[3][4];
        alignas(16) float ref[2][4], pl[4][3][4];
        for (int e = 0; e < 3; ++e) {
            _mm_store_si128(reinterpret_cast<__m128i*>(ia[e]), _mm256_cvtpd_epi32(ea[e]));
            _mm_store_si128(reinterpret_cast<__m128i*>(ib[e]), _mm256_cvtpd_epi32(eb[e]));
            _mm256_store_pd(dc[e], ec[e]);
        }
        const D b4[4] = {bx0, by0, bx1, by1};
        for (int k = 0; k < 4; ++k)
            _mm_store_si128(reinterpret_cast<__m128i*>(bounds[k]), _mm256_cvtpd_epi32(b4[k]));
        _mm_store_ps(ref[0], _mm256_cvtpd_ps(sub(x[0], splat(0.5))));
        _mm_store_ps(ref[1], _mm256_cvtpd_ps(sub(y[0], splat(0.5))));
        for (int k = 0; k < 4; ++k)
            for (int c = 0; c < 3; ++c) _mm_store_ps(pl[k][c], _mm256_cvtpd_ps(plane[k][c]));
        const unsigned kept = bits(keep), clip = ~bits(inside), swapped = bits(swap);
        for (size_t j = 0; j < lanes; ++j) {
            if (clip & (1u << j)) return {g + j, written};
            if (!(kept & (1u << j))) continue;
            TriSetup& t = job.out[written];
            float* const vary = job.varyingsOut + written * 3 * size_t(job.varyingCount);
            ++written;
            for (int e = 0; e < 3; ++e) {
                t.a[e] = ia[e][j];
                t.b[e] = ib[e][j];
                t.c[e] = int64_t(dc[e][j]);
            }
            t.minX = int16_t(bounds[0][j]), t.minY = int16_t(bounds[1][j]);
            t.maxX = int16_t(bounds[2][j]), t.maxY = int16_t(bounds[3][j]);
            t.refX = ref[0][j], t.refY = ref[1][j];
            Plane* planes[4] = {&t.depth, &t.rw, &t.q1, &t.q2};
            for (int k = 0; k < 4; ++k) *planes[k] = Plane{pl[k][0][j], pl[k][1][j], pl[k][2][j]};
            t.state = job.state;
            t.varyings = nullptr; // TriList::link
            t.varyingCount = uint16_t(job.varyingCount);
            t.unused = 0;
            // The varyings in float, as setup.cpp's writeVaryings (the same bits as in double).
            const int n = job.varyingCount;
            const size_t tri = job.first + g + j;
            if (!job.indices) {
                alignas(32) float all[48];
                consecutiveVaryings(job.varyings, 3 * tri, swapped & (1u << j), all);
                for (int k = 0; k < n; ++k)
                    vary[k] = all[k], vary[n + k] = all[16 + k], vary[2 * n + k] = all[32 + k];
                continue;
            }
            size_t v[3];
            for (int k = 0; k < 3; ++k) v[k] = job.indices[3 * tri + k];
            if (swapped & (1u << j)) {
                const size_t v1 = v[1];
                v[1] = v[2];
                v[2] = v1;
            }
            for (int k = 0; k < n; ++k) {
                const float* plane = job.varyings[k];
                const float c0 = plane[v[0]];
                vary[k] = c0;
                vary[n + k] = plane[v[1]] - c0;
                vary[2 * n + k] = plane[v[2]] - c0;
            }
        }
    }
    return {job.count, written};
}
