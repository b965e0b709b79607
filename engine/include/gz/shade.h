// gz/shade.h — the embedding API: shade fragments you hold in SoA arrays.
//
//   gz::FragmentsIn in{nx, ny, nz, r, g, b, px, py, pz, count};
//   gz::ColorsOut out{outR, outG, outB};
//   gz::Light lights[] = {{{0, -1, 0}, {1, 0.1f, 0.1f}}};
//   gz::shadeFragments(in, lights, {0.1f, 0.3f, 0.6f, 3}, gz::Projection::Perspective, out);
//
// Everything is in one space of your choosing (usually eye space, +z toward the viewer):
// normals, positions and light directions. Each fragment gets the Gz lighting equation
// (gz/gz.h): kA*c + sum over lights of clamp(kD*I*max(N.L,0), 0, 1)
// + (N.L > 0 ? clamp(kS*I*max(R.V,0)^s, 0, 1) : 0), with N the normalized normal (a zero normal
// gets ambient only), L = -normalize(light direction), R = 2(N.L)N - L, and V = (0,0,1) under
// Projection::Orthographic or -normalize(position) under Projection::Perspective. Colors are
// linear and not clamped. The result is bit-identical between Backend::Simd and
// Backend::Scalar (for one Isa), whatever the count and alignment: it is the kernel the renderer
// lights its fragments with.
#pragma once

#include <gz/backend.h>

#include <cstddef>
#include <span>

namespace gz {

struct Light {
    float direction[3]; // the way the light travels (need not be unit length, must not be zero)
    float color[3];     // linear RGB intensity
};

struct Material {
    float kA, kD, kS, s; // ambient, diffuse, specular coefficients; specular exponent (all >= 0)
};

enum class Projection { Orthographic, Perspective };

// Input arrays of `count` floats each. px/py/pz are read only under Projection::Perspective
// (they may be null otherwise). No alignment is required.
struct FragmentsIn {
    const float *nx, *ny, *nz; // normals
    const float *r, *g, *b;    // base colors
    const float *px, *py, *pz; // positions
    size_t count;
};

struct ColorsOut {
    float *r, *g, *b; // `count` floats each; may alias the input color arrays
};

// Shades in.count fragments on the calling thread (flush-to-zero set for the call). Throws
// gz::Error on a null array, a zero light direction, or a negative / non-finite material.
void shadeFragments(const FragmentsIn& in, std::span<const Light> lights, const Material& material,
                    Projection projection, const ColorsOut& out, Backend backend = Backend::Simd,
                    Isa isa = Isa::Auto);

} // namespace gz
