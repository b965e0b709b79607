// math_probe.inl — the body of math_probe_<isa>.cpp (see math_probe.h): define GZ_ISA,
// GZ_ISA_FMA, GZ_ISA_AVX512 (optional), GZ_PROBE (the accessor's name) and GZ_PROBE_ISA first.
#include "math_probe.h"
#include "simd/lanes.h"

namespace gz::GZ_ISA {

#include "pipeline/shade.inl"

namespace {
using L = Scalar;
float probeReciprocal(float a) { return reciprocal<L>(a); }
float probeReciprocalSqrt(float a) { return reciprocalSqrt<L>(a); }
float probeLog2(float x) { return log2Positive<L>(x); }
float probeExp2(float y) { return exp2NonPositive<L>(y); }
float probePow(float x, float s, float zero) { return powNonNegative<L>(x, s, zero); }
float probePowInteger(float x, uint32_t n) { return powInteger<L>(x, n); }
void probeNormalize3(float& x, float& y, float& z) { normalize3<L>(x, y, z); }
void probeLightPhong(const ShadeParams& sp, bool perspective, const float* n, const float* v,
                     float* rgb) {
    if (perspective)
        lightPhong<L, true>(sp, n[0], n[1], n[2], v[0], v[1], v[2], rgb[0], rgb[1], rgb[2]);
    else
        lightPhong<L, false>(sp, n[0], n[1], n[2], v[0], v[1], v[2], rgb[0], rgb[1], rgb[2]);
}
#if GZ_ISA_AVX512
using Native = Wide16;
float (*const probeHminTwice)(const float*) = nullptr;
constexpr int kTwiceLanes = 0;
#else
using Native = Wide;
float probeHminTwiceLanes(const float* p) { return Twice<Wide>::hmin(Twice<Wide>::loadu(p)); }
float (*const probeHminTwice)(const float*) = &probeHminTwiceLanes;
constexpr int kTwiceLanes = Twice<Wide>::size;
#endif
float probeHmin(const float* p) { return Native::hmin(Native::loadu(p)); }
} // namespace

} // namespace gz::GZ_ISA

namespace gz::mathprobe {
const Probe& GZ_PROBE() {
    using namespace ::gz::GZ_ISA;
    static const Probe probe{isaName(GZ_PROBE_ISA),
                             GZ_PROBE_ISA,
                             &probeReciprocal,
                             &probeReciprocalSqrt,
                             &probeLog2,
                             &probeExp2,
                             &probePow,
                             &probePowInteger,
                             &probeNormalize3,
                             &probeLightPhong,
                             &probeHmin,
                             Native::size,
                             probeHminTwice,
                             kTwiceLanes};
    return probe;
}
} // namespace gz::mathprobe
