// setup.inl — triangle setup over a double-lane type D (simd/lanes.h: WideD, four triangles at a
// time, WideD8, eight, or ScalarD, one), the one source of every kernel table's setup (included
// by kernels_isa.inl inside namespace gz::<isa>).
//
// Consumes: a SetupJob (setup.h): triangles of the vertex stage, or the fan of a polygon that
// setup.cpp's clipper made of one. Produces: their records, in order, and their varyings; from the
// vertex stage, up to the first triangle with a corner outside a clip plane (setup.cpp clips or
// culls it and hands the polygon back). Each step is setup.h's, in IEEE double lanes: where it
// is integer arithmetic (snapped coordinates, area, bounds, edge constants) it is on integers held
// in doubles, below 2^53, where every sum, product and division by 256 is exact (limits.h bounds
// snapped coordinates by 3*2^20, so products stay below 2^46); the snap is D::rint, round to
// nearest even.

// The record's varyings, v0 and the differences v1 - v0, v2 - v0 (corner v[i] is the record's
// vertex i), in the corners' own type T: the vertex stage's floats or the clipper's doubles. For
// floats that is float arithmetic, and the same bits as in double: the difference of two floats
// whose exponents are at most 28 apart is exact in double (53 bits), and one further apart
// rounds to the larger operand either way. `out` holds v0[n], d1[n], d2[n].
// N > 0: for N varyings, a constant (the loop unrolled); 0: for n.
template <int N, class T>
inline void setupVaryings(float* out, int count, const T* const* plane, const size_t (&v)[3]) {
    const int n = N > 0 ? N : count;
    for (int k = 0; k < n; ++k) {
        const T c0 = plane[k][v[0]];
        out[k] = float(c0);
        out[n + k] = float(plane[k][v[1]] - c0);
        out[2 * n + k] = float(plane[k][v[2]] - c0);
    }
}
// The counts the draw modes keep (raster.h varyingsFor) as constants: sphere_500k's frame
// (avx512, one thread) 53.1 -> 51.2 ms, the whole run 1% fewer instructions.
template <class T>
inline void setupVaryings(float* out, int n, const T* const* plane, const size_t (&v)[3]) {
    switch (n) {
    case kNx:
        return setupVaryings<kNx>(out, n, plane, v);
    case kEx:
        return setupVaryings<kEx>(out, n, plane, v);
    case kVaryings:
        return setupVaryings<kVaryings>(out, n, plane, v);
    default:
        return setupVaryings<0>(out, n, plane, v);
    }
}

// Triangles [job.first, job.first + job.count), D::size at a time, whose corner k is vertex
// corner(t, k) of the planes `clip` and `varyings` (of type T). With ClipTest (the vertex stage's
// triangles), it stops before the first triangle with a corner outside a clip plane.
template <class D, bool ClipTest, class T, class Corner>
SetupDone setupLanes(const SetupJob& job, const T* const* clip, const T* const* varyings,
                     Corner corner) {
    using F = typename D::F;
    using M = typename D::M;
    constexpr size_t L = D::size;
    static_assert(limits::kSubPixel == 256);
    const double halfW = 0.5 * job.width, halfH = 0.5 * job.height;
    const double sub = limits::kSubPixel, perSub = 1.0 / limits::kSubPixel; // exact: 2^8, 2^-8
    const F zero(0.0), one(1.0);
    size_t written = 0;
    for (size_t g = 0; g < job.count; g += L) {
        const size_t lanes = job.count - g < L ? job.count - g : L;
        // The corners' vertices, lane j for triangle first + g + j (a short group repeats its
        // last triangle), and their clip positions (x, y, z, w).
        size_t vi[3][L];
        for (size_t j = 0; j < L; ++j) {
            const size_t t = job.first + g + (j < lanes ? j : lanes - 1);
            for (int k = 0; k < 3; ++k) vi[k][j] = corner(t, k);
        }
        F p[3][4];
        for (int k = 0; k < 3; ++k)
            for (int c = 0; c < 4; ++c) p[k][c] = D::gather(clip[c], vi[k]);

        // Lanes whose triangle is kept; and, from the vertex stage, those with a corner outside
        // a clip plane (setup.cpp's ClipPlanes::distance < 0), which are the clipper's.
        M keep = (p[0][3] > zero) & (p[1][3] > zero) & (p[2][3] > zero);
        unsigned toClip = 0;
        if constexpr (ClipTest) {
            const F gx(job.guardX), gy(job.guardY);
            M inside = p[0][3] + p[0][2] >= zero; // the first distance, again below
            for (int k = 0; k < 3; ++k) {
                const F x = p[k][0], y = p[k][1], z = p[k][2], w = p[k][3];
                const F distance[6] = {w + z,      w - z,      gx * w + x,
                                       gx * w - x, gy * w + y, gy * w - y};
                for (const F d : distance) inside &= d >= zero;
            }
            toClip = ~D::bits(inside);
            // The group's first triangle is the clipper's: back to the caller before any more.
            if (toClip & 1u) return {g, written};
            keep &= inside;
        }

        // Project and snap.
        F X[3], Y[3], depth[3], invW[3];
        for (int k = 0; k < 3; ++k) {
            invW[k] = one / p[k][3];
            const F xs = (p[k][0] * invW[k] + 1.0) * halfW;
            const F ys = (1.0 - p[k][1] * invW[k]) * halfH;
            depth[k] = -p[k][2] * invW[k];
            keep &= D::finite(xs) & D::finite(ys) & D::finite(depth[k]);
            // Lanes not kept may hold anything here: zero keeps their integers small.
            X[k] = D::rint(D::select(keep, xs, zero) * sub);
            Y[k] = D::rint(D::select(keep, ys, zero) * sub);
        }
        // Orient: positive area, vertices 1 and 2 swapped otherwise.
        const F area = (Y[0] - Y[1]) * (X[2] - X[0]) + (X[1] - X[0]) * (Y[2] - Y[0]);
        keep &= area != zero;
        const M swap = area < zero;
        const auto swap12 = [&](F(&v)[3]) {
            const F v1 = v[1];
            v[1] = D::select(swap, v[2], v[1]);
            v[2] = D::select(swap, v1, v[2]);
        };
        swap12(X), swap12(Y), swap12(depth), swap12(invW);

        // Bounds: the pixels whose centers 256 px + 128 can lie inside, in the frame.
        const F minX = D::min(D::min(X[0], X[1]), X[2]), maxX = D::max(D::max(X[0], X[1]), X[2]);
        const F minY = D::min(D::min(Y[0], Y[1]), Y[2]), maxY = D::max(D::max(Y[0], Y[1]), Y[2]);
        const F bounds[4] = {D::max(D::floor((minX + (255.0 - 128.0)) * perSub), zero),
                             D::max(D::floor((minY + (255.0 - 128.0)) * perSub), zero),
                             D::min(D::floor((maxX - 128.0) * perSub), F(job.width - 1.0)),
                             D::min(D::floor((maxY - 128.0) * perSub), F(job.height - 1.0))};
        keep &= (bounds[0] <= bounds[2]) & (bounds[1] <= bounds[3]);
        // Nothing more to do for a group of culled triangles (one at a time, most often: the
        // scalar twins').
        if (D::bits(keep) == 0 && (toClip & ((1u << lanes) - 1u)) == 0) continue;

        // Edges, edge e opposite corner e, with the top-left rule: floor((E - bias) / 256) at the
        // pixel (0, 0)'s center.
        F ea[3], eb[3], ec[3];
        for (int e = 0; e < 3; ++e) {
            const int i = (e + 1) % 3, j = (e + 2) % 3;
            ea[e] = Y[i] - Y[j];
            eb[e] = X[j] - X[i];
            const M topLeft = (ea[e] > zero) | ((ea[e] == zero) & (eb[e] > zero));
            const F C =
                (ea[e] * (128.0 - X[i]) + eb[e] * (128.0 - Y[i])) - D::select(topLeft, zero, one);
            ec[e] = D::floor(C * perSub);
        }

        // Planes through the snapped corners, relative to corner 0: (a0, dx, dy) of f.
        F x[3], y[3];
        for (int k = 0; k < 3; ++k) x[k] = X[k] * perSub, y[k] = Y[k] * perSub;
        const F dx1 = x[1] - x[0], dy1 = y[1] - y[0], dx2 = x[2] - x[0], dy2 = y[2] - y[0];
        const F invDet = one / (dx1 * dy2 - dx2 * dy1);
        const auto plane = [&](const F(&f)[3], F(&out)[3]) {
            const F df1 = f[1] - f[0], df2 = f[2] - f[0];
            out[0] = f[0];
            out[1] = (df1 * dy2 - df2 * dy1) * invDet;
            out[2] = (df2 * dx1 - df1 * dx2) * invDet;
        };
        const F q1[3] = {zero, invW[1], zero}, q2[3] = {zero, zero, invW[2]};
        F planes[4][3]; // depth, 1/w, lambda1/w1, lambda2/w2
        plane(depth, planes[0]);
        plane(invW, planes[1]);
        plane(q1, planes[2]);
        plane(q2, planes[3]);

        // Out, lane by lane.
        alignas(32) int32_t ia[3][L], ib[3][L], box[4][L];
        alignas(32) double c[3][L];
        alignas(32) float ref[2][L], pl[4][3][L];
        for (int e = 0; e < 3; ++e) {
            D::storeInt32(ia[e], ea[e]);
            D::storeInt32(ib[e], eb[e]);
            D::store(c[e], ec[e]);
        }
        for (int k = 0; k < 4; ++k) D::storeInt32(box[k], bounds[k]);
        D::storeFloat(ref[0], x[0] - 0.5);
        D::storeFloat(ref[1], y[0] - 0.5);
        for (int k = 0; k < 4; ++k)
            for (int q = 0; q < 3; ++q) D::storeFloat(pl[k][q], planes[k][q]);
        const unsigned kept = D::bits(keep), swapped = D::bits(swap);
        const int n = job.varyingCount;
        const size_t stride = 3 * size_t(n); // floats of varyings per record
        for (size_t j = 0; j < lanes; ++j) {
            if (toClip & (1u << j)) return {g + j, written};
            if (!(kept & (1u << j))) continue;
            // The lines the record kWriteAhead places on will write, fetched for writing now:
            // its two and the first two of its varyings. (sphere_500k, avx512, in turns,
            // medians of eight rounds: 49.7 -> 48.4 ms on one thread, 27.1 -> 26.0 on two.)
            constexpr size_t kWriteAhead = 16;
            if (written + kWriteAhead < job.count) {
                const char* record = reinterpret_cast<const char*>(job.out + written + kWriteAhead);
                const float* ahead = job.varyingsOut + (written + kWriteAhead) * stride;
                __builtin_prefetch(record, 1);
                __builtin_prefetch(record + 64, 1);
                __builtin_prefetch(ahead, 1);
                __builtin_prefetch(ahead + 16, 1);
            }
            TriSetup& t = job.out[written];
            float* const vary = job.varyingsOut + written * stride;
            ++written;
            for (int e = 0; e < 3; ++e) {
                t.a[e] = ia[e][j];
                t.b[e] = ib[e][j];
                t.c[e] = int64_t(c[e][j]);
            }
            t.minX = int16_t(box[0][j]), t.minY = int16_t(box[1][j]);
            t.maxX = int16_t(box[2][j]), t.maxY = int16_t(box[3][j]);
            t.refX = ref[0][j], t.refY = ref[1][j];
            Plane* const out[4] = {&t.depth, &t.rw, &t.q1, &t.q2};
            for (int k = 0; k < 4; ++k) *out[k] = Plane{pl[k][0][j], pl[k][1][j], pl[k][2][j]};
            t.state = job.state;
            t.varyings = nullptr; // TriList::link
            t.varyingCount = uint16_t(n);
            t.unused = 0;
            const bool s = swapped & (1u << j);
            const size_t v[3] = {vi[0][j], vi[s ? 2 : 1][j], vi[s ? 1 : 2][j]};
            setupVaryings(vary, n, varyings, v);
        }
    }
    return {job.count, written};
}

template <class D> SetupDone setupKernel(const SetupJob& job) {
    if (const SetupPolygon* polygon = job.polygon) {
        const double* clip[4];
        const double* varyings[kVaryings];
        for (int c = 0; c < 4; ++c) clip[c] = polygon->clip[c];
        for (int k = 0; k < kVaryings; ++k) varyings[k] = polygon->varyings[k];
        return setupLanes<D, false>(job, clip, varyings,
                                    [](size_t t, int k) { return k == 0 ? 0 : t + size_t(k); });
    }
    if (const uint32_t* indices = job.indices)
        return setupLanes<D, true>(job, job.clip, job.varyings, [indices](size_t t, int k) {
            return size_t(indices[3 * t + size_t(k)]);
        });
    return setupLanes<D, true>(job, job.clip, job.varyings,
                               [](size_t t, int k) { return 3 * t + size_t(k); });
}
