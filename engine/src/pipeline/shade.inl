// shade.inl — Phong lighting over lanes (included by kernels_<isa>.cpp, inside gz::GZ_ISA).
//
// Consumes: unit normals (or zero), the unit direction to the eye, base RGB, a light set.
// Produces: lit RGB. Used by the vertex stage (Gouraud), the fragment stage (Phong) and the
// embedding API, so within one build all three compute the same bits (the avx512 level's
// Gouraud vertices are lit by the AVX2 build, its fragments by the AVX-512 one).

// a.b, summed x, then y, then z.
template <class L>
inline typename L::F dot3(typename L::F ax, typename L::F ay, typename L::F az, typename L::F bx,
                          typename L::F by, typename L::F bz) {
    return L::madd(az, bz, L::madd(ay, by, ax * bx));
}

// 1/a: the hardware estimate and one Newton step, x (2 - a x): relative error below 2^-22.
template <class L> inline typename L::F reciprocal(typename L::F a) {
    using F = typename L::F;
    F x = L::rcpEstimate(a);
    return L::madd(x, L::nmadd(a, x, F(1.f)), x);
}

// 1/sqrt(a): the estimate and one Newton step, y (3/2 - a/2 y^2): relative error below 2^-22.
template <class L> inline typename L::F reciprocalSqrt(typename L::F a) {
    using F = typename L::F;
    F y = L::rsqrtEstimate(a);
    F halfAy = F(0.5f) * a * y;
    return y * L::nmadd(halfAy, y, F(1.5f));
}

// Scales (x, y, z) to unit length. A zero vector (or one whose squared length overflows) becomes
// zero: the NaN lanes of its Newton step are masked away.
template <class L> inline void normalize3(typename L::F& x, typename L::F& y, typename L::F& z) {
    using F = typename L::F;
    F len2 = dot3<L>(x, y, z, x, y, z);
    auto finite = (len2 > F(0.f)) & (len2 < F(3.40282347e38f));
    F inv = reciprocalSqrt<L>(len2);
    x = L::select(finite, x * inv, F(0.f));
    y = L::select(finite, y * inv, F(0.f));
    z = L::select(finite, z * inv, F(0.f));
}

template <class L> inline typename L::F clamp01(typename L::F v) {
    using F = typename L::F;
    return L::min(L::max(v, F(0.f)), F(1.f));
}

// log2 of a positive normal float: exponent from the bits, mantissa m in [sqrt(1/2), sqrt(2)),
// log2(m) = 2/ln2 * atanh(t), t = (m-1)/(m+1), |t| < 0.172: the odd series to t^7, evaluated by
// Estrin's scheme (three FMAs deep instead of four: the pow is a latency chain). Absolute error
// below 2e-7 + 2^-23 |log2 x|: the terms left out sum to below 4.4e-8 (2/(9 ln2) t^9 / (1-t^2)),
// t carries the reciprocal's error, the rest is rounding (tests/math_test.cpp).
template <class L> inline typename L::F log2Positive(typename L::F x) {
    using F = typename L::F;
    using I = typename L::I;
    I bits = L::asInt(x);
    I exponent = (bits >> 23) - I(127);
    F m = L::asFloat((bits & I(0x007fffff)) | I(0x3f800000)); // [1, 2)
    auto high = m > F(1.41421356f);
    m = L::select(high, m * F(0.5f), m);
    F e = L::toFloat(exponent) + L::select(high, F(1.f), F(0.f));
    F t = (m - F(1.f)) * reciprocal<L>(m + F(1.f));
    F t2 = t * t;
    F t4 = t2 * t2;
    F low = L::madd(t2, F(0.96179669f), F(2.88539008f));   // 2/(3 ln2), 2/ln2
    F high4 = L::madd(t2, F(0.41219858f), F(0.57707802f)); // 2/(7 ln2), 2/(5 ln2)
    F p = L::madd(t4, high4, low);
    return L::madd(t, p, e);
}

// 2^y for y in [-126, 0] (clamped to it): y = n + f, n = round(y), |f| <= 1/2; 2^f by its
// Taylor series to f^7 (truncation below 1e-8 relative), evaluated by Estrin's scheme (three
// FMAs deep instead of seven), 2^n from the exponent bits. Relative error below 2e-7 with
// rounding.
template <class L> inline typename L::F exp2NonPositive(typename L::F y) {
    using F = typename L::F;
    using I = typename L::I;
    y = L::min(L::max(y, F(-126.f)), F(0.f));
    const F roundMagic(12582912.f); // 1.5 * 2^23: adding and subtracting it rounds to an integer
    F n = (y + roundMagic) - roundMagic;
    F f = y - n;
    F f2 = f * f;
    F f4 = f2 * f2;
    F p01 = L::madd(f, F(6.9314718e-1f), F(1.f));           // ln2, 1
    F p23 = L::madd(f, F(5.5504109e-2f), F(2.4022651e-1f)); // ln2^3/3!, ln2^2/2!
    F p45 = L::madd(f, F(1.3333558e-3f), F(9.6181291e-3f)); // ln2^5/5!, ln2^4/4!
    F p67 = L::madd(f, F(1.5252734e-5f), F(1.5403530e-4f)); // ln2^7/7!, ln2^6/6!
    F p = L::madd(f4, L::madd(f2, p67, p45), L::madd(f2, p23, p01));
    F scale = L::asFloat(L::shiftLeft(L::truncToInt(n) + I(127), 23));
    return p * scale;
}

// x^s for x >= 0 and s >= 0, with 0^0 = 1 (as std::pow). Exact at x = 0; elsewhere relative
// error below 3e-7 + ln2 (2e-7 s + 2^-22 |s log2 x|): exp2's, and ln2 times the absolute error
// of s log2 x (s times log2's, and its rounding). Below FLT_MIN results clamp to FLT_MIN.
template <class L>
inline typename L::F powNonNegative(typename L::F x, typename L::F s, typename L::F powOfZero) {
    using F = typename L::F;
    F lg = log2Positive<L>(L::max(x, F(1.17549435e-38f))); // FLT_MIN: keeps the bit trick valid
    return L::select(x > F(0.f), exp2NonPositive<L>(lg * s), powOfZero);
}

// x^n for 0 <= x <= 1 and a whole n, by repeated squaring: at most 2 log2(n) multiplies.
// Every product of values <= 1 is <= 1, so the result is too. The n - 1 products' roundings
// (2^-24 relative each, weighted by their operands' powers) give a relative error below
// (1 + 2^-24)^(n-1) - 1 < (n - 1) 2^-24 (1 + n 2^-24), within powNonNegative's bound at every
// n (its ln2 * 2e-7 s term alone is larger). Above 2^-25 (the specular cut) no product
// underflows, since every partial power is >= x^n.
template <class L> inline typename L::F powInteger(typename L::F x, uint32_t n) {
    if (n == 0) return typename L::F(1.f);
    for (; (n & 1u) == 0; n >>= 1) x = x * x;
    typename L::F result = x; // x^(the lowest set bit of n)
    for (n >>= 1; n != 0; n >>= 1) {
        x = x * x;
        if (n & 1u) result = result * x;
    }
    return result;
}

// out += clamp(t * (kR, kG, kB)) for a non-negative term t (diffuse or specular), the clamp to
// [0, 1] reduced to what ShadeParams::termClamp says can act.
template <class L>
inline void addTerms(TermClamp clamp, typename L::F t, float kR, float kG, float kB,
                     typename L::F& outR, typename L::F& outG, typename L::F& outB) {
    using F = typename L::F;
    if (clamp == TermClamp::None) {
        outR = L::madd(t, F(kR), outR);
        outG = L::madd(t, F(kG), outG);
        outB = L::madd(t, F(kB), outB);
    } else if (clamp == TermClamp::Upper) {
        const F one(1.f);
        outR = outR + L::min(t * F(kR), one);
        outG = outG + L::min(t * F(kG), one);
        outB = outB + L::min(t * F(kB), one);
    } else {
        outR = outR + clamp01<L>(t * F(kR));
        outG = outG + clamp01<L>(t * F(kG));
        outB = outB + clamp01<L>(t * F(kB));
    }
}

// The lighting equation (gz/gz.h): rgb in is the base color c, rgb out the lit color.
// Perspective selects V = (vx, vy, vz); otherwise V = (0, 0, 1) and R.V = R.z.
template <class L, bool Perspective>
inline void lightPhong(const ShadeParams& sp, typename L::F nx, typename L::F ny, typename L::F nz,
                       typename L::F vx, typename L::F vy, typename L::F vz, typename L::F& r,
                       typename L::F& g, typename L::F& b) {
    using F = typename L::F;
    const F kA(sp.kA), s(sp.s), zero(0.f), one(1.f);
    const F cut(sp.specularCut);
    const bool specularEverywhere = sp.s == 0.f; // x^0 = 1: a lit lane's term is kS I
    // The sums start at kA*c. A light or term skipped below would have added +0 to the lanes
    // it skips, which changes at most a -0 sum into +0 (a sum is -0 where flush-to-zero
    // flushed a tiny negative one); the sums get + 0 at the end, so skipping changes no bit.
    F outR = L::madd(r, kA, zero), outG = L::madd(g, kA, zero), outB = L::madd(b, kA, zero);
    for (int i = 0; i < sp.lightCount; ++i) {
        const LightK& l = sp.lights[i];
        F ndl = dot3<L>(nx, ny, nz, F(l.lx), F(l.ly), F(l.lz));
        // Facing away in every lane: this light adds exactly +0 (diffuse max(N.L,0) = +0, no
        // highlight), so skip it. The lanes hold nearby pixels (a stamp, or a triangle's packed
        // fragments), so this is common on the dark side of an object; the scalar twin skips
        // per fragment, with the same result.
        const auto lit = ndl > zero;
        if (!L::any(lit)) continue;
        // R = 2(N.L)N - L
        F twoNdl = ndl + ndl;
        F rz = L::msub(twoNdl, nz, F(l.lz));
        F rdv;
        if constexpr (Perspective) {
            F rx = L::msub(twoNdl, nx, F(l.lx));
            F ry = L::msub(twoNdl, ny, F(l.ly));
            rdv = dot3<L>(rx, ry, rz, vx, vy, vz);
        } else {
            rdv = rz;
        }
        // Diffuse: max(N.L, 0) kD I. N.L <= 1 for a unit N; the min keeps it so where flush-to-
        // zero left a tiny normal longer than 1 (its squared components flushed), so no term
        // can pass kD I (TermClamp::None relies on it).
        const F diffuse = L::min(L::max(ndl, zero), one);
        addTerms<L>(sp.termClamp, diffuse, l.kdR, l.kdG, l.kdB, outR, outG, outB);
        // Specular: no highlight on the side facing away from the light, and x^s evaluated only
        // where it is not negligible (x >= specularCut, see ShadeParams). For s > 0 the term is
        // then exactly +0 wherever no pow is needed, and adding +0 changes at most the sign of
        // a -0 sum (made +0 at the end), so without any such lane the term is skipped: the
        // lanes hold nearby pixels, and away from highlights no lane needs it.
        const F x = L::max(rdv, zero);
        const auto needPow = lit & (x >= cut);
        F specular;
        if (specularEverywhere) {
            specular = L::select(lit, one, zero); // the cut is +inf: no lane needs a pow
        } else {
            if (!L::any(needPow)) continue;
            // R.V can pass 1 by rounding; the squarings would carry that into the power.
            const F power = sp.integerPower != 0 ? powInteger<L>(L::min(x, one), sp.integerPower)
                                                 : powNonNegative<L>(x, s, zero);
            specular = L::select(needPow, power, zero);
        }
        addTerms<L>(sp.termClamp, specular, l.ksR, l.ksG, l.ksB, outR, outG, outB);
    }
    r = outR + zero;
    g = outG + zero;
    b = outB + zero;
}

// The unit direction to the eye from the eye-space position (ex, ey, ez): -normalize(E) under
// perspective, (0, 0, 1) otherwise (an orthographic view looks down -z everywhere).
template <class L, bool Perspective>
inline void viewDirection(typename L::F ex, typename L::F ey, typename L::F ez, typename L::F& vx,
                          typename L::F& vy, typename L::F& vz) {
    using F = typename L::F;
    vx = F(0.f), vy = F(0.f), vz = F(1.f);
    if constexpr (Perspective) {
        vx = F(0.f) - ex;
        vy = F(0.f) - ey;
        vz = F(0.f) - ez;
        normalize3<L>(vx, vy, vz);
    }
}

// Per-fragment lighting from an interpolated normal (any length, or zero) and the eye-space
// position (read only under perspective): the Phong fragment stage and the embedding API.
template <class L, bool Perspective>
inline void shadeFragment(const ShadeParams& sp, typename L::F nx, typename L::F ny,
                          typename L::F nz, typename L::F ex, typename L::F ey, typename L::F ez,
                          typename L::F& r, typename L::F& g, typename L::F& b) {
    using F = typename L::F;
    normalize3<L>(nx, ny, nz);
    F vx, vy, vz;
    viewDirection<L, Perspective>(ex, ey, ez, vx, vy, vz);
    lightPhong<L, Perspective>(sp, nx, ny, nz, vx, vy, vz, r, g, b);
}

// A fragment's lit r, g, b and its alpha from its varyings, field(k) for each Varying k (read
// in this order): the fragment stage's lighting of whole steps, at every width.
template <class L, bool Perspective, class Field>
inline void shadeVaryings(const ShadeParams& sp, const Field& field, typename L::F& r,
                          typename L::F& g, typename L::F& b, typename L::F& a) {
    using F = typename L::F;
    r = field(kR), g = field(kG), b = field(kB);
    F ex(0.f), ey(0.f), ez(0.f);
    if constexpr (Perspective) ex = field(kEx), ey = field(kEy), ez = field(kEz);
    shadeFragment<L, Perspective>(sp, field(kNx), field(kNy), field(kNz), ex, ey, ez, r, g, b);
    a = field(kA);
}

// The embedding API: shade job.count fragments; whole vectors first, then the remaining
// fragments with the scalar twin (bit-identical, so the split does not show).
template <class L, bool Perspective>
inline void shadeSpan(const ShadeJob& j, size_t begin, size_t end) {
    using F = typename L::F;
    for (size_t i = begin; i < end; i += L::size) {
        F ex(0.f), ey(0.f), ez(0.f);
        if constexpr (Perspective)
            ex = L::loadu(j.px + i), ey = L::loadu(j.py + i), ez = L::loadu(j.pz + i);
        F r = L::loadu(j.r + i), g = L::loadu(j.g + i), b = L::loadu(j.b + i);
        shadeFragment<L, Perspective>(j.params, L::loadu(j.nx + i), L::loadu(j.ny + i),
                                      L::loadu(j.nz + i), ex, ey, ez, r, g, b);
        L::storeu(j.outR + i, r);
        L::storeu(j.outG + i, g);
        L::storeu(j.outB + i, b);
    }
}

template <class L, bool Perspective> void shadeFragments(const ShadeJob& j) {
    size_t whole = j.count / L::size * L::size;
    shadeSpan<L, Perspective>(j, 0, whole);
    shadeSpan<Scalar, Perspective>(j, whole, j.count);
}

template <class L> void shadeKernel(const ShadeJob& j) {
    if (j.perspective)
        shadeFragments<L, true>(j);
    else
        shadeFragments<L, false>(j);
}
