// The lighting of packed fragments for AVX-512F: 16 lanes and their scalar twin, which takes
// the same 14-bit reciprocal estimates. The only source built with -mavx512f. The rest of the
// AVX-512 level is the AVX2 build's (kernels_avx2.cpp): its vertex stage, setup and raster,
// whose tile kernel calls these on its queue of Phong fragments.
#define GZ_ISA avx512
#define GZ_ISA_FMA 1
#define GZ_ISA_AVX512 1
#include "pipeline/kernels.h"
#include "simd/lanes.h"

namespace gz::avx512 {

#include "pipeline/shade.inl"

void shadeWide(const ShadeJob& job) { shadeKernel<Wide16>(job); }
void shadeScalar(const ShadeJob& job) { shadeKernel<Scalar>(job); }

namespace {

// Two 8-float halves in one vector.
inline __m512 join(__m256 lo, __m256 hi) {
    return _mm512_castpd_ps(
        _mm512_insertf64x4(_mm512_castps_pd(_mm512_castps256_ps512(lo)), _mm256_castps_pd(hi), 1));
}

// Stamps s0 and s1 (s1 may be s0) of triangles t0, t1: their varyings interpolated as raster.inl's
// interpolate does lane by lane, lit, and stored.
template <bool Perspective>
void lightPair(const TriSetup& t0, StampData& s0, const TriSetup& t1, StampData& s1,
               const ShadeParams& sp) {
    using L = Wide16;
    using F = L::F;
    const F b1(join(_mm256_load_ps(s0.r), _mm256_load_ps(s1.r)));
    const F b2(join(_mm256_load_ps(s0.g), _mm256_load_ps(s1.g)));
    // Each triangle's kVaryings values of v0, d1 and d2 in one vector (masked loads read nothing
    // past the arrays); varying k of t0 in lanes 0-7 and of t1 in lanes 8-15 by one permute.
    constexpr __mmask16 kFirst = (1u << kVaryings) - 1;
    const auto both = [&](const float* a0, const float* a1, int k) {
        const __m512i lane = _mm512_add_epi32(
            _mm512_setr_epi32(0, 0, 0, 0, 0, 0, 0, 0, 16, 16, 16, 16, 16, 16, 16, 16),
            _mm512_set1_epi32(k));
        return F(_mm512_permutex2var_ps(_mm512_maskz_loadu_ps(kFirst, a0), lane,
                                        _mm512_maskz_loadu_ps(kFirst, a1)));
    };
    const auto field = [&](int k) {
        const F v0 = both(t0.v0, t1.v0, k), d1 = both(t0.d1, t1.d1, k), d2 = both(t0.d2, t1.d2, k);
        return L::madd(b2, d2, L::madd(b1, d1, v0));
    };
    F r, g, b, a;
    shadeVaryings<L, Perspective>(sp, field, r, g, b, a);
    const auto put = [](float* p0, float* p1, __m512 v) {
        _mm256_store_ps(p1, _mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(v), 1)));
        _mm256_store_ps(p0, _mm512_castps512_ps256(v));
    };
    put(s0.r, s1.r, r);
    put(s0.g, s1.g, g);
    put(s0.b, s1.b, b);
    put(s0.a, s1.a, a);
}

} // namespace

void lightStamps(const StampLightJob& job) {
    for (size_t i = 0; i < job.count; i += 2) {
        const size_t j = i + 1 < job.count ? i + 1 : i; // an odd last stamp pairs with itself
        if (job.perspective)
            lightPair<true>(*job.tris[i], *job.stamps[i], *job.tris[j], *job.stamps[j],
                            *job.params);
        else
            lightPair<false>(*job.tris[i], *job.stamps[i], *job.tris[j], *job.stamps[j],
                             *job.params);
    }
}

} // namespace gz::avx512
