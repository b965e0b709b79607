// math_probe.h — the kernels' bounded-error math (shade.inl) on one lane, built at each ISA level
// (math_probe_<isa>.cpp, each with that level's flags and inside its own namespace, as the
// kernels are), behind plain function pointers, so that math_test.cpp, built for any x86-64,
// tests every level the CPU runs: the baseline, AVX2 + FMA, and AVX-512's 14-bit estimates.
#pragma once

#include "pipeline/kernels.h"

#include <cstdint>

namespace gz::mathprobe {

struct Probe {
    const char* name;
    Isa isa;
    float (*reciprocal)(float);
    float (*reciprocalSqrt)(float);
    float (*log2Positive)(float);
    float (*exp2NonPositive)(float);
    float (*powNonNegative)(float x, float s, float powOfZero);
    float (*powInteger)(float x, uint32_t n);
    void (*normalize3)(float& x, float& y, float& z);
    // lightPhong on one fragment: n and v as given (not normalized), rgb in and out.
    void (*lightPhong)(const ShadeParams& sp, bool perspective, const float* n, const float* v,
                       float* rgb);
    // hmin over the level's widest native lanes (Wide16, or Wide) and over Twice<Wide> (null
    // where the level has none): the least of hminLanes (twiceLanes) floats at p.
    float (*hmin)(const float* p);
    int hminLanes;
    float (*hminTwice)(const float* p);
    int twiceLanes;
};

const Probe& baselineProbe();
const Probe& avx2Probe();
const Probe& avx512Probe();

} // namespace gz::mathprobe
