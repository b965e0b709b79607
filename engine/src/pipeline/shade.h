// shade.h — the lighting's records: lights and material as the kernels use them, and the
// embedding API's job (gz/shade.h). The lighting itself is shade.inl.
//
// Plain data with raw pointers only: shared by the ISA builds, so no inline code that could be
// merged between them (ShadeParams' one constructor with code is in dispatch.cpp).
#pragma once

#include <cstddef>
#include <cstdint>

namespace gz {

// One light as the kernels use it: L toward the light (unit, eye space) and kD*I, kS*I.
struct LightK {
    float lx, ly, lz;
    float kdR, kdG, kdB;
    float ksR, ksG, ksB;
};

// The largest kD*I or kS*I whose terms need no clamp. lightPhong's diffuse min(max(N.L, 0), 1)
// is at most 1 and its specular at most 1 + 2^-22 (powInteger takes x <= 1; exp2NonPositive
// clamps its exponent to <= 0, where its polynomial is <= 1; 0^0 = 1), so k <= 1 - 2^-14 keeps
// every term below 1 - 2^-15.
inline constexpr float kUnclampedTermMax = 1.f - 0x1p-14f;

// How the lit terms are clamped to [0, 1] (gz/gz.h): both ends (some kD*I or kS*I is negative,
// infinite or NaN), only the upper end (all are finite and >= 0), or not at all (all lie in
// [0, kUnclampedTermMax]; then the clamps cannot act and each term is one multiply-add into
// the sum).
enum class TermClamp : uint8_t { None, Upper, Both };

inline constexpr uint32_t kMaxIntegerPower = 1u << 16;

// A draw's lights and material as the lighting code uses them. The last three members are
// derived from the others by the constructor, once per draw instead of once per fragment.
struct ShadeParams {
    ShadeParams() = default;
    ShadeParams(const LightK* lights, int lightCount, float kA, float s); // dispatch.cpp
    const LightK* lights = nullptr;
    int lightCount = 0;
    float kA = 0, s = 0;
    // x^s for 0 <= x < specularCut is taken to be 0^s. For s > 0 the cut is 2^(-25/s), so what
    // is dropped is below 2^-25 (under half an ulp of 1); for s = 0 it is +inf, since then every
    // x^s is 1 = 0^0: no pow is evaluated at all.
    float specularCut = 0;
    // Which clamps of the lit terms clamp(kD*I*diffuse) and clamp(kS*I*specular) can act.
    TermClamp termClamp = TermClamp::Both;
    // s when it is a whole number in [1, kMaxIntegerPower], else 0: then x^s is computed by
    // repeated squaring (a few multiplies instead of exp2 and log2, and more exact).
    uint32_t integerPower = 0;
};

// The embedding API's job (gz/shade.h): shade `count` fragments held in SoA arrays.
struct ShadeJob {
    const float *nx, *ny, *nz, *px, *py, *pz, *r, *g, *b;
    float *outR, *outG, *outB;
    size_t count;
    ShadeParams params;
    bool perspective;
};

} // namespace gz
