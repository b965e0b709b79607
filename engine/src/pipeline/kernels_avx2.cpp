// The kernels for AVX2 + FMA, 8 lanes (and their scalar twin, built with the same flags).
// The only source built with -mavx2 -mfma alone.
#define GZ_ISA avx2
#define GZ_ISA_FMA 1
#include "pipeline/kernels_isa.inl"

// The AVX-512 level: these kernels, with the Phong fragments lit by kernels_avx512.cpp (16
// lanes, whole stamps two at a time in place; its scalar twin for the scalar backend).
namespace gz::avx2 {
struct Avx512Lighting {
    static constexpr bool kOwn = false, kStamps = true;
    static void shade(const ShadeJob& job) { avx512::shadeWide(job); }
    static void stamps(const StampLightJob& job) { avx512::lightStamps(job); }
};
struct Avx512ScalarLighting {
    static constexpr bool kOwn = false, kStamps = false;
    static void shade(const ShadeJob& job) { avx512::shadeScalar(job); }
    static void stamps(const StampLightJob&) {}
};
} // namespace gz::avx2

// The 16-lane algorithm from two AVX2 halves (simd/lanes.h Twice): bit-identical to this
// build's scalar twin, for testing the 16-lane kernels on CPUs without AVX-512.
namespace gz::avx2 {
const Kernels& twiceKernels() {
    using L = Twice<Wide>;
    static const Kernels table{&vertexKernel<L>, nullptr, &shadeKernel<L>, nullptr};
    return table;
}
} // namespace gz::avx2

namespace gz::avx512 {
const Kernels& wideKernels() {
    return avx2::kernelTable<avx2::Wide, &avx2::setupKernel, avx2::Avx512Lighting>();
}
const Kernels& scalarKernels() {
    return avx2::kernelTable<avx2::Scalar, nullptr, avx2::Avx512ScalarLighting>();
}
} // namespace gz::avx512
