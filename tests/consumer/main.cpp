// gz_consumer — uses an installed Gz through its public headers only, and checks the results.
//
// 1. gz/shade.h (the embedding API): single fragments against values worked out by hand from the
//    lighting equation, a batch that is not a multiple of 8 (Simd bit-identical to Scalar), and
//    an error thrown across the library boundary.
// 2. gz::Gz (the facade): a lit half-screen triangle, its coverage and its color.
// Built as gz_consumer_io (links Gz::io), it also saves the frame with gz::Image::save (PNG and
// EXR) and loads a mesh with gz::io::loadMesh.
// Exits 1 on the first wrong value, naming it.
#include <gz/gz.h>
#include <gz/shade.h>
#ifdef GZ_CONSUMER_IO
#include <gz/mesh_io.h>
#endif

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <vector>

namespace {

int failures = 0;

void check(bool ok, const char* what) {
    if (!ok) {
        std::fprintf(stderr, "gz_consumer: FAILED: %s\n", what);
        ++failures;
    }
}

void checkNear(float got, double want, const char* what) {
    if (!(std::fabs(got - want) <= 1e-5)) {
        std::fprintf(stderr, "gz_consumer: FAILED: %s: got %.7f, want %.7f\n", what, got, want);
        ++failures;
    }
}

const gz::Material kMaterial{0.1f, 0.3f, 0.6f, 3.f}; // the seed's kA kD kS s

struct Rgb {
    float r, g, b;
};

// One fragment: normal n, base color c, eye-space position p, one light.
Rgb shadeOne(const float (&n)[3], const float (&c)[3], const float (&p)[3], const gz::Light& light,
             gz::Projection projection) {
    Rgb out{};
    gz::shadeFragments({&n[0], &n[1], &n[2], &c[0], &c[1], &c[2], &p[0], &p[1], &p[2], 1},
                       {&light, 1}, kMaterial, projection, {&out.r, &out.g, &out.b});
    return out;
}

void checkRgb(Rgb got, double r, double g, double b, const char* what) {
    checkNear(got.r, r, what);
    checkNear(got.g, g, what);
    checkNear(got.b, b, what);
}

void embedding() {
    using P = gz::Projection;
    const gz::Light white{{0, 0, -1}, {1, 1, 1}}; // travels toward -z: L = (0,0,1)
    const float p0[3] = {0, 0, -5};

    // Head-on: N.L = 1, R = N, R.V = 1 -> kA*c + kD + kS = 0.05 + 0.3 + 0.6.
    checkRgb(shadeOne({0, 0, 1}, {0.5f, 0.5f, 0.5f}, p0, white, P::Orthographic), 0.95, 0.95, 0.95,
             "head-on, orthographic");
    // The same under perspective from straight ahead: V = -normalize(0,0,-5) = (0,0,1).
    checkRgb(shadeOne({0, 0, 1}, {0.5f, 0.5f, 0.5f}, p0, white, P::Perspective), 0.95, 0.95, 0.95,
             "head-on, perspective");
    // Perspective off axis: P = (3,0,-4), V = (-0.6,0,0.8), R.V = 0.8 -> 0.05 + 0.3 + 0.6*0.512.
    checkRgb(shadeOne({0, 0, 1}, {0.5f, 0.5f, 0.5f}, {3, 0, -4}, white, P::Perspective), 0.6572,
             0.6572, 0.6572, "off-axis eye, perspective");
    // Light at 45 degrees, colored, normal not unit length: L = (0,1,1)/sqrt2, N.L = R.V = 1/sqrt2
    // -> kA*c + I*(0.3/sqrt2 + 0.6/sqrt2^3).
    const double k = 0.3 / std::sqrt(2.0) + 0.6 / (2.0 * std::sqrt(2.0));
    const gz::Light orange{{0, -1, -1}, {1, 0.5f, 0}};
    checkRgb(shadeOne({0, 0, 2}, {0.2f, 0.4f, 0.6f}, p0, orange, P::Orthographic), 0.02 + k,
             0.04 + 0.5 * k, 0.06, "45-degree colored light");
    // Grazing (N.L = 0) and back-facing (N.L < 0): ambient only, no specular.
    checkRgb(shadeOne({0, 1, 0}, {1, 1, 1}, p0, white, P::Orthographic), 0.1, 0.1, 0.1, "grazing");
    checkRgb(shadeOne({0, 0, -1}, {1, 0.5f, 0.25f}, p0, white, P::Orthographic), 0.1, 0.05, 0.025,
             "back-facing");

    // A batch of 19 (two full stamps and a tail), unaligned by one float: every fragment equal
    // to the hand value, and the 8-lane kernels bit-identical to the scalar twin.
    constexpr size_t n = 19;
    std::vector<float> nx(n + 1, 0), ny(n + 1, 0), nz(n + 1, 2), r(n + 1, 0.2f), g(n + 1, 0.4f),
        b(n + 1, 0.6f);
    const gz::FragmentsIn in{
        nx.data() + 1, ny.data() + 1, nz.data() + 1, r.data() + 1, g.data() + 1,
        b.data() + 1,  nullptr,       nullptr,       nullptr,      n};
    std::vector<float> wide(3 * n), one(3 * n);
    gz::shadeFragments(in, {&orange, 1}, kMaterial, P::Orthographic,
                       {wide.data(), wide.data() + n, wide.data() + 2 * n}, gz::Backend::Simd);
    gz::shadeFragments(in, {&orange, 1}, kMaterial, P::Orthographic,
                       {one.data(), one.data() + n, one.data() + 2 * n}, gz::Backend::Scalar);
    for (size_t i = 0; i < n; ++i) {
        checkNear(wide[i], 0.02 + k, "batch red");
        checkNear(wide[n + i], 0.04 + 0.5 * k, "batch green");
        checkNear(wide[2 * n + i], 0.06, "batch blue");
    }
    check(std::memcmp(wide.data(), one.data(), wide.size() * sizeof(float)) == 0,
          "Simd and Scalar backends bit-identical");

    // Errors are gz::Error, catchable across the static library.
    bool threw = false;
    try {
        const gz::Light zero{{0, 0, 0}, {1, 1, 1}};
        shadeOne({0, 0, 1}, {1, 1, 1}, p0, zero, P::Orthographic);
    } catch (const gz::Error&) {
        threw = true;
    }
    check(threw, "a zero light direction throws gz::Error");
}

// A 32x32 frame looking down -z at the triangle (-1,-1), (1,-1), (-1,1) that fills the lower-left
// half of the view; lit head-on (Phong), so every covered pixel is 0.05 + 0.3 + 0.6 = 0.95.
// Without a format the frame is RGBA8, the default.
gz::Image renderTriangle(gz::Backend backend, const gz::PixelFormat* format = nullptr) {
    gz::Options options;
    options.backend = backend;
    gz::Gz gz(options);
    if (format)
        gz.initFrameSize(32, 32, *format);
    else
        gz.initFrameSize(32, 32);
    gz.clearColor({0, 0, 0.25f, 1});
    gz.clear();
    gz.enable(gz::GZ_DEPTH_TEST | gz::GZ_LIGHTING);
    gz.shadeModel(gz::GZ_PHONG);
    gz.addLight({0, 0, -1}, {1, 1, 1});
    gz.material(kMaterial.kA, kMaterial.kD, kMaterial.kS, kMaterial.s);
    gz.lookAt({0, 0, 1}, {0, 0, 0}, {0, 1, 0});
    gz.orthographic(-1, 1, -1, 1, 0.5f, 2);
    gz.begin(gz::GZ_TRIANGLES);
    gz.addNormal({0, 0, 1});
    gz.addColor({0.5f, 0.5f, 0.5f, 1});
    gz.addVertex({-1, -1, 0});
    gz.addVertex({1, -1, 0});
    gz.addVertex({-1, 1, 0});
    gz.end();
    const gz::FrameStats stats = gz.stats();
    gz::Image image = gz.toImage();
    check(stats.triangles == 1, "stats: one triangle submitted");
    if (!format) {
        check(image.format() == gz::PixelFormat::Rgba8, "the default frame is RGBA8");
        return image;
    }
    check(image.format() == *format, "toImage() is in the frame's format");

    // Pixel (x, y) (row 0 at the top) has its center inside iff x < y; the 32 centers on the
    // diagonal lie on the edge, which the fill rule puts either all in or all out.
    size_t covered = 0;
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            const float* p = image.pixel(x, y);
            const bool lit = p[0] > 0.5f;
            covered += lit;
            if (x < y || lit) {
                checkNear(p[0], 0.95, "covered pixel red");
                checkNear(p[1], 0.95, "covered pixel green");
                checkNear(p[2], 0.95, "covered pixel blue");
                checkNear(p[3], 1, "covered pixel alpha");
            } else if (x > y) {
                check(p[0] == 0 && p[1] == 0 && p[2] == 0.25f && p[3] == 1,
                      "uncovered pixel keeps the clear color");
            }
        }
    std::printf("gz_consumer: %s backend, ISA %s: triangle covered %zu of 1024 pixels\n",
                gz::backendName(backend), gz::isaName(gz.isa()), covered);
    check(covered == 496 || covered == 528, "the triangle covers the lower-left half (x < y)");
    check(stats.fragments == covered, "stats: fragments = covered pixels");
    check(image.toRgba8()[4 * (31 * 32 + 0)] == 242, "8-bit value round(255 * 0.95) = 242");
    return image;
}

void facade(const char* savePath) {
    const gz::PixelFormat floats = gz::PixelFormat::Rgba32F;
    const gz::Image simd = renderTriangle(gz::Backend::Simd, &floats);
    const gz::Image scalar = renderTriangle(gz::Backend::Scalar, &floats);
    check(simd.data() == scalar.data(), "facade: Simd and Scalar images identical");
    // The default RGBA8 frame holds what an 8-bit file of the float frame holds.
    const gz::Image bytes = renderTriangle(gz::Backend::Simd);
    check(bytes.bytes() == simd.toRgba8(), "RGBA8 frame = the RGBA32F frame through toUnorm8");
    check(bytes.pixel8(0, 31)[0] == 242, "RGBA8 frame: round(255 * 0.95) = 242");

#ifdef GZ_CONSUMER_IO
    // Gz::io: the frame written as a PNG (Gz's own encoder) and as an EXR (OpenImageIO, in the
    // package's module). This program is not installed beside the module (<prefix>/lib/gz) and
    // nothing points it there: the package it was built against tells Gz::io where it is.
    unsetenv("GZ_OIIO_MODULE");
    const std::filesystem::path path =
        savePath ? savePath : std::filesystem::temp_directory_path() / "gz_consumer_triangle.png";
    std::filesystem::path exr = path;
    exr.replace_extension(".exr");
    for (const std::filesystem::path& p : {path, exr}) {
        std::filesystem::remove(p);
        (p == exr ? simd : bytes).save(p.string()); // the float image's EXR, the 8-bit one's PNG
        std::string head(4, '\0');
        std::ifstream(p, std::ios::binary).read(head.data(), 4);
        check(head == (p == exr ? std::string("\x76\x2f\x31\x01") : std::string("\x89PNG")),
              p == exr ? "Image::save wrote an OpenEXR file" : "Image::save wrote a PNG");
        std::printf("gz_consumer: saved %s (%ju bytes)\n", p.c_str(),
                    std::uintmax_t(std::filesystem::exists(p) ? std::filesystem::file_size(p) : 0));
        std::filesystem::remove(p);
    }
#else
    (void)savePath;
#endif
}

#ifdef GZ_CONSUMER_IO
// Gz::io: a two-triangle OBJ square through gz::io::loadMesh (assimp), drawn with drawMesh.
void meshImport() {
    const std::filesystem::path path =
        std::filesystem::temp_directory_path() / "gz_consumer_square.obj";
    std::ofstream(path) << "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3\nf 1 3 4\n";
    // This program is not installed next to the package's importer and nothing points it there:
    // the package it was built against tells loadMesh where it is (CMakeLists.txt passes
    // $<TARGET_FILE:Gz::import> only to check that).
    unsetenv("GZ_IMPORTER");
    check(gz::io::importerPath() == GZ_CONSUMER_IMPORTER, "loadMesh finds the package's importer");
    const gz::Mesh mesh = gz::io::loadMesh(path.string(), {0.5f, 0.25f, 1.f, 1.f});
    std::filesystem::remove(path);
    check(mesh.vertexCount() == 4 && mesh.triangleCount() == 2, "loadMesh: 4 vertices, 2 faces");
    check(!mesh.a.empty() && mesh.r[0] == 0.5f && mesh.b[0] == 1.f,
          "loadMesh: no material, so the default color");
    check(!mesh.nz.empty() && std::fabs(std::fabs(mesh.nz[0]) - 1.f) < 1e-6f,
          "loadMesh: generated normals along z");
    gz::Gz gz;
    gz.initFrameSize(16, 16);
    gz.clearColor({0, 0, 0, 1});
    gz.clear();
    gz.orthographic(-1, 1, -1, 1, -1, 1);
    gz.disable(gz::GZ_LIGHTING);
    gz.drawMesh(mesh);
    const gz::Image image = gz.toImage(); // RGBA8: red 0.5 is 128 (127.5 rounded up)
    size_t lit = 0;
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) lit += image.pixel8(x, y)[0] == 128;
    check(lit == 256, "drawMesh: the square covers the whole frame");
    std::printf("gz_consumer: loadMesh read %zu vertices, %zu triangles; %zu of 256 pixels lit\n",
                mesh.vertexCount(), mesh.triangleCount(), lit);
}
#endif

} // namespace

// gz_consumer_io [PNG]: where to write the test image (default: in the temporary directory); the
// EXR goes beside it.
int main(int argc, char** argv) {
    try {
        embedding();
        facade(argc > 1 ? argv[1] : nullptr);
#ifdef GZ_CONSUMER_IO
        meshImport();
#endif
    } catch (const std::exception& e) {
        std::fprintf(stderr, "gz_consumer: FAILED: exception: %s\n", e.what());
        return 1;
    }
    if (failures) {
        std::fprintf(stderr, "gz_consumer: %d check(s) failed\n", failures);
        return 1;
    }
    std::printf("gz_consumer: all checks passed\n");
    return 0;
}
