// readme_images_test.cpp — the README's images (data/images/*.png) are what the renderer makes
// now: data/seed.scene rendered by the engine at every ISA level this CPU runs, its saves
// compared with the committed PNGs decoded by OpenImageIO.
//
// The images are made at the avx2 level (`gzrender --isa avx2`, the command in the test below):
// there they must match exactly. The other levels may change the last bits of a value (the
// baseline has no FMA, avx512 starts its lighting from 14-bit estimates), which can move an
// 8-bit value by one: there every channel must be within one step, on at most 0.1% of the
// pixels (measured: the baseline differs on 2 and 1 pixels of the perspective images, avx512
// on none).
#include "io/tris.h"
#include "script/script.h"

#include <gz/gz.h>
#include <gz/mesh.h>

#include <OpenImageIO/imageio.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace {

struct Png {
    int width = 0, height = 0, channels = 0;
    std::vector<uint8_t> rgba;
};

Png readPng(const std::string& path) {
    Png png;
    auto in = OIIO::ImageInput::open(path);
    if (!in) return png;
    const OIIO::ImageSpec& spec = in->spec();
    png.width = spec.width, png.height = spec.height, png.channels = spec.nchannels;
    png.rgba.resize(size_t(png.width) * png.height * size_t(png.channels));
    if (!in->read_image(0, 0, 0, png.channels, OIIO::TypeDesc::UINT8, png.rgba.data()))
        png.rgba.clear();
    return png;
}

// The seed scene's saves (by file name, .bmp renamed .png as the README's command does), at
// one ISA level.
std::vector<std::pair<std::string, gz::Image>> renderSeedScene(gz::Isa isa) {
    std::vector<std::pair<std::string, gz::Image>> saves;
    gz::script::Host host;
    host.loadMesh = [](const std::string& path, const glm::vec4&) { return gz::loadTris(path); };
    host.save = [&](const gz::Image& image, const std::string& path) {
        std::string name = std::filesystem::path(path).filename().string();
        name.replace(name.size() - 4, 4, ".png");
        saves.emplace_back(name, image);
    };
    gz::Options o;
    o.isa = isa;
    gz::Gz gz(o);
    gz::script::run(gz::script::load(GZ_DATA_DIR "/seed.scene"), gz, {}, host);
    return saves;
}

TEST(ReadmeImages, AreWhatTheRendererMakesNow) {
    const char* remake = "sed 's/\\.bmp/.png/' data/seed.scene > data/x.scene && "
                         "build/bin/gzrender data/x.scene --isa avx2 --out-dir data/images && "
                         "rm data/x.scene";
    int levels = 0;
    for (const gz::Isa isa : {gz::Isa::Avx2, gz::Isa::Avx512, gz::Isa::Baseline}) {
        if (!gz::isaSupported(isa)) continue;
        ++levels;
        const auto saves = renderSeedScene(isa);
        ASSERT_EQ(saves.size(), 4u);
        for (const auto& [name, image] : saves) {
            SCOPED_TRACE(std::string(gz::isaName(isa)) + " " + name);
            const Png png = readPng(GZ_DATA_DIR "/images/" + name);
            ASSERT_EQ(png.width, image.width());
            ASSERT_EQ(png.height, image.height());
            ASSERT_EQ(png.channels, 4);
            ASSERT_EQ(png.rgba.size(), size_t(image.width()) * image.height() * 4);
            const std::vector<uint8_t> now = image.toRgba8();
            size_t differ = 0;
            int worst = 0;
            for (size_t p = 0; p < now.size() / 4; ++p) {
                int d = 0;
                for (int c = 0; c < 4; ++c)
                    d = std::max(d, std::abs(int(now[4 * p + c]) - int(png.rgba[4 * p + c])));
                differ += d > 0;
                worst = std::max(worst, d);
            }
            std::printf("%-8s %-20s %zu pixels differ, by at most %d\n", gz::isaName(isa),
                        name.c_str(), differ, worst);
            if (isa == gz::Isa::Avx2) {
                EXPECT_EQ(differ, 0u)
                    << "the README images are out of date; remake them: " << remake;
            } else {
                EXPECT_LE(worst, 1);
                EXPECT_LE(double(differ), 0.001 * double(now.size() / 4));
            }
        }
    }
    EXPECT_GT(levels, 0);
}

} // namespace
