// seed_main — the seed's application, in the seed's style and order, against gz/seed.h.
//
// Reads a Tris file (a triangle count, then per vertex `x y z nx ny nz r g b a`), lights the
// teapot with a red, a green and a blue light, and writes the seed's four images: Gouraud and
// Phong shading, each from two views. The same scene as data/seed.scene, so
// `gz_seed_example data/teapot.tris DIR` and `gzrender data/seed.scene --out-dir DIR` write the
// same four files (tests/seed_program_test.cpp checks it byte for byte).
//
// Usage: gz_seed_example [TRIS_FILE [OUT_DIR]]   (default: Tris.txt and the current folder)
#include <gz/seed.h>

#include <cstdio>
#include <exception>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct TrisFile {
    std::vector<GzVertex> vertices;
    std::vector<GzVector> normals;
    std::vector<GzColor> colors;
};

// The seed's input, read the way its main does, but every failure names the file and line.
TrisFile readTris(const std::string& path) {
    std::ifstream fi(path);
    if (!fi) throw gz::Error(path + ": cannot open");
    TrisFile tris;
    std::string line;
    int lineNo = 0;
    const auto next = [&] {
        while (std::getline(fi, line)) {
            ++lineNo;
            if (line.find_first_not_of(" \t\r") != std::string::npos) return true;
        }
        return false;
    };
    GzInt nT = 0;
    if (!next() || !(std::istringstream(line) >> nT) || nT < 0)
        throw gz::Error(path + ":" + std::to_string(lineNo) + ": expected a triangle count");
    for (GzInt i = 0; i < 3 * nT; ++i) {
        GzVertex v;
        GzVector n;
        GzColor c;
        if (!next()) throw gz::Error(path + ":" + std::to_string(lineNo) + ": expected a vertex");
        std::istringstream in(line);
        if (!(in >> v[X] >> v[Y] >> v[Z] >> n[X] >> n[Y] >> n[Z] >> c[R] >> c[G] >> c[B] >> c[A]))
            throw gz::Error(path + ":" + std::to_string(lineNo) +
                            ": expected x y z nx ny nz r g b a");
        tris.vertices.push_back(v);
        tris.normals.push_back(n);
        tris.colors.push_back(c);
    }
    return tris;
}

void drawTris(Gz& gz, const TrisFile& tris) {
    gz.begin(GZ_TRIANGLES);
    for (size_t i = 0; i < tris.vertices.size(); ++i) {
        gz.addVertex(tris.vertices[i]);
        gz.addNormal(tris.normals[i]);
        gz.addColor(tris.colors[i]);
    }
    gz.end();
}

} // namespace

int main(int argc, char** argv) {
    const std::string trisPath = argc > 1 ? argv[1] : "Tris.txt";
    const std::string outDir = argc > 2 ? std::string(argv[2]) + "/" : "";
    try {
        const TrisFile tris = readTris(trisPath);

        Gz gz;
        gz.initFrameSize(320, 240);
        gz.clearColor(GzColor(0, 0, 0));
        gz.clearDepth(-100);
        gz.enable(GZ_DEPTH_TEST);
        gz.enable(GZ_LIGHTING);

        gz.addLight(GzVector(0, -1, 0), GzColor(1, 0.1, 0.1)); // red, from above
        gz.addLight(GzVector(-1, 0, 0), GzColor(0.1, 1, 0.1)); // green, from +x
        gz.addLight(GzVector(0, 0, -1), GzColor(0.1, 0.1, 1)); // blue, from +z
        gz.material(0.1, 0.3, 0.6, 3);

        const GzInt models[2] = {GZ_GOURAUD, GZ_PHONG};
        const char* names[2] = {"Gouraud", "Phong"};
        for (int m = 0; m < 2; ++m) {
            gz.shadeModel(models[m]);

            // View 1: orthographic, from (10, 10, 10).
            gz.clear(GZ_COLOR_BUFFER | GZ_DEPTH_BUFFER);
            gz.lookAt(10, 10, 10, 0, 0, 0, 0, 1, 0);
            gz.orthographic(-2.4, 2.4, -1.8, 1.8, 1, 30);
            gz.translate(0, -1, 0);
            drawTris(gz, tris);
            gz.toImage().save(outDir + names[m] + "TeaPot1.bmp");

            // View 2: perspective, from (3, 3, 3).
            gz.clear(GZ_COLOR_BUFFER | GZ_DEPTH_BUFFER);
            gz.lookAt(3, 3, 3, 0, 0, 0, 0, 1, 0);
            gz.perspective(50, 1.3333, 1, 10);
            gz.rotate(45, 1, 0, 0);
            gz.translate(0, -1, 0);
            drawTris(gz, tris);
            gz.toImage().save(outDir + names[m] + "TeaPot2.bmp");
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 1;
    }
    return 0;
}
