// image_write_test.cpp — Gz's own image encoders against OpenImageIO's (they exist so that
// gzrender starts without loading OpenImageIO).
//
// The oracle for the encoders is OpenImageIO itself, the way every format was written before:
// the same image saved through the built-in encoder (Image::save) and through the
// gz_image_oiio module (saveImage(..., ImageWriter::OpenImageIO)) must decode, with
// OpenImageIO's reader, to the same size, channels and values; where image_write.h promises
// the same bytes, the bytes must match.
#include "io/image_io.h"
#include "io/image_write.h"

#include <gz/image.h>
#include <gz/mesh.h>

#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

namespace {

namespace fs = std::filesystem;

class TempDir {
  public:
    TempDir() {
        std::string t = (fs::temp_directory_path() / "gz_image_write_XXXXXX").string();
        if (!mkdtemp(t.data())) throw std::runtime_error("mkdtemp failed");
        path_ = t;
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    fs::path operator/(const std::string& name) const { return path_ / name; }

  private:
    fs::path path_;
};

std::string readBytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

struct Decoded {
    int width = 0, height = 0, channels = 0;
    OIIO::TypeDesc format;
    std::vector<uint8_t> bytes;
};

// The file as OpenImageIO reads it: stored values, alpha as stored (no association applied).
Decoded decode(const fs::path& p) {
    Decoded d;
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(p.string(), &config);
    if (!in) {
        ADD_FAILURE() << p << ": " << OIIO::geterror();
        return d;
    }
    const OIIO::ImageSpec& s = in->spec();
    d.width = s.width, d.height = s.height, d.channels = s.nchannels, d.format = s.format;
    d.bytes.resize(size_t(s.width) * s.height * s.nchannels);
    EXPECT_TRUE(in->read_image(0, 0, 0, s.nchannels, OIIO::TypeDesc::UINT8, d.bytes.data()));
    in->close();
    return d;
}

// Images whose 8-bit values cover 0..255 in every channel, alpha included (so premultiplying
// or dividing by alpha anywhere shows), in sizes with and without row padding.
std::vector<gz::Image> images() {
    std::vector<gz::Image> all;
    std::mt19937 rng(14);
    std::uniform_real_distribution<float> u(-0.2f, 1.2f); // clamped on both sides too
    for (const auto& [w, h] : {std::pair{1, 1}, {7, 5}, {1, 9}, {13, 1}, {320, 240}}) {
        gz::Image img(w, h);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                for (int c = 0; c < 4; ++c) img.pixel(x, y)[c] = u(rng);
        all.push_back(img);
    }
    // Smooth ramps (what renders look like: filters and run lengths other than noise's).
    gz::Image ramp(256, 8);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 256; ++x) {
            float* p = ramp.pixel(x, y);
            p[0] = x / 255.f, p[1] = 1.f - x / 255.f, p[2] = y / 7.f, p[3] = (x % 16) / 15.f;
        }
    all.push_back(ramp);
    return all;
}

std::string formatOf(const std::string& ext) { return gz::io::builtinFormat(ext)->name; }

// What image_write.h promises each built-in format stores, beside OpenImageIO's file.
int expectedChannels(const std::string& format) {
    return format == "jpeg" || format == "ppm" ? 3 : 4;
}

// Byte offsets where the built-in file may differ from OpenImageIO's (image_write.h): BMP's
// image size field, TGA's software version in the extension area (495 bytes before the
// 26-byte footer, the version at 467).
std::vector<size_t> allowedDifferences(const std::string& format, size_t size) {
    if (format == "bmp") return {34, 35, 36, 37};
    if (format == "tga") return {size - 26 - 495 + 467, size - 26 - 495 + 468};
    return {};
}

TEST(ImageWriters, BuiltinFormatsMatchOpenImageIO) {
    TempDir dir;
    const std::vector<gz::Image> all = images();
    ASSERT_FALSE(gz::io::builtinExtensions().empty());
    for (const std::string& ext : gz::io::builtinExtensions()) {
        const std::string format = formatOf(ext);
        for (size_t i = 0; i < all.size(); ++i) {
            const gz::Image& img = all[i];
            SCOPED_TRACE(ext + ", image " + std::to_string(i) + " (" + std::to_string(img.width()) +
                         "x" + std::to_string(img.height()) + ")");
            const fs::path ours = dir / ("ours" + ext), theirs = dir / ("oiio" + ext);
            ASSERT_NO_THROW(gz::io::saveImage(img, ours.string(), gz::io::ImageWriter::Auto));
            ASSERT_NO_THROW(
                gz::io::saveImage(img, theirs.string(), gz::io::ImageWriter::OpenImageIO));

            const Decoded a = decode(ours), b = decode(theirs);
            EXPECT_EQ(a.width, img.width());
            EXPECT_EQ(a.height, img.height());
            EXPECT_EQ(a.channels, expectedChannels(format));
            EXPECT_EQ(a.format, OIIO::TypeDesc::UINT8);
            EXPECT_EQ(a.width, b.width);
            EXPECT_EQ(a.height, b.height);
            EXPECT_EQ(a.channels, b.channels);
            EXPECT_EQ(a.format, b.format);
            // JPEG is lossy, so its decoded pixels are compared as the bytes below.
            if (format != "jpeg") {
                EXPECT_TRUE(a.bytes == b.bytes) << "decoded pixels differ";
            }

            // And the bytes themselves, but for the fields image_write.h names.
            std::string x = readBytes(ours), y = readBytes(theirs);
            ASSERT_EQ(x.size(), y.size());
            // OpenImageIO puts the pixel count in BMP's image size: its file is the reference.
            if (format == "bmp") {
                EXPECT_NE(x.substr(34, 4), y.substr(34, 4));
            }
            for (const size_t at : allowedDifferences(format, x.size())) x[at] = y[at] = 0;
            size_t differ = 0;
            for (size_t k = 0; k < x.size(); ++k) differ += x[k] != y[k];
            EXPECT_EQ(differ, 0u) << "bytes differ from OpenImageIO's file";
        }
    }
    // The references came through the module.
    EXPECT_NE(readBytes("/proc/self/maps").find("gz_image_oiio"), std::string::npos);
}

TEST(ImageWriters, LosslessBuiltinFormatsHoldTheEightBitImage) {
    // Independent of OpenImageIO's writer: the decoded values are toRgba8()'s (its first 3
    // channels where the format has no alpha), row 0 at the top.
    TempDir dir;
    const gz::Image img = images()[1]; // 7x5
    const std::vector<uint8_t> rgba = img.toRgba8();
    for (const std::string& ext : gz::io::builtinExtensions()) {
        if (formatOf(ext) == "jpeg") continue;
        SCOPED_TRACE(ext);
        const fs::path p = dir / ("img" + ext);
        img.save(p.string());
        const Decoded d = decode(p);
        ASSERT_EQ(d.width, 7);
        ASSERT_EQ(d.height, 5);
        ASSERT_EQ(d.channels, expectedChannels(formatOf(ext)));
        for (size_t px = 0; px < 35; ++px)
            for (int c = 0; c < d.channels; ++c)
                ASSERT_EQ(int(d.bytes[px * d.channels + c]), int(rgba[px * 4 + c]))
                    << "pixel " << px << " channel " << c;
    }
}

TEST(ImageWriters, BmpAndTgaHeadersSayWhatTheyHold) {
    // The two fields where the built-in files differ from OpenImageIO's: BMP's image size is
    // the size of the pixel array (7 x 5 x 4 bytes); TGA names no software version.
    TempDir dir;
    const gz::Image img = images()[1];
    img.save((dir / "img.bmp").string());
    img.save((dir / "img.tga").string());
    const std::string bmp = readBytes(dir / "img.bmp"), tga = readBytes(dir / "img.tga");
    ASSERT_EQ(bmp.size(), 54u + 140u);
    EXPECT_EQ(uint8_t(bmp[34]) | uint8_t(bmp[35]) << 8 | uint8_t(bmp[36]) << 16 |
                  uint8_t(bmp[37]) << 24,
              140);
    ASSERT_EQ(tga.size(), 18u + 140u + 495u + 26u);
    EXPECT_EQ(tga[18 + 140 + 467], 0);
    EXPECT_EQ(tga[18 + 140 + 468], 0);
    EXPECT_EQ(tga[18 + 140 + 494], 3); // attributes type: unassociated alpha
}

TEST(ImageWriters, EncoderErrorsNameTheFileAndLeaveIt) {
    // Sizes past what each format (or its library) takes: a gz::Error naming the file and the
    // library's reason, the older file untouched, no temporary left.
    TempDir dir;
    struct Case {
        const char* name;
        int width;
        const char* says;
    };
    for (const Case& c : {Case{"wide.jpg", 65501, "libjpeg: Maximum supported image dimension"},
                          Case{"wide.png", 1000001, "Image width exceeds user limit"},
                          Case{"wide.tga", 65536, "too large for a TGA file"}}) {
        SCOPED_TRACE(c.name);
        const fs::path p = dir / c.name;
        std::ofstream(p) << "an older file\n";
        std::string error;
        try {
            gz::Image(c.width, 1).save(p.string());
        } catch (const gz::Error& e) {
            error = e.what();
        }
        EXPECT_EQ(error.rfind(p.string() + ": ", 0), 0u) << error;
        EXPECT_NE(error.find(c.says), std::string::npos) << error;
        EXPECT_EQ(readBytes(p), "an older file\n");
        EXPECT_EQ(std::distance(fs::directory_iterator(p.parent_path()), {}), 1);
        fs::remove(p);
    }
}

// An RGBA8 image is saved from its bytes: every 8-bit format, built in or through the module,
// gets the very file its RGBA32F twin (whose toRgba8() are those bytes) gets, and the lossless
// ones decode to the bytes. (TIFF files hold the time they were written, so two TIFFs are
// compared by their decoded pixels.)
TEST(ImageWriters, AnRgba8ImageSavesTheFileOfItsFloatTwin) {
    TempDir dir;
    std::vector<std::string> exts = gz::io::builtinExtensions();
    exts.push_back(".tif"); // through the module's 8-bit path
    const std::vector<gz::Image> all = images();
    for (size_t i = 0; i < all.size(); ++i) {
        const gz::Image& floats = all[i];
        const gz::Image bytes = floats.toFormat(gz::PixelFormat::Rgba8);
        ASSERT_EQ(bytes.bytes(), floats.toRgba8());
        for (const std::string& ext : exts) {
            SCOPED_TRACE(ext + ", image " + std::to_string(i));
            for (const auto writer :
                 {gz::io::ImageWriter::Auto, gz::io::ImageWriter::OpenImageIO}) {
                const fs::path a = dir / ("float" + ext), b = dir / ("bytes" + ext);
                ASSERT_NO_THROW(gz::io::saveImage(floats, a.string(), writer));
                ASSERT_NO_THROW(gz::io::saveImage(bytes, b.string(), writer));
                if (ext == ".tif") {
                    EXPECT_TRUE(decode(a).bytes == decode(b).bytes) << "the pixels differ";
                } else {
                    EXPECT_TRUE(readBytes(a) == readBytes(b)) << "the files differ";
                }
            }
            const fs::path p = dir / ("bytes" + ext);
            const Decoded d = decode(p);
            if (ext == ".png" || ext == ".tif") { // lossless, with alpha
                EXPECT_TRUE(d.bytes == bytes.bytes()) << "decoded pixels differ";
            }
        }
    }
}

// Float files from an RGBA8 image hold v / 255 (its toFormat(RGBA32F)), exactly.
TEST(ImageWriters, AnRgba8ImagesFloatFileHoldsItsBytesOver255) {
    TempDir dir;
    gz::Image img(64, 2, gz::PixelFormat::Rgba8); // every byte value, row 1 reversed
    for (int v = 0; v < 256; ++v) {
        img.pixel8(v / 4, 0)[v % 4] = uint8_t(v);
        img.pixel8(v / 4, 1)[v % 4] = uint8_t(255 - v);
    }
    const fs::path p = dir / "img.exr";
    ASSERT_NO_THROW(img.save(p.string()));
    auto in = OIIO::ImageInput::open(p.string());
    ASSERT_TRUE(in) << OIIO::geterror();
    const OIIO::ImageSpec& s = in->spec();
    ASSERT_EQ(s.width, 64);
    ASSERT_EQ(s.height, 2);
    ASSERT_EQ(s.nchannels, 4);
    EXPECT_EQ(s.format, OIIO::TypeDesc::FLOAT);
    std::vector<float> floats(64 * 2 * 4);
    ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, floats.data()));
    for (size_t k = 0; k < floats.size(); ++k)
        ASSERT_EQ(floats[k], float(img.bytes()[k]) / 255.f) << "value " << k;
}

TEST(ImageWriters, OnlyTheCommonEightBitFormatsAreBuiltIn) {
    for (const char* ext :
         {".tif", ".tiff", ".exr", ".hdr", ".pgm", ".pnm", ".gif", ".webp", ".dib", ""})
        EXPECT_EQ(gz::io::builtinFormat(ext), nullptr) << ext;
}

} // namespace
