// dispatch.cpp — picks the kernels for the running CPU.
#include "pipeline/kernels.h"

#include "simd/cpu.h"

#include <gz/mesh.h>

#include <cfloat>
#include <cmath>

namespace gz {

ShadeParams::ShadeParams(const LightK* lights_, int lightCount_, float kA_, float s_)
    : lights(lights_), lightCount(lightCount_), kA(kA_), s(s_) {
    specularCut = s > 0.f ? float(std::exp2(-25.0 / double(s))) : INFINITY;
    if (s >= 1.f && s <= float(kMaxIntegerPower) && s == std::floor(s)) integerPower = uint32_t(s);
    bool nonNegative = true, belowOne = true;
    for (int i = 0; i < lightCount; ++i) {
        const LightK& l = lights[i];
        for (const float k : {l.kdR, l.kdG, l.kdB, l.ksR, l.ksG, l.ksB}) {
            // Infinite k gives 0 * inf = NaN on unlit lanes: only clamp01 maps that to the 0
            // a skipped lane adds.
            nonNegative = nonNegative && k >= 0.f && k <= FLT_MAX;
            belowOne = belowOne && k <= kUnclampedTermMax;
        }
    }
    termClamp = !nonNegative ? TermClamp::Both : belowOne ? TermClamp::None : TermClamp::Upper;
}

bool isaSupported(Isa isa) {
    switch (isa) {
    case Isa::Avx512:
        return simd::cpuHasAvx2Fma() && simd::cpuHasAvx512();
    case Isa::Avx2:
    case Isa::Avx2x16:
        return simd::cpuHasAvx2Fma();
    default:
        return true;
    }
}

Isa resolveIsa(Isa requested) {
    if (requested != Isa::Auto) return requested;
    for (Isa isa : {Isa::Avx512, Isa::Avx2}) // best first
        if (isaSupported(isa)) return isa;
    return Isa::Baseline;
}

const Kernels& kernelsFor(Isa isa, Backend backend) {
    bool wide = backend == Backend::Simd;
    switch (resolveIsa(isa)) {
    case Isa::Avx512:
        if (!isaSupported(Isa::Avx512)) throw Error("this CPU cannot run the AVX-512 kernels");
        return wide ? avx512::wideKernels() : avx512::scalarKernels();
    case Isa::Avx2:
        if (!isaSupported(Isa::Avx2)) throw Error("this CPU cannot run the AVX2+FMA kernels");
        return wide ? avx2::wideKernels() : avx2::scalarKernels();
    case Isa::Avx2x16:
        if (!isaSupported(Isa::Avx2x16)) throw Error("this CPU cannot run the AVX2+FMA kernels");
        return wide ? avx2::twiceKernels() : avx2::scalarKernels();
    default:
        return wide ? sse2::wideKernels() : sse2::scalarKernels();
    }
}

const char* backendName(Backend b) { return b == Backend::Simd ? "simd" : "scalar"; }

const char* isaName(Isa isa) {
    switch (isa) {
    case Isa::Avx2:
        return "avx2";
    case Isa::Baseline:
        return "baseline";
    case Isa::Avx512:
        return "avx512";
    case Isa::Avx2x16:
        return "avx2x16";
    default:
        return "auto";
    }
}

} // namespace gz
