// embed_example — shading fragments you hold in SoA arrays with gz/shade.h.
//
// Shades a row of fragments on a sphere's silhouette-to-center arc under the seed's three lights
// and prints their colors: the program an embedding user would start from.
#include <gz/shade.h>

#include <cmath>
#include <cstdio>
#include <vector>

int main() {
    constexpr size_t n = 9;
    std::vector<float> nx(n), ny(n), nz(n), r(n, 0.8f), g(n, 0.75f), b(n, 0.7f);
    std::vector<float> px(n), py(n), pz(n, -5.f);
    for (size_t i = 0; i < n; ++i) {
        const float angle = float(i) / float(n - 1) * 1.5707963f; // from facing us to grazing
        nx[i] = std::sin(angle);
        nz[i] = std::cos(angle);
        px[i] = nx[i];
    }
    const gz::Light lights[] = {{{0, -1, 0}, {1, 0.1f, 0.1f}},
                                {{-1, 0, 0}, {0.1f, 1, 0.1f}},
                                {{0, 0, -1}, {0.1f, 0.1f, 1}}};
    std::vector<float> outR(n), outG(n), outB(n);
    gz::shadeFragments({nx.data(), ny.data(), nz.data(), r.data(), g.data(), b.data(), px.data(),
                        py.data(), pz.data(), n},
                       lights, {0.1f, 0.3f, 0.6f, 3.f}, gz::Projection::Perspective,
                       {outR.data(), outG.data(), outB.data()});
    for (size_t i = 0; i < n; ++i)
        std::printf("N = (%.3f, %.3f, %.3f)  ->  RGB = (%.4f, %.4f, %.4f)\n", nx[i], ny[i], nz[i],
                    outR[i], outG[i], outB[i]);
    return 0;
}
