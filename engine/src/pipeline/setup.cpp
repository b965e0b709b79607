#include "pipeline/setup.h"

#include "pipeline/kernels.h"

#include <algorithm>
#include <cmath>

namespace gz {
namespace {

struct ClipVertex {
    double p[4]; // clip-space x, y, z, w
    double v[kVaryings];
};

constexpr int kClipPlanes = 6;
constexpr int kMaxPolygon = 3 + kClipPlanes;

// Signed distances to the clip planes (inside where >= 0): near, far, then the guard band.
struct ClipPlanes {
    double gx, gy; // guard band as a multiple of w in NDC
    double distance(const ClipVertex& c, int plane) const {
        const double x = c.p[0], y = c.p[1], z = c.p[2], w = c.p[3];
        switch (plane) {
        case 0:
            return w + z;
        case 1:
            return w - z;
        case 2:
            return gx * w + x;
        case 3:
            return gx * w - x;
        case 4:
            return gy * w + y;
        default:
            return gy * w - y;
        }
    }
};

// The point where the edge from `in` (inside) to `out` crosses the plane. Always computed from
// the inside end, so a shared edge clips to the same point in both its triangles.
ClipVertex intersect(const ClipVertex& in, double dIn, const ClipVertex& out, double dOut) {
    const double t = dIn / (dIn - dOut);
    ClipVertex r;
    for (int k = 0; k < 4; ++k) r.p[k] = in.p[k] + t * (out.p[k] - in.p[k]);
    for (int k = 0; k < kVaryings; ++k) r.v[k] = in.v[k] + t * (out.v[k] - in.v[k]);
    return r;
}

int64_t floorDiv(int64_t a, int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

// The pixel bounds and edge functions of a point's triangle (setupPoints), positively oriented,
// with snapped corners (X, Y): setup.h's rules in int64, as setup.inl's lanes compute them for
// triangles; false when no pixel of the frame can be covered.
bool edgesAndBounds(const int64_t (&X)[3], const int64_t (&Y)[3], const SetupTarget& target,
                    TriSetup& t) {
    // Pixels whose centers 256 px + 128 can lie inside the bounds.
    const int64_t minX = std::min({X[0], X[1], X[2]}), maxX = std::max({X[0], X[1], X[2]});
    const int64_t minY = std::min({Y[0], Y[1], Y[2]}), maxY = std::max({Y[0], Y[1], Y[2]});
    const int64_t x0 = std::max<int64_t>(floorDiv(minX - 128 + 255, 256), 0);
    const int64_t y0 = std::max<int64_t>(floorDiv(minY - 128 + 255, 256), 0);
    const int64_t x1 = std::min<int64_t>(floorDiv(maxX - 128, 256), target.width - 1);
    const int64_t y1 = std::min<int64_t>(floorDiv(maxY - 128, 256), target.height - 1);
    if (x0 > x1 || y0 > y1) return false;
    t.minX = int16_t(x0), t.minY = int16_t(y0), t.maxX = int16_t(x1), t.maxY = int16_t(y1);

    for (int e = 0; e < 3; ++e) {
        const int i = (e + 1) % 3, j = (e + 2) % 3; // edge e is opposite vertex e
        const int64_t a = Y[i] - Y[j], b = X[j] - X[i];
        const bool topLeft = a > 0 || (a == 0 && b > 0);
        const int64_t C = a * (128 - X[i]) + b * (128 - Y[i]) - (topLeft ? 0 : 1);
        t.a[e] = int32_t(a);
        t.b[e] = int32_t(b);
        t.c[e] = floorDiv(C, 256);
    }
    return true;
}

// The job of a run of the vertex stage's triangles.
SetupJob vertexJob(const float* const* vertexOut, const uint32_t* indices,
                   const SetupTarget& target, const ClipPlanes& planes) {
    SetupJob job{{vertexOut[kOutCx], vertexOut[kOutCy], vertexOut[kOutCz], vertexOut[kOutCw]},
                 {},
                 indices,
                 0,
                 0,
                 target.width,
                 target.height,
                 planes.gx,
                 planes.gy,
                 target.state,
                 target.varyings,
                 nullptr,
                 nullptr,
                 nullptr};
    for (int k = 0; k < kVaryings; ++k) job.varyings[k] = vertexOut[kOutVaryings + k];
    return job;
}

// Runs kernels.setup on `job`'s triangles from `first`, count of them at most, writing straight
// into `out` (growing the list writes nothing); returns how many triangles it did.
size_t runSetup(const Kernels& kernels, SetupJob job, size_t first, size_t count, TriList& out) {
    const size_t base = out.size(), stride = 3 * size_t(job.varyingCount);
    out.records.resize(base + count);
    out.varyings.resize((base + count) * stride);
    job.first = first;
    job.count = count;
    job.out = out.records.data() + base;
    job.varyingsOut = out.varyings.data() + base * stride;
    const SetupDone done = kernels.setup(job);
    out.records.resize(base + done.records);
    out.varyings.resize((base + done.records) * stride);
    return done.triangles;
}

// Triangle t, which has a corner outside a clip plane (or a NaN): culled when all its corners are
// outside one plane, else clipped (Sutherland–Hodgman against every plane some corner is outside
// of) and its polygon set up by the kernels, as a fan.
void clipAndSetUp(const Kernels& kernels, size_t t, const SetupJob& vertexJob,
                  const ClipPlanes& planes, TriList& out) {
    ClipVertex bufA[kMaxPolygon], bufB[kMaxPolygon];
    ClipVertex* poly = bufA;
    ClipVertex* next = bufB;
    unsigned outside[3] = {0, 0, 0};
    for (int k = 0; k < 3; ++k) {
        const uint32_t* indices = vertexJob.indices;
        const size_t vi = indices ? indices[3 * t + k] : 3 * t + k;
        for (int c = 0; c < 4; ++c) poly[k].p[c] = vertexJob.clip[c][vi];
        for (int c = 0; c < kVaryings; ++c) poly[k].v[c] = vertexJob.varyings[c][vi];
        for (int plane = 0; plane < kClipPlanes; ++plane)
            if (!(planes.distance(poly[k], plane) >= 0)) outside[k] |= 1u << plane;
    }
    if (outside[0] & outside[1] & outside[2]) return; // wholly outside one plane
    const unsigned outsideMask = outside[0] | outside[1] | outside[2];
    int n = 3;
    for (int plane = 0; plane < kClipPlanes && n >= 3; ++plane) {
        if (!(outsideMask & (1u << plane))) continue;
        int m = 0;
        for (int i = 0; i < n; ++i) {
            const ClipVertex& cur = poly[i];
            const ClipVertex& nxt = poly[(i + 1) % n];
            const double dc = planes.distance(cur, plane), dn = planes.distance(nxt, plane);
            if (dc >= 0) {
                next[m++] = cur;
                if (dn < 0) next[m++] = intersect(cur, dc, nxt, dn);
            } else if (dn >= 0) {
                next[m++] = intersect(nxt, dn, cur, dc);
            }
        }
        std::swap(poly, next);
        n = m;
    }
    if (n < 3) return;
    static_assert(kMaxPolygon == kSetupMaxPolygon);
    SetupPolygon polygon;
    for (int i = 0; i < n; ++i) {
        for (int c = 0; c < 4; ++c) polygon.clip[c][i] = poly[i].p[c];
        for (int c = 0; c < kVaryings; ++c) polygon.varyings[c][i] = poly[i].v[c];
    }
    SetupJob job = vertexJob;
    job.polygon = &polygon;
    runSetup(kernels, job, 0, size_t(n - 2), out);
}

ClipPlanes clipPlanes(const SetupTarget& target) {
    return {1.0 + 2.0 * limits::kGuardBandPixels / target.width,
            1.0 + 2.0 * limits::kGuardBandPixels / target.height};
}

} // namespace

void setupTriangles(const float* const* vertexOut, const uint32_t* indices, size_t first,
                    size_t count, const SetupTarget& target, TriList& out) {
    setupTriangles(sse2::scalarKernels(), vertexOut, indices, first, count, target, out);
}

void setupPoints(const float* const* vertexOut, const uint32_t* indices, size_t first, size_t count,
                 const SetupTarget& target, TriList& out) {
    const double halfW = 0.5 * target.width, halfH = 0.5 * target.height;
    for (size_t p = first; p < first + count; ++p) {
        const size_t vi = indices ? indices[p] : p;
        const double x = vertexOut[kOutCx][vi], y = vertexOut[kOutCy][vi];
        const double z = vertexOut[kOutCz][vi], w = vertexOut[kOutCw][vi];
        // The view volume (NaN fails every comparison).
        if (!(w > 0.0 && std::abs(x) <= w && std::abs(y) <= w && std::abs(z) <= w)) continue;
        const double invW = 1.0 / w;
        const double px = std::floor((x * invW + 1.0) * halfW);
        const double py = std::floor((1.0 - y * invW) * halfH);
        if (!(px >= 0 && px < target.width && py >= 0 && py < target.height)) continue;
        // A triangle inside the pixel's square around its center, whose box holds no other
        // pixel center: (px, py), (px + 1, py), (px + 1/2, py + 1) in snapped units.
        const int64_t X0 = int64_t(px) * limits::kSubPixel, Y0 = int64_t(py) * limits::kSubPixel;
        const int64_t X[3] = {X0, X0 + limits::kSubPixel, X0 + limits::kSubPixel / 2};
        const int64_t Y[3] = {Y0, Y0, Y0 + limits::kSubPixel};
        TriSetup t;
        if (!edgesAndBounds(X, Y, target, t)) continue;
        // Constant planes: b1 = b2 = 0, so the fragment gets the vertex's own values.
        t.refX = float(px - 0.5);
        t.refY = float(py - 0.5);
        t.depth = Plane{float(-z * invW), 0.f, 0.f};
        t.rw = Plane{float(invW), 0.f, 0.f};
        t.q1 = t.q2 = Plane{0.f, 0.f, 0.f};
        t.state = target.state;
        t.varyings = nullptr; // TriList::link
        t.varyingCount = uint16_t(target.varyings);
        t.unused = 0;
        float* v = out.append(t);
        const int n = target.varyings;
        for (int k = 0; k < n; ++k) {
            v[k] = vertexOut[kOutVaryings + k][vi];
            v[n + k] = v[2 * n + k] = 0.f;
        }
    }
}

void setupTriangles(const Kernels& kernels, const float* const* vertexOut, const uint32_t* indices,
                    size_t first, size_t count, const SetupTarget& target, TriList& out) {
    const ClipPlanes planes = clipPlanes(target);
    const SetupJob job = vertexJob(vertexOut, indices, target, planes);
    // A chunk at a time, so that a list nobody reserved (the draw driver reserves its parts,
    // TriList::clear) grows near the records it keeps when many triangles are culled. The
    // kernel stops before a triangle with a corner outside a clip plane, which is clipped or
    // culled here.
    constexpr size_t kChunk = 256;
    for (size_t t = first, end = first + count; t < end;) {
        const size_t chunk = std::min(kChunk, end - t),
                     done = runSetup(kernels, job, t, chunk, out);
        t += done;
        if (done < chunk) clipAndSetUp(kernels, t++, job, planes, out);
    }
}

} // namespace gz
