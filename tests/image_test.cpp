// 8-bit conversion as saved files store it, and the two pixel formats of an Image.
#include <gz/image.h>
#include <gz/mesh.h> // gz::Error

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <string>

namespace {

TEST(Image, Unorm8ClampsAndRoundsToNearest) {
    EXPECT_EQ(gz::toUnorm8(-1.f), 0);
    EXPECT_EQ(gz::toUnorm8(0.f), 0);
    EXPECT_EQ(gz::toUnorm8(1.f), 255);
    EXPECT_EQ(gz::toUnorm8(7.5f), 255);
    EXPECT_EQ(gz::toUnorm8(std::numeric_limits<float>::infinity()), 255);
    EXPECT_EQ(gz::toUnorm8(std::numeric_limits<float>::quiet_NaN()), 0);
    // 0.5 * 255 = 127.5 rounds up; values just either side of a step boundary go to the nearer.
    EXPECT_EQ(gz::toUnorm8(0.5f), 128);
    EXPECT_EQ(gz::toUnorm8(100.49f / 255.f), 100);
    EXPECT_EQ(gz::toUnorm8(100.51f / 255.f), 101);
    for (int v = 0; v < 256; ++v) EXPECT_EQ(gz::toUnorm8(float(v) / 255.f), v);
}

TEST(Image, Rgba8KeepsLayoutRowZeroFirst) {
    gz::Image img(3, 2);
    img.pixel(2, 1)[0] = 1.f;  // bottom-right red
    img.pixel(0, 0)[3] = 0.5f; // top-left alpha
    const auto bytes = img.toRgba8();
    ASSERT_EQ(bytes.size(), 3u * 2 * 4);
    EXPECT_EQ(bytes[(1 * 3 + 2) * 4 + 0], 255);
    EXPECT_EQ(bytes[3], 128);
    EXPECT_EQ(bytes[4], 0);
}

} // namespace

// --- Pixel formats ------------------------------------------------------------------------------

namespace formats {

using gz::Image;
using gz::PixelFormat;

// Values across the 8-bit range and past it on both sides, NaN and step boundaries included.
Image floatRamp(int w, int h) {
    Image img(w, h);
    const float special[] = {
        -1.f,          -0.f, 0.f, 0.5f / 255.f, 1.f, 7.5f, std::numeric_limits<float>::quiet_NaN(),
        127.5f / 255.f};
    int k = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 4; ++c, ++k)
                img.pixel(x, y)[c] = k % 11 == 0 ? special[(k / 11) % 8] : float(k % 300) / 280.f;
    return img;
}

std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const gz::Error& e) {
        return e.what();
    }
    return "";
}

TEST(ImageFormats, NamesAreTheScriptsWords) {
    EXPECT_STREQ(gz::pixelFormatName(PixelFormat::Rgba8), "RGBA8");
    EXPECT_STREQ(gz::pixelFormatName(PixelFormat::Rgba32F), "RGBA32F");
    EXPECT_STREQ(gz::pixelFormatName(PixelFormat(7)), "unknown");
}

TEST(ImageFormats, AnImageWithoutAFormatIsFloat) {
    EXPECT_EQ(Image().format(), PixelFormat::Rgba32F); // as before formats existed
    EXPECT_EQ(Image().width(), 0);
    const Image img(3, 2);
    EXPECT_EQ(img.format(), PixelFormat::Rgba32F);
    EXPECT_EQ(img.data(), std::vector<float>(24, 0.f));
    const Image bytes(3, 2, PixelFormat::Rgba8);
    EXPECT_EQ(bytes.format(), PixelFormat::Rgba8);
    EXPECT_EQ(bytes.width(), 3);
    EXPECT_EQ(bytes.height(), 2);
    EXPECT_EQ(bytes.bytes(), std::vector<uint8_t>(24, 0));
    EXPECT_NE(errorOf([] { Image(2, 2, PixelFormat(7)); }).find("unknown pixel format 7"),
              std::string::npos);
}

TEST(ImageFormats, EightBitPixelsAreRowMajorRowZeroFirstFourBytesEach) {
    Image img(3, 2, PixelFormat::Rgba8);
    img.pixel8(2, 1)[0] = 200; // bottom-right red
    img.pixel8(0, 0)[3] = 7;   // top-left alpha
    img.pixel8(1, 0)[2] = 9;
    const std::vector<uint8_t>& b = img.bytes();
    ASSERT_EQ(b.size(), 24u);
    EXPECT_EQ(b[(1 * 3 + 2) * 4 + 0], 200);
    EXPECT_EQ(b[3], 7);
    EXPECT_EQ(b[(0 * 3 + 1) * 4 + 2], 9);
    EXPECT_EQ(std::count(b.begin(), b.end(), 0), 21);
    const Image& constant = img;
    EXPECT_EQ(constant.pixel8(2, 1), b.data() + 20);
    EXPECT_EQ(constant.pixel8(1, 0), b.data() + 4);
    EXPECT_EQ(constant.pixel8(0, 1), b.data() + 12);
    EXPECT_EQ(img.toRgba8(), b); // an 8-bit image's own bytes
}

// The accessors of one format throw on the other, naming the call and what to use instead.
TEST(ImageFormats, AccessorsOfTheOtherFormatThrow) {
    Image bytes(2, 2, PixelFormat::Rgba8), floats(2, 2);
    const Image &cb = bytes, &cf = floats;
    const auto expectError = [](const std::function<void()>& f, const std::string& call,
                                const std::string& format, const std::string& hint) {
        const std::string e = errorOf(f);
        EXPECT_EQ(e.rfind("Image::" + call + " on an " + format + " image (" + hint, 0), 0u) << e;
    };
    expectError([&] { bytes.pixel(0, 0); }, "pixel()", "RGBA8", "pixel8(), bytes()");
    expectError([&] { cb.pixel(1, 1); }, "pixel()", "RGBA8", "pixel8(), bytes()");
    expectError([&] { cb.data(); }, "data()", "RGBA8", "pixel8(), bytes()");
    expectError([&] { floats.pixel8(0, 0); }, "pixel8()", "RGBA32F", "pixel(), data()");
    expectError([&] { cf.pixel8(0, 0); }, "pixel8()", "RGBA32F", "pixel(), data()");
    expectError([&] { cf.bytes(); }, "bytes()", "RGBA32F", "pixel(), data()");
    EXPECT_NO_THROW(cf.pixel(1, 1));
    EXPECT_NO_THROW(cb.pixel8(1, 1));
}

// Float -> 8-bit is toUnorm8 of every value (toRgba8()'s bytes, computed here by the scalar
// function itself); 8-bit -> float is v / 255 in float, which converts back to v.
TEST(ImageFormats, ConversionsAreToUnorm8AndOver255) {
    const Image f = floatRamp(7, 5);
    const Image b = f.toFormat(PixelFormat::Rgba8);
    ASSERT_EQ(b.format(), PixelFormat::Rgba8);
    ASSERT_EQ(b.width(), 7);
    ASSERT_EQ(b.height(), 5);
    for (int y = 0; y < 5; ++y)
        for (int x = 0; x < 7; ++x)
            for (int c = 0; c < 4; ++c)
                ASSERT_EQ(b.pixel8(x, y)[c], gz::toUnorm8(f.pixel(x, y)[c]))
                    << x << "," << y << "," << c;
    EXPECT_EQ(b.bytes(), f.toRgba8());

    Image all(64, 1, PixelFormat::Rgba8); // every byte value once
    for (int v = 0; v < 256; ++v) all.pixel8(v / 4, 0)[v % 4] = uint8_t(v);
    const Image back = all.toFormat(PixelFormat::Rgba32F);
    ASSERT_EQ(back.format(), PixelFormat::Rgba32F);
    for (int v = 0; v < 256; ++v) {
        const float expected = float(v) / 255.f;
        EXPECT_EQ(back.pixel(v / 4, 0)[v % 4], expected) << v;
        EXPECT_EQ(all.value(v / 4, 0, v % 4), expected) << v;
    }
    EXPECT_EQ(back.toFormat(PixelFormat::Rgba8).bytes(), all.bytes()); // the round trip
    EXPECT_EQ(back.pixel(0, 0)[0], 0.f);
    EXPECT_EQ(back.pixel(63, 0)[3], 1.f);

    // The same format: a copy, bit for bit (NaN and -0 included).
    const Image copy = f.toFormat(PixelFormat::Rgba32F);
    EXPECT_EQ(std::memcmp(copy.data().data(), f.data().data(), f.data().size() * 4), 0);
    EXPECT_EQ(b.toFormat(PixelFormat::Rgba8).bytes(), b.bytes());
    EXPECT_NE(errorOf([&] { f.toFormat(PixelFormat(9)); }).find("unknown pixel format 9"),
              std::string::npos);
}

TEST(ImageFormats, ValueReadsEitherFormat) {
    const Image f = floatRamp(3, 2);
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 3; ++x)
            for (int c = 0; c < 4; ++c) {
                const float v = f.pixel(x, y)[c];
                const float got = f.value(x, y, c);
                EXPECT_TRUE(std::memcmp(&got, &v, 4) == 0) << x << "," << y << "," << c;
            }
    Image b(3, 2, PixelFormat::Rgba8);
    b.pixel8(2, 1)[1] = 51;
    EXPECT_EQ(b.value(2, 1, 1), 51.f / 255.f);
    EXPECT_EQ(b.value(2, 1, 0), 0.f);
}

} // namespace formats
