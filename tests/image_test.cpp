// 8-bit conversion as saved files store it.
#include <gz/image.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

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
