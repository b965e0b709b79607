// simd/lanes.h — the lane vocabulary the kernels are written in: float lanes at 1, 4, 8 and 16
// lanes, double lanes at 1, 4 and 8.
//
// Include this only from a kernels_<isa>.cpp, after defining
//   GZ_ISA         the namespace to build in (avx2, sse2 or avx512),
//   GZ_ISA_FMA     1 when the ISA has fused multiply-add, and
//   GZ_ISA_AVX512  1 for the AVX-512 build (kernels_avx512.cpp).
// It defines, in namespace gz::GZ_ISA:
//   Wide    xsimd lanes: 8 floats under AVX2+FMA, 4 under the SSE2 baseline (not in the
//           AVX-512 build: its xsimd AVX2 instantiations would be built with other flags
//           than the AVX2 build's, and the linker keeps one copy of each);
//   Wide16  (AVX-512 build only) 16 floats, the same vocabulary as Wide;
//   Twice<Wide> (AVX2 build) 16 lanes from two 8-lane halves: the 16-lane algorithm on AVX2;
//   Scalar  1 lane: float, int32_t, bool. In the AVX-512 build its reciprocal estimates are
//           the 14-bit ones of AVX-512, as Wide16's.
//   WideD (AVX2 build), WideD8 (AVX-512 build), ScalarD  double lanes (4, 8 and 1) for triangle
//           setup, with the same names and semantics (at the end of this file);
//   Int64x4 four int64 lanes for the raster's edges.
// The float lane types (Wide, Wide16, Twice<Wide>, Scalar) expose the same names with the same
// semantics, operation for operation, as do the double ones among themselves, so a kernel
// template instantiated with any of them computes bit-identical results per lane. In particular
// madd(a, b, c) (and nmadd, msub) is one fused multiply-add at every width when GZ_ISA_FMA, and
// a rounded multiply then add at every width otherwise (the build passes -ffp-contract=off so
// the compiler never fuses on its own); min/max follow the SSE rule (the second operand when
// unordered).
//
// Everything lives in a per-ISA namespace so that inline code built with -mavx2 never meets its
// baseline twin at link time.
#ifndef GZ_ISA
#error "simd/lanes.h is included from kernels_<isa>.cpp only"
#endif

#include <climits>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include <immintrin.h>
#include <xsimd/xsimd.hpp>

namespace gz::GZ_ISA {

// Lane permutations that move the lanes of a mask to the bottom in order (compress) and back
// (expand), for up to 8 lanes: per mask bits, byte j is the input lane output lane j takes.
// Compress fills the lanes past the mask's count, expand the lanes outside it, with lane 0.
struct PermTable {
    uint64_t compress[256], expand[256];
};
constexpr PermTable makePermTable() {
    PermTable t{};
    for (unsigned bits = 0; bits < 256; ++bits) {
        int rank = 0;
        for (int lane = 0; lane < 8; ++lane)
            if (bits & (1u << lane)) {
                t.compress[bits] |= uint64_t(lane) << (8 * rank);
                t.expand[bits] |= uint64_t(rank) << (8 * lane);
                ++rank;
            }
    }
    return t;
}
alignas(64) inline constexpr PermTable kPermTable = makePermTable();

// The xsimd types of an architecture and their loads and stores (Wide's and Wide16's).
template <class A> struct XsimdLanes {
    using Arch = A;
    using F = xsimd::batch<float, Arch>;
    using I = xsimd::batch<int32_t, Arch>;
    using M = xsimd::batch_bool<float, Arch>;
    static constexpr int size = int(F::size);

    static F load(const float* p) { return F::load_aligned(p); }
    static F loadu(const float* p) { return F::load_unaligned(p); }
    static I loadI(const int32_t* p) { return I::load_aligned(p); }
    static void store(float* p, F v) { v.store_aligned(p); }
    static void storeu(float* p, F v) { v.store_unaligned(p); }
    // The least lane, halving the vector down to one lane (lanes holding NaN are left out:
    // callers keep them out; of +0 and -0 either may come back). Through memory and a scalar
    // loop it was a fifth of the depth bounds' time on the teapot.
    // (By the lane count: each build instantiates only its own width.)
    static float hmin(F v) {
        static_assert(size == 16 || size == 8 || size == 4, "a width hmin halves");
        __m128 m;
        if constexpr (size == 16) {
            const __m512 v16 = v;
            const __m256 high = _mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(v16), 1));
            const __m256 m8 = _mm256_min_ps(_mm512_castps512_ps256(v16), high);
            m = _mm_min_ps(_mm256_castps256_ps128(m8), _mm256_extractf128_ps(m8, 1));
        } else if constexpr (size == 8) {
            const __m256 m8 = v;
            m = _mm_min_ps(_mm256_castps256_ps128(m8), _mm256_extractf128_ps(m8, 1));
        } else {
            m = v;
        }
        m = _mm_min_ps(m, _mm_movehl_ps(m, m));
        m = _mm_min_ss(m, _mm_shuffle_ps(m, m, 1));
        return _mm_cvtss_f32(m);
    }
};

#if !GZ_ISA_AVX512
#if GZ_ISA_FMA
struct Wide : XsimdLanes<xsimd::fma3<xsimd::avx2>> {
#else
struct Wide : XsimdLanes<xsimd::sse2> {
#endif

    // a*b + c and c - a*b: one rounding with FMA, two without.
    static F madd(F a, F b, F c) {
#if GZ_ISA_FMA
        return xsimd::fma(a, b, c);
#else
        return a * b + c;
#endif
    }
    static F nmadd(F a, F b, F c) {
#if GZ_ISA_FMA
        return xsimd::fnma(a, b, c);
#else
        return c - a * b;
#endif
    }
    // a*b - c: the same bits as madd(a, b, -c).
    static F msub(F a, F b, F c) {
#if GZ_ISA_FMA
        return xsimd::fms(a, b, c);
#else
        return a * b - c;
#endif
    }
    static F min(F a, F b) { return xsimd::min(a, b); }
    static F max(F a, F b) { return xsimd::max(a, b); }
    static F sqrt(F a) { return xsimd::sqrt(a); }
    // The hardware's 12-bit estimates of 1/a and 1/sqrt(a). The scalar twin asks the same
    // instruction family for one lane, so both widths see the same estimate.
    static F rcpEstimate(F a) {
#if GZ_ISA_FMA
        return F(_mm256_rcp_ps(a));
#else
        return F(_mm_rcp_ps(a));
#endif
    }
    static F rsqrtEstimate(F a) {
#if GZ_ISA_FMA
        return F(_mm256_rsqrt_ps(a));
#else
        return F(_mm_rsqrt_ps(a));
#endif
    }
    static F select(M m, F a, F b) { return xsimd::select(m, a, b); }
    static M mnot(M m) { return ~m; }

    static F toFloat(I i) { return xsimd::to_float(i); }
    static I truncToInt(F f) { return xsimd::to_int(f); }
    static F asFloat(I i) { return xsimd::bitwise_cast<F>(i); }
    static I asInt(F f) { return xsimd::bitwise_cast<I>(f); }
    static I shiftLeft(I i, int n) { return i << n; }

    // Lanes whose int is >= 0, as a float mask.
    static M nonNegative(I i) {
        auto b = i > I(-1);
#if GZ_ISA_FMA
        return M(_mm256_castsi256_ps(b));
#else
        return M(_mm_castsi128_ps(b));
#endif
    }
    // Lanes where two ints are equal, as a float mask.
    static M equal(I a, I b) {
        auto e = a == b;
#if GZ_ISA_FMA
        return M(_mm256_castsi256_ps(e));
#else
        return M(_mm_castsi128_ps(e));
#endif
    }
    static unsigned bits(M m) {
#if GZ_ISA_FMA
        return unsigned(_mm256_movemask_ps(m));
#else
        return unsigned(_mm_movemask_ps(m));
#endif
    }
    static bool any(M m) { return bits(m) != 0; }
    static int count(M m) { return __builtin_popcount(bits(m)); } // no std:: (ODR across ISAs)
    // The mask whose lane j is set where bit j of `b` is.
    static M fromBits(unsigned b) {
#if GZ_ISA_FMA
        const __m256i laneBit = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
        const __m256i set = _mm256_and_si256(_mm256_set1_epi32(int(b)), laneBit);
        return M(_mm256_castsi256_ps(_mm256_cmpeq_epi32(set, laneBit)));
#else
        const __m128i laneBit = _mm_setr_epi32(1, 2, 4, 8);
        const __m128i set = _mm_and_si128(_mm_set1_epi32(int(b)), laneBit);
        return M(_mm_castsi128_ps(_mm_cmpeq_epi32(set, laneBit)));
#endif
    }

    // Lane permutations (kPermTable): permute(v, compressing(b)) packs the lanes set in b to the
    // bottom, permute(v, expanding(b)) spreads the bottom lanes back to the lanes set in b.
#if GZ_ISA_FMA
    using Perm = __m256i;
    static Perm perm(uint64_t bytes) {
        return _mm256_cvtepu8_epi32(_mm_cvtsi64_si128(static_cast<long long>(bytes)));
    }
    static F permute(F v, Perm p) { return F(_mm256_permutevar8x32_ps(v, p)); }
#else
    // SSE2 has no variable permute: through memory (the baseline, not the fast path).
    struct Perm {
        uint64_t bytes;
    };
    static Perm perm(uint64_t bytes) { return Perm{bytes}; }
    static F permute(F v, Perm p) {
        alignas(16) float in[size], out[size];
        v.store_aligned(in);
        for (int j = 0; j < size; ++j) out[j] = in[(p.bytes >> (8 * j)) & 0xff];
        return F::load_aligned(out);
    }
#endif
    static Perm compressing(unsigned b) { return perm(kPermTable.compress[b]); }
    static Perm expanding(unsigned b) { return perm(kPermTable.expand[b]); }
};

// 2 * H::size lanes from two H halves, with H's names and semantics lane by lane (each
// operation is H's on each half): the 16-lane algorithm on a CPU whose vectors hold 8. Its
// estimates are H's (AVX2's 12-bit rcp and rsqrt), so it is bit-identical to this build's
// Scalar, not to the AVX-512 build's 16 lanes (whose estimates have 14 bits).
template <class H> struct Twice {
    using Half = H;
    static constexpr int size = 2 * H::size;
    using HF = typename H::F;
    using HI = typename H::I;
    using HM = typename H::M;

    struct M {
        HM lo, hi;
        friend M operator&(M a, M b) { return {a.lo & b.lo, a.hi & b.hi}; }
        friend M operator|(M a, M b) { return {a.lo | b.lo, a.hi | b.hi}; }
        friend M operator^(M a, M b) { return {a.lo ^ b.lo, a.hi ^ b.hi}; }
        friend M operator~(M a) { return {H::mnot(a.lo), H::mnot(a.hi)}; }
    };
    struct F {
        HF lo, hi;
        F() = default;
        F(float v) : lo(v), hi(v) {} // NOLINT: a broadcast, as xsimd's batches take one
        F(HF l, HF h) : lo(l), hi(h) {}
        friend F operator+(F a, F b) { return {a.lo + b.lo, a.hi + b.hi}; }
        friend F operator-(F a, F b) { return {a.lo - b.lo, a.hi - b.hi}; }
        friend F operator*(F a, F b) { return {a.lo * b.lo, a.hi * b.hi}; }
        friend F operator/(F a, F b) { return {a.lo / b.lo, a.hi / b.hi}; }
        friend F operator-(F a) { return {-a.lo, -a.hi}; }
        friend M operator<(F a, F b) { return {a.lo < b.lo, a.hi < b.hi}; }
        friend M operator>(F a, F b) { return {a.lo > b.lo, a.hi > b.hi}; }
        friend M operator<=(F a, F b) { return {a.lo <= b.lo, a.hi <= b.hi}; }
        friend M operator>=(F a, F b) { return {a.lo >= b.lo, a.hi >= b.hi}; }
        friend M operator==(F a, F b) { return {a.lo == b.lo, a.hi == b.hi}; }
        friend M operator!=(F a, F b) { return {a.lo != b.lo, a.hi != b.hi}; }
    };
    struct I {
        HI lo, hi;
        I() = default;
        I(int32_t v) : lo(v), hi(v) {} // NOLINT: a broadcast
        I(HI l, HI h) : lo(l), hi(h) {}
        friend I operator+(I a, I b) { return {a.lo + b.lo, a.hi + b.hi}; }
        friend I operator-(I a, I b) { return {a.lo - b.lo, a.hi - b.hi}; }
        friend I operator*(I a, I b) { return {a.lo * b.lo, a.hi * b.hi}; }
        friend I operator&(I a, I b) { return {a.lo & b.lo, a.hi & b.hi}; }
        friend I operator|(I a, I b) { return {a.lo | b.lo, a.hi | b.hi}; }
        friend I operator^(I a, I b) { return {a.lo ^ b.lo, a.hi ^ b.hi}; }
        friend I operator>>(I a, int n) { return {a.lo >> n, a.hi >> n}; }
    };

    static F load(const float* p) { return {H::load(p), H::load(p + H::size)}; }
    static F loadu(const float* p) { return {H::loadu(p), H::loadu(p + H::size)}; }
    static I loadI(const int32_t* p) { return {H::loadI(p), H::loadI(p + H::size)}; }
    static void store(float* p, F v) { H::store(p, v.lo), H::store(p + H::size, v.hi); }
    static void storeu(float* p, F v) { H::storeu(p, v.lo), H::storeu(p + H::size, v.hi); }
    static float hmin(F v) {
        const float lo = H::hmin(v.lo), hi = H::hmin(v.hi);
        return hi < lo ? hi : lo;
    }

    static F madd(F a, F b, F c) { return {H::madd(a.lo, b.lo, c.lo), H::madd(a.hi, b.hi, c.hi)}; }
    static F nmadd(F a, F b, F c) {
        return {H::nmadd(a.lo, b.lo, c.lo), H::nmadd(a.hi, b.hi, c.hi)};
    }
    static F msub(F a, F b, F c) { return {H::msub(a.lo, b.lo, c.lo), H::msub(a.hi, b.hi, c.hi)}; }
    static F min(F a, F b) { return {H::min(a.lo, b.lo), H::min(a.hi, b.hi)}; }
    static F max(F a, F b) { return {H::max(a.lo, b.lo), H::max(a.hi, b.hi)}; }
    static F sqrt(F a) { return {H::sqrt(a.lo), H::sqrt(a.hi)}; }
    static F rcpEstimate(F a) { return {H::rcpEstimate(a.lo), H::rcpEstimate(a.hi)}; }
    static F rsqrtEstimate(F a) { return {H::rsqrtEstimate(a.lo), H::rsqrtEstimate(a.hi)}; }
    static F select(M m, F a, F b) {
        return {H::select(m.lo, a.lo, b.lo), H::select(m.hi, a.hi, b.hi)};
    }
    static M mnot(M m) { return ~m; }

    static F toFloat(I i) { return {H::toFloat(i.lo), H::toFloat(i.hi)}; }
    static I truncToInt(F f) { return {H::truncToInt(f.lo), H::truncToInt(f.hi)}; }
    static F asFloat(I i) { return {H::asFloat(i.lo), H::asFloat(i.hi)}; }
    static I asInt(F f) { return {H::asInt(f.lo), H::asInt(f.hi)}; }
    static I shiftLeft(I i, int n) { return {H::shiftLeft(i.lo, n), H::shiftLeft(i.hi, n)}; }

    static M nonNegative(I i) { return {H::nonNegative(i.lo), H::nonNegative(i.hi)}; }
    static M equal(I a, I b) { return {H::equal(a.lo, b.lo), H::equal(a.hi, b.hi)}; }
    static unsigned bits(M m) { return H::bits(m.lo) | H::bits(m.hi) << H::size; }
    static bool any(M m) { return bits(m) != 0; }
    static int count(M m) { return __builtin_popcount(bits(m)); }
    static M fromBits(unsigned b) {
        return {H::fromBits(b & ((1u << H::size) - 1)), H::fromBits(b >> H::size)};
    }

    // Permutations through memory, by the rule of kPermTable: compress packs the lanes set in
    // b to the bottom (the lanes past their count take lane 0), expand spreads the bottom lanes
    // back to the lanes set in b (the others take lane 0).
    struct Perm {
        uint8_t lane[size];
    };
    static Perm compressing(unsigned b) {
        Perm p{};
        for (int lane = 0, rank = 0; lane < size; ++lane)
            if (b >> lane & 1u) p.lane[rank++] = uint8_t(lane);
        return p;
    }
    static Perm expanding(unsigned b) {
        Perm p{};
        for (int lane = 0, rank = 0; lane < size; ++lane)
            if (b >> lane & 1u) p.lane[lane] = uint8_t(rank++);
        return p;
    }
    static F permute(F v, const Perm& p) {
        alignas(64) float in[size], out[size];
        storeu(in, v);
        for (int j = 0; j < size; ++j) out[j] = in[p.lane[j]];
        return loadu(out);
    }
};
#else
// 16 lanes of AVX-512F, with the names and semantics of Wide that the lighting uses. The
// arithmetic is written with the intrinsics (xsimd 8.1's AVX-512 rsqrt does not compile);
// comparisons and bitwise operators are xsimd's.
struct Wide16 : XsimdLanes<xsimd::avx512f> {

    static F madd(F a, F b, F c) { return F(_mm512_fmadd_ps(a, b, c)); }
    static F nmadd(F a, F b, F c) { return F(_mm512_fnmadd_ps(a, b, c)); }
    static F msub(F a, F b, F c) { return F(_mm512_fmsub_ps(a, b, c)); }
    static F min(F a, F b) { return F(_mm512_min_ps(a, b)); } // b when unordered, as SSE
    static F max(F a, F b) { return F(_mm512_max_ps(a, b)); }
    static F sqrt(F a) { return F(_mm512_sqrt_ps(a)); }
    static F rcpEstimate(F a) { return F(_mm512_rcp14_ps(a)); }
    static F rsqrtEstimate(F a) { return F(_mm512_rsqrt14_ps(a)); }
    static F select(M m, F a, F b) { return F(_mm512_mask_blend_ps(__mmask16(m), b, a)); }

    static F toFloat(I i) { return F(_mm512_cvtepi32_ps(i)); }
    static I truncToInt(F f) { return I(_mm512_cvttps_epi32(f)); }
    static F asFloat(I i) { return F(_mm512_castsi512_ps(i)); }
    static I asInt(F f) { return I(_mm512_castps_si512(f)); }
    static I shiftLeft(I i, int n) { return I(_mm512_slli_epi32(i, unsigned(n))); }

    static M mnot(M m) { return M(__mmask16(~__mmask16(m))); }

    static M nonNegative(I i) { return M(_mm512_cmpgt_epi32_mask(i, _mm512_set1_epi32(-1))); }
    static M equal(I a, I b) { return M(_mm512_cmpeq_epi32_mask(a, b)); }
    static unsigned bits(M m) { return unsigned(__mmask16(m)); }
    static bool any(M m) { return bits(m) != 0; }
    static int count(M m) { return __builtin_popcount(bits(m)); }
    static M fromBits(unsigned b) { return M(__mmask16(b)); }

    // AVX-512F compresses and expands under a mask (the lanes outside take lane 0, as Wide's
    // tables do: the zeroing forms, then lane 0 broadcast into the rest).
    struct Compress {
        __mmask16 m;
    };
    struct Expand {
        __mmask16 m;
    };
    static Compress compressing(unsigned b) { return {__mmask16(b)}; }
    static Expand expanding(unsigned b) { return {__mmask16(b)}; }
    static F permute(F v, Compress p) {
        const __m512 packed = _mm512_maskz_compress_ps(p.m, v);
        const __mmask16 rest = __mmask16(~((1u << __builtin_popcount(p.m)) - 1u));
        return F(_mm512_mask_broadcastss_ps(packed, rest, _mm512_castps512_ps128(v)));
    }
    static F permute(F v, Expand p) {
        const __m512 spread = _mm512_maskz_expand_ps(p.m, v);
        return F(_mm512_mask_broadcastss_ps(spread, __mmask16(~p.m), _mm512_castps512_ps128(v)));
    }
};
#endif

// (Builtins rather than std::fma, std::bit_cast: unoptimized builds emit those as weak symbols,
// shared with the other ISA objects.)
struct Scalar {
    using F = float;
    using I = int32_t;
    using M = bool;
    static constexpr int size = 1;

    static F load(const float* p) { return *p; }
    static F loadu(const float* p) { return *p; }
    static I loadI(const int32_t* p) { return *p; }
    static void store(float* p, F v) { *p = v; }
    static void storeu(float* p, F v) { *p = v; }
    static float hmin(F v) { return v; }

    static F madd(F a, F b, F c) {
#if GZ_ISA_FMA
        return __builtin_fmaf(a, b, c); // one vfmadd instruction under -mfma
#else
        return a * b + c;
#endif
    }
    static F nmadd(F a, F b, F c) {
#if GZ_ISA_FMA
        return __builtin_fmaf(-a, b, c);
#else
        return c - a * b;
#endif
    }
    static F msub(F a, F b, F c) {
#if GZ_ISA_FMA
        return __builtin_fmaf(a, b, -c);
#else
        return a * b - c;
#endif
    }
    static F min(F a, F b) { return a < b ? a : b; } // minss: b when unordered
    static F max(F a, F b) { return a > b ? a : b; } // maxss: b when unordered
    static F sqrt(F a) { return __builtin_sqrtf(a); }
#if GZ_ISA_AVX512
    static F rcpEstimate(F a) {
        return _mm_cvtss_f32(_mm_rcp14_ss(_mm_setzero_ps(), _mm_set_ss(a)));
    }
    static F rsqrtEstimate(F a) {
        return _mm_cvtss_f32(_mm_rsqrt14_ss(_mm_setzero_ps(), _mm_set_ss(a)));
    }
#else
    static F rcpEstimate(F a) { return _mm_cvtss_f32(_mm_rcp_ss(_mm_set_ss(a))); }
    static F rsqrtEstimate(F a) { return _mm_cvtss_f32(_mm_rsqrt_ss(_mm_set_ss(a))); }
#endif
    static F select(M m, F a, F b) { return m ? a : b; }
    static M mnot(M m) { return !m; }

    static F toFloat(I i) { return F(i); }
    static I truncToInt(F f) { return I(f); }
    static F asFloat(I i) { return __builtin_bit_cast(F, i); }
    static I asInt(F f) { return __builtin_bit_cast(I, f); }
    static I shiftLeft(I i, int n) { return I(uint32_t(i) << n); }

    static M nonNegative(I i) { return i >= 0; }
    static M equal(I a, I b) { return a == b; }
    static unsigned bits(M m) { return m ? 1u : 0u; }
    static bool any(M m) { return m; }
    static int count(M m) { return m ? 1 : 0; }
    static M fromBits(unsigned b) { return (b & 1u) != 0; }

    struct Perm {}; // one lane: every permutation is the identity
    static Perm compressing(unsigned) { return {}; }
    static Perm expanding(unsigned) { return {}; }
    static F permute(F v, Perm) { return v; }
};

// Four int64 lanes, for exact integer work on a triangle's edges: AVX2's 64-bit lanes where the
// build has them (FMA builds have AVX2), else four scalars. Integers are exact either way, so
// both give the same values; the kernels use it at every width.
struct Int64x4 {
#if GZ_ISA_FMA
    __m256i v;
    static Int64x4 fromInt32(const int32_t* p) { // p[0..3]
        return {_mm256_cvtepi32_epi64(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)))};
    }
    static Int64x4 load(const int64_t* p) {
        return {_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p))};
    }
    static Int64x4 splat(int64_t x) { return {_mm256_set1_epi64x(x)}; }
    // Each lane's low 32 bits, signed, times m's (products of two int32 are exact in int64).
    static Int64x4 mul32(Int64x4 a, Int64x4 m) { return {_mm256_mul_epi32(a.v, m.v)}; }
    static Int64x4 add(Int64x4 a, Int64x4 b) { return {_mm256_add_epi64(a.v, b.v)}; }
    // The lanes below zero, as bits; and a's lanes where m's are, else 0.
    static unsigned negative(Int64x4 a) {
        return unsigned(_mm256_movemask_pd(
            _mm256_castsi256_pd(_mm256_cmpgt_epi64(_mm256_setzero_si256(), a.v))));
    }
    static Int64x4 min0(Int64x4 a) { // min(a, 0)
        return {_mm256_and_si256(a.v, _mm256_cmpgt_epi64(_mm256_setzero_si256(), a.v))};
    }
    static Int64x4 max0(Int64x4 a) { // max(a, 0)
        return {_mm256_andnot_si256(_mm256_cmpgt_epi64(_mm256_setzero_si256(), a.v), a.v)};
    }
    void store(int64_t* p) const { _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), v); }
#else
    int64_t v[4];
    static Int64x4 fromInt32(const int32_t* p) { return {{p[0], p[1], p[2], p[3]}}; }
    static Int64x4 load(const int64_t* p) { return {{p[0], p[1], p[2], p[3]}}; }
    static Int64x4 splat(int64_t x) { return {{x, x, x, x}}; }
    static Int64x4 mul32(Int64x4 a, Int64x4 m) {
        Int64x4 r;
        for (int i = 0; i < 4; ++i) r.v[i] = int64_t(int32_t(a.v[i])) * int64_t(int32_t(m.v[i]));
        return r;
    }
    static Int64x4 add(Int64x4 a, Int64x4 b) {
        Int64x4 r;
        for (int i = 0; i < 4; ++i) r.v[i] = a.v[i] + b.v[i];
        return r;
    }
    static unsigned negative(Int64x4 a) {
        unsigned bits = 0;
        for (int i = 0; i < 4; ++i) bits |= unsigned(a.v[i] < 0) << i;
        return bits;
    }
    static Int64x4 min0(Int64x4 a) {
        for (int64_t& x : a.v) x = x < 0 ? x : 0;
        return a;
    }
    static Int64x4 max0(Int64x4 a) {
        for (int64_t& x : a.v) x = x > 0 ? x : 0;
        return a;
    }
    void store(int64_t* p) const {
        for (int i = 0; i < 4; ++i) p[i] = v[i];
    }
#endif
};

// Double lanes, for triangle setup (pipeline/setup.inl): WideD, four doubles of AVX2 (the AVX2
// build), WideD8, eight of AVX-512F (the AVX-512 build), and ScalarD, one double (every build).
// The same names with the same semantics, operation for operation, so setup computes the same
// bits per lane at every width:
// - F: IEEE double arithmetic with + - * / and unary -, each operation rounded once (the build
//   never contracts), a double converting to F as a broadcast; min/max the SSE rule (the second
//   operand when unordered); abs.
// - M: masks from the comparisons, ordered (false where a lane is NaN) but for != (true there);
//   & | &= between masks, select(m, a, b) (a where m), bits(m) (lane j at bit j).
// - floor, exact; rint, the nearest integer with ties to even (llrint in the default rounding
//   mode), for |v| < 2^51: v + 1.5 * 2^52 rounds v to an integer, and taking 1.5 * 2^52 away
//   again is exact (and gives +0, never -0); finite(v): |v| < inf (false for NaN).
// - gather(plane, index): lane j is plane[index[j]], a float or a double, as a double.
// - storeInt32 (lanes holding integers below 2^31, exactly), storeFloat (rounded to nearest),
//   store: `size` values at p.
// The AVX-512 build has WideD8 rather than WideD: eight triangles at a time took sphere_500k's
// frame (avx512, one thread) from 64.0 ms with four to 60.2 ms.
#if GZ_ISA_FMA && !GZ_ISA_AVX512
struct WideD {
    static constexpr int size = 4;
    struct M {
        __m256d v;
        friend M operator&(M a, M b) { return {_mm256_and_pd(a.v, b.v)}; }
        friend M operator|(M a, M b) { return {_mm256_or_pd(a.v, b.v)}; }
        M& operator&=(M b) { return *this = *this & b; }
    };
    struct F {
        __m256d v;
        F() = default;
        F(double x) : v(_mm256_set1_pd(x)) {} // NOLINT: a broadcast, as the scalar double
        explicit F(__m256d x) : v(x) {}
        friend F operator+(F a, F b) { return F(_mm256_add_pd(a.v, b.v)); }
        friend F operator-(F a, F b) { return F(_mm256_sub_pd(a.v, b.v)); }
        friend F operator*(F a, F b) { return F(_mm256_mul_pd(a.v, b.v)); }
        friend F operator/(F a, F b) { return F(_mm256_div_pd(a.v, b.v)); }
        friend F operator-(F a) { return F(_mm256_xor_pd(a.v, _mm256_set1_pd(-0.0))); }
        friend M operator<(F a, F b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_LT_OQ)}; }
        friend M operator<=(F a, F b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_LE_OQ)}; }
        friend M operator>(F a, F b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_GT_OQ)}; }
        friend M operator>=(F a, F b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_GE_OQ)}; }
        friend M operator==(F a, F b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_EQ_OQ)}; }
        friend M operator!=(F a, F b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_NEQ_UQ)}; }
    };

    static F min(F a, F b) { return F(_mm256_min_pd(a.v, b.v)); }
    static F max(F a, F b) { return F(_mm256_max_pd(a.v, b.v)); }
    static F abs(F a) { return F(_mm256_andnot_pd(_mm256_set1_pd(-0.0), a.v)); }
    static F select(M m, F a, F b) { return F(_mm256_blendv_pd(b.v, a.v, m.v)); }
    static unsigned bits(M m) { return unsigned(_mm256_movemask_pd(m.v)); }

    static F floor(F v) { return F(_mm256_floor_pd(v.v)); }
    static F rint(F v) {
        const F magic(6755399441055744.0); // 1.5 * 2^52
        return (v + magic) - magic;
    }
    static M finite(F v) { return abs(v) < F(__builtin_inf()); }

    // Inserted lane by lane (four scalar stores read back as one vector would stall on store
    // forwarding).
    static F gather(const float* plane, const size_t (&i)[size]) {
        return F(_mm256_cvtps_pd(_mm_setr_ps(plane[i[0]], plane[i[1]], plane[i[2]], plane[i[3]])));
    }
    static F gather(const double* plane, const size_t (&i)[size]) {
        return F(_mm256_setr_pd(plane[i[0]], plane[i[1]], plane[i[2]], plane[i[3]]));
    }
    static void storeInt32(int32_t* p, F v) {
        _mm_storeu_si128(reinterpret_cast<__m128i*>(p), _mm256_cvtpd_epi32(v.v));
    }
    static void storeFloat(float* p, F v) { _mm_storeu_ps(p, _mm256_cvtpd_ps(v.v)); }
    static void store(double* p, F v) { _mm256_storeu_pd(p, v.v); }
};
#endif

#if GZ_ISA_AVX512
struct WideD8 {
    static constexpr int size = 8;
    struct M {
        __mmask8 v;
        friend M operator&(M a, M b) { return {__mmask8(a.v & b.v)}; }
        friend M operator|(M a, M b) { return {__mmask8(a.v | b.v)}; }
        M& operator&=(M b) { return *this = *this & b; }
    };
    struct F {
        __m512d v;
        F() = default;
        F(double x) : v(_mm512_set1_pd(x)) {} // NOLINT: a broadcast, as the scalar double
        explicit F(__m512d x) : v(x) {}
        friend F operator+(F a, F b) { return F(_mm512_add_pd(a.v, b.v)); }
        friend F operator-(F a, F b) { return F(_mm512_sub_pd(a.v, b.v)); }
        friend F operator*(F a, F b) { return F(_mm512_mul_pd(a.v, b.v)); }
        friend F operator/(F a, F b) { return F(_mm512_div_pd(a.v, b.v)); }
        friend F operator-(F a) { return F(bitwise(_mm512_xor_si512, a.v, -0.0)); }
        friend M operator<(F a, F b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_LT_OQ)}; }
        friend M operator<=(F a, F b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_LE_OQ)}; }
        friend M operator>(F a, F b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_GT_OQ)}; }
        friend M operator>=(F a, F b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_GE_OQ)}; }
        friend M operator==(F a, F b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_EQ_OQ)}; }
        friend M operator!=(F a, F b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_NEQ_UQ)}; }
    };
    // A bitwise operation of AVX-512F (which has them on integers only) of v with a broadcast
    // constant c; op(c, v) for andnot.
    template <class Op> static __m512d bitwise(Op op, __m512d v, double c) {
        return _mm512_castsi512_pd(
            op(_mm512_castpd_si512(_mm512_set1_pd(c)), _mm512_castpd_si512(v)));
    }

    static F min(F a, F b) { return F(_mm512_min_pd(a.v, b.v)); }
    static F max(F a, F b) { return F(_mm512_max_pd(a.v, b.v)); }
    static F abs(F a) { return F(bitwise(_mm512_andnot_si512, a.v, -0.0)); }
    static F select(M m, F a, F b) { return F(_mm512_mask_blend_pd(m.v, b.v, a.v)); }
    static unsigned bits(M m) { return unsigned(m.v); }

    static F floor(F v) {
        return F(_mm512_roundscale_pd(v.v, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC));
    }
    static F rint(F v) {
        const F magic(6755399441055744.0); // 1.5 * 2^52
        return (v + magic) - magic;
    }
    static M finite(F v) { return abs(v) < F(__builtin_inf()); }

    static F gather(const float* plane, const size_t (&i)[size]) {
        return F(
            _mm512_cvtps_pd(_mm256_setr_ps(plane[i[0]], plane[i[1]], plane[i[2]], plane[i[3]],
                                           plane[i[4]], plane[i[5]], plane[i[6]], plane[i[7]])));
    }
    static F gather(const double* plane, const size_t (&i)[size]) {
        return F(_mm512_setr_pd(plane[i[0]], plane[i[1]], plane[i[2]], plane[i[3]], plane[i[4]],
                                plane[i[5]], plane[i[6]], plane[i[7]]));
    }
    static void storeInt32(int32_t* p, F v) {
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), _mm512_cvtpd_epi32(v.v));
    }
    static void storeFloat(float* p, F v) { _mm256_storeu_ps(p, _mm512_cvtpd_ps(v.v)); }
    static void store(double* p, F v) { _mm512_storeu_pd(p, v.v); }
};
#endif

struct ScalarD {
    using F = double;
    using M = bool;
    static constexpr int size = 1;

    static F min(F a, F b) { return a < b ? a : b; } // minsd: b when unordered
    static F max(F a, F b) { return a > b ? a : b; } // maxsd: b when unordered
    static F abs(F a) { return __builtin_fabs(a); }
    // Through an SSE2 mask, not a branch: setup's selects (winding, the top-left rule) follow
    // the data, and as branches they mispredicted enough to cost the baseline 19% of a
    // 500k-triangle frame.
    static F select(M m, F a, F b) {
        const __m128d mask = _mm_castsi128_pd(_mm_cvtsi64_si128(-int64_t(m)));
        return _mm_cvtsd_f64(
            _mm_or_pd(_mm_and_pd(mask, _mm_set_sd(a)), _mm_andnot_pd(mask, _mm_set_sd(b))));
    }
    static unsigned bits(M m) { return m ? 1u : 0u; }

#if GZ_ISA_FMA
    static F floor(F v) { return __builtin_floor(v); } // one roundsd (SSE4.1)
#else
    // SSE2 has no floor instruction: the nearest integer (exact below 2^51, as rint), less one
    // where it lies above v, with v's sign (the floor of a negative v is negative, and -0 stays
    // -0); in masks, without branches.
    static F floor(F v) {
        const __m128d x = _mm_set_sd(v), r = _mm_set_sd(rint(v));
        const __m128d above = _mm_and_pd(_mm_cmpgt_sd(r, x), _mm_set_sd(1.0));
        return _mm_cvtsd_f64(_mm_or_pd(_mm_sub_sd(r, above), _mm_and_pd(x, _mm_set_sd(-0.0))));
    }
#endif
    static F rint(F v) {
        const F magic = 6755399441055744.0; // 1.5 * 2^52
        return (v + magic) - magic;
    }
    static M finite(F v) { return abs(v) < __builtin_inf(); }

    static F gather(const float* plane, const size_t (&i)[size]) { return F(plane[i[0]]); }
    static F gather(const double* plane, const size_t (&i)[size]) { return plane[i[0]]; }
    static void storeInt32(int32_t* p, F v) { *p = int32_t(v); }
    static void storeFloat(float* p, F v) { *p = float(v); }
    static void store(double* p, F v) { *p = v; }
};

} // namespace gz::GZ_ISA
