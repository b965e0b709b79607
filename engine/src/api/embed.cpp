// embed.cpp — the embedding API (gz/shade.h) over the shading kernel.
#include <gz/mesh.h>
#include <gz/shade.h>

#include "pipeline/kernels.h"
#include "simd/cpu.h"

#include <cmath>
#include <vector>

namespace gz {

void shadeFragments(const FragmentsIn& in, std::span<const Light> lights, const Material& m,
                    Projection projection, const ColorsOut& out, Backend backend, Isa isa) {
    const bool perspective = projection == Projection::Perspective;
    if (in.count == 0) return;
    if (!in.nx || !in.ny || !in.nz || !in.r || !in.g || !in.b || !out.r || !out.g || !out.b ||
        (perspective && (!in.px || !in.py || !in.pz)))
        throw Error("shadeFragments: null array");
    for (float v : {m.kA, m.kD, m.kS, m.s})
        if (!(v >= 0.f) || !std::isfinite(v))
            throw Error("shadeFragments: material coefficients must be finite and >= 0");

    std::vector<LightK> lk;
    lk.reserve(lights.size());
    for (const Light& l : lights) {
        const double x = l.direction[0], y = l.direction[1], z = l.direction[2];
        const double len = std::sqrt(x * x + y * y + z * z);
        if (!(len > 0.0) || !std::isfinite(len))
            throw Error("shadeFragments: light directions must be finite and non-zero");
        lk.push_back(LightK{float(-x / len), float(-y / len), float(-z / len), m.kD * l.color[0],
                            m.kD * l.color[1], m.kD * l.color[2], m.kS * l.color[0],
                            m.kS * l.color[1], m.kS * l.color[2]});
    }
    ShadeJob job{
        in.nx,      in.ny, in.nz, in.px, in.py, in.pz,    in.r,
        in.g,       in.b,  out.r, out.g, out.b, in.count, {lk.data(), int(lk.size()), m.kA, m.s},
        perspective};
    simd::FlushDenormals ftz;
    kernelsFor(isa, backend).shade(job);
}

} // namespace gz
