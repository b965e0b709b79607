// variants.h — every backend at every ISA level, for parametrized rendering tests.
#pragma once

#include <gz/gz.h>

#include <gtest/gtest.h>

#include <ostream>
#include <string>

namespace gz::test {

struct Variant {
    Backend backend;
    Isa isa;
};

inline void PrintTo(const Variant& v, std::ostream* os) {
    *os << backendName(v.backend) << "/" << isaName(v.isa);
}

inline bool cpuRuns(Isa isa) { return isaSupported(isa); }

inline std::string variantName(const testing::TestParamInfo<Variant>& info) {
    return std::string(backendName(info.param.backend)) + "_" + isaName(info.param.isa);
}

inline const Variant kVariants[] = {
    {Backend::Simd, Isa::Avx512}, {Backend::Scalar, Isa::Avx512}, {Backend::Simd, Isa::Avx2},
    {Backend::Scalar, Isa::Avx2}, {Backend::Simd, Isa::Baseline}, {Backend::Scalar, Isa::Baseline},
    {Backend::Simd, Isa::Avx2x16}}; // (its scalar twin is Avx2's)

} // namespace gz::test
