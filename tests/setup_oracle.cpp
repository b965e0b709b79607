// setup_oracle.cpp — triangle setup as setup.cpp computed it before the lanes (the scalar code
// of the commit that introduced the double lanes, kept verbatim): snapped coordinates, area,
// bounds and edge constants in int64 with llrint, the planes in double, Sutherland–Hodgman. It
// shares no code with the engine's setup (setup.inl), so the kernels' records can be held to it
// bit for bit (kernel_test.cpp SetupKernel).
#include "setup_oracle.h"

#include <algorithm>
#include <cmath>

namespace gz::oracle {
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

// Planes through the three screen positions of a triangle, (x_i, y_i, f_i) for several f: the
// positions' differences and the reciprocal of their determinant are shared by all of them.
struct PlaneBasis {
    double dx1, dy1, dx2, dy2, invDet;
    PlaneBasis(const double x[3], const double y[3])
        : dx1(x[1] - x[0]), dy1(y[1] - y[0]), dx2(x[2] - x[0]), dy2(y[2] - y[0]),
          invDet(1.0 / (dx1 * dy2 - dx2 * dy1)) {}
    // As a0 + dx (x - x[0]) + dy (y - y[0]).
    Plane of(const double f[3]) const {
        const double df1 = f[1] - f[0], df2 = f[2] - f[0];
        return Plane{float(f[0]), float((df1 * dy2 - df2 * dy1) * invDet),
                     float((df2 * dx1 - df1 * dx2) * invDet)};
    }
};

// The varyings of a triangle's corners as emit reads them: corner(i, k) is varying k of corner i.
// Clipped corners are the clipper's doubles.
struct ClippedVaryings {
    const ClipVertex* v[3];
    double corner(int i, int k) const { return v[i]->v[k]; }
};
// Corners of a triangle that needs no clipping: the vertex stage's floats, read in place.
struct VertexVaryings {
    const float* const* planes; // the vertex stage's output (kOutVaryings + k)
    size_t vertex[3];
    float corner(int i, int k) const { return planes[kOutVaryings + k][vertex[i]]; }
};

// The record's varyings from its corners (corner[i]: which of vary's corners is the record's
// vertex i). In the corners' own type: for floats this is float arithmetic, and the same bits
// as in double: the difference of two floats whose exponents are at most 28 apart is exact in
// double (53 bits), and one further apart rounds to the larger operand either way.
// `out` holds v0[n], d1[n], d2[n] for the first n varyings.
template <class Varyings>
void writeVaryings(float* out, int n, const Varyings& vary, const int (&corner)[3]) {
    for (int k = 0; k < n; ++k) {
        const auto c0 = vary.corner(corner[0], k);
        out[k] = float(c0);
        out[n + k] = float(vary.corner(corner[1], k) - c0);
        out[2 * n + k] = float(vary.corner(corner[2], k) - c0);
    }
}

// The pixel bounds and edge functions of a positively oriented triangle with snapped corners
// (X, Y); false when no pixel of the frame can be covered.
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

class TriangleEmitter {
  public:
    TriangleEmitter(const SetupTarget& t, TriList& out) : target_(t), out_(out) {}

    // Projects, snaps and sets up one triangle whose corners are all inside the clip volume
    // (w > 0). `vary` holds the corners' varyings in the same order.
    template <class Varyings>
    void emit(const ClipVertex* v0, const ClipVertex* v1, const ClipVertex* v2,
              const Varyings& vary) {
        const ClipVertex* v[3] = {v0, v1, v2};
        int corner[3] = {0, 1, 2}; // which of vary's corners v[i] is
        const double halfW = 0.5 * target_.width, halfH = 0.5 * target_.height;
        int64_t X[3], Y[3];
        double depth[3], invW[3];
        for (int i = 0; i < 3; ++i) {
            const double w = v[i]->p[3];
            if (!(w > 0.0)) return;
            invW[i] = 1.0 / w;
            const double xs = (v[i]->p[0] * invW[i] + 1.0) * halfW;
            const double ys = (1.0 - v[i]->p[1] * invW[i]) * halfH;
            depth[i] = -v[i]->p[2] * invW[i];
            if (!std::isfinite(xs) || !std::isfinite(ys) || !std::isfinite(depth[i])) return;
            X[i] = std::llrint(xs * limits::kSubPixel);
            Y[i] = std::llrint(ys * limits::kSubPixel);
        }
        int64_t area = (Y[0] - Y[1]) * (X[2] - X[0]) + (X[1] - X[0]) * (Y[2] - Y[0]);
        if (area == 0) return;
        if (area < 0) {
            std::swap(v[1], v[2]);
            std::swap(corner[1], corner[2]);
            std::swap(X[1], X[2]);
            std::swap(Y[1], Y[2]);
            std::swap(depth[1], depth[2]);
            std::swap(invW[1], invW[2]);
        }

        TriSetup t;
        if (!edgesAndBounds(X, Y, target_, t)) return;

        double x[3], y[3];
        for (int i = 0; i < 3; ++i) {
            x[i] = double(X[i]) / limits::kSubPixel;
            y[i] = double(Y[i]) / limits::kSubPixel;
        }
        t.refX = float(x[0] - 0.5);
        t.refY = float(y[0] - 0.5);
        const double q1[3] = {0.0, invW[1], 0.0}, q2[3] = {0.0, 0.0, invW[2]};
        const PlaneBasis basis(x, y);
        t.depth = basis.of(depth);
        t.rw = basis.of(invW);
        t.q1 = basis.of(q1);
        t.q2 = basis.of(q2);
        t.state = target_.state;
        t.varyings = nullptr; // TriList::link
        t.varyingCount = uint16_t(target_.varyings);
        t.unused = 0;
        writeVaryings(out_.append(t), target_.varyings, vary, corner);
    }

  private:
    const SetupTarget& target_;
    TriList& out_;
};

// Sutherland–Hodgman against every plane some vertex is outside of, then a fan.
void clipAndEmit(const ClipVertex (&tri)[3], unsigned outsideMask, const ClipPlanes& planes,
                 TriangleEmitter& emitter) {
    ClipVertex bufA[kMaxPolygon], bufB[kMaxPolygon];
    ClipVertex* poly = bufA;
    ClipVertex* next = bufB;
    int n = 3;
    std::copy(tri, tri + 3, poly);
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
    for (int i = 1; i + 1 < n; ++i)
        emitter.emit(&poly[0], &poly[i], &poly[i + 1],
                     ClippedVaryings{{&poly[0], &poly[i], &poly[i + 1]}});
}

// One triangle, clipped if it needs to be.
void setupOne(const float* const* vertexOut, const uint32_t* indices, size_t t,
              const ClipPlanes& planes, TriangleEmitter& emitter) {
    ClipVertex tri[3]; // positions; varyings only if clipped
    VertexVaryings vary{vertexOut, {}};
    unsigned outside[3] = {0, 0, 0};
    for (int k = 0; k < 3; ++k) {
        const size_t vi = indices ? indices[3 * t + k] : 3 * t + k;
        vary.vertex[k] = vi;
        for (int c = 0; c < 4; ++c) tri[k].p[c] = vertexOut[kOutCx + c][vi];
        for (int plane = 0; plane < kClipPlanes; ++plane)
            if (!(planes.distance(tri[k], plane) >= 0)) outside[k] |= 1u << plane;
    }
    if (outside[0] & outside[1] & outside[2]) return; // wholly outside one plane
    const unsigned any = outside[0] | outside[1] | outside[2];
    if (any == 0) {
        emitter.emit(&tri[0], &tri[1], &tri[2], vary);
    } else {
        for (int k = 0; k < 3; ++k)
            for (int c = 0; c < kVaryings; ++c) tri[k].v[c] = vary.corner(k, c);
        clipAndEmit(tri, any, planes, emitter);
    }
}

ClipPlanes clipPlanes(const SetupTarget& target) {
    return {1.0 + 2.0 * limits::kGuardBandPixels / target.width,
            1.0 + 2.0 * limits::kGuardBandPixels / target.height};
}

} // namespace

void setupTriangles(const float* const* vertexOut, const uint32_t* indices, size_t first,
                    size_t count, const SetupTarget& target, TriList& out) {
    const ClipPlanes planes = clipPlanes(target);
    TriangleEmitter emitter(target, out);
    for (size_t t = first; t < first + count; ++t) setupOne(vertexOut, indices, t, planes, emitter);
}

} // namespace gz::oracle
