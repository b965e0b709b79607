// mesh_gen — writes benchmark meshes in the seed's triangle format.
//
//   gz_mesh_gen sphere TRIANGLES OUT.tris   a UV sphere of radius 1 with about TRIANGLES
//                                           triangles, smooth normals, one color
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

struct V {
    double x, y, z;
};

int writeSphere(long triangles, const char* path) {
    // A UV sphere with s segments and r rings has 2 s (r - 1) triangles; take s = 2 r.
    const int rings = std::max(3, int(std::lround(std::sqrt(triangles / 4.0))));
    const int segments = 2 * rings;
    auto at = [&](int ring, int seg) {
        const double theta = M_PI * ring / rings, phi = 2 * M_PI * seg / segments;
        return V{std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi)};
    };
    std::vector<V> tris;
    for (int ring = 0; ring < rings; ++ring)
        for (int seg = 0; seg < segments; ++seg) {
            const V a = at(ring, seg), b = at(ring, seg + 1), c = at(ring + 1, seg),
                    d = at(ring + 1, seg + 1);
            if (ring != 0) tris.insert(tris.end(), {a, c, b}); // the pole rows have one triangle
            if (ring != rings - 1) tris.insert(tris.end(), {b, c, d});
        }
    FILE* f = std::fopen(path, "w");
    if (!f) {
        std::perror(path);
        return 1;
    }
    std::fprintf(f, "%zu\n", tris.size() / 3);
    for (const V& v : tris) // unit sphere: the normal is the position
        std::fprintf(f, "%.7g %.7g %.7g %.7g %.7g %.7g 0.8 0.75 0.7 1\n", v.x, v.y, v.z, v.x, v.y,
                     v.z);
    return std::fclose(f) == 0 ? 0 : 1;
}

} // namespace

int main(int argc, char** argv) {
    if (argc == 4 && std::string(argv[1]) == "sphere")
        return writeSphere(std::atol(argv[2]), argv[3]);
    std::fprintf(stderr, "usage: gz_mesh_gen sphere TRIANGLES OUT.tris\n");
    return 2;
}
