// gz/image.h — a resolved frame: RGBA pixels in one of two formats, row 0 at the top.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace gz {

// How an image, and a frame (Gz::initFrameSize), stores its colors, as OpenGL's internal formats
// GL_RGBA8 and GL_RGBA32F do.
enum class PixelFormat : uint8_t {
    // 8 bits a channel, the way 8-bit files store colors: each linear value clamped to [0, 1]
    // and rounded to the nearest of 0..255 (toUnorm8 below; no sRGB curve, as OpenGL stores
    // GL_RGBA8). A frame's default.
    Rgba8,
    // 32-bit floats, unclamped (what EXR and HDR files keep).
    Rgba32F,
};

// "RGBA8" or "RGBA32F" (the scene script's words); "unknown" for a value outside the enum.
const char* pixelFormatName(PixelFormat format);

// A W x H image of RGBA pixels in one PixelFormat, row-major, row 0 = the top row (as saved),
// 4 values per pixel in the order R G B A:
// - Rgba32F: floats, reached through pixel(x, y) and data();
// - Rgba8: bytes, reached through pixel8(x, y) and bytes().
// The accessors of one format throw gz::Error on an image of the other (so code written for the
// float images of earlier versions fails loudly, not with garbage, on an 8-bit one); value(),
// toRgba8(), toFormat() and save() take either. Gz::toImage() returns the frame's format, RGBA8
// unless initFrameSize asked for RGBA32F.
class Image {
  public:
    Image() = default; // 0 x 0, Rgba32F
    // Every value 0. Without a format: Rgba32F (the only format of earlier versions).
    Image(int width, int height) : Image(width, height, PixelFormat::Rgba32F) {}
    Image(int width, int height, PixelFormat format);

    int width() const { return w_; }
    int height() const { return h_; }
    PixelFormat format() const { return format_; }

    // Rgba32F only (else gz::Error): the 4 floats of pixel (x, y), and all of them.
    const float* pixel(int x, int y) const {
        require(PixelFormat::Rgba32F, "pixel()");
        return &rgba_[at(x, y)];
    }
    float* pixel(int x, int y) {
        require(PixelFormat::Rgba32F, "pixel()");
        return &rgba_[at(x, y)];
    }
    const std::vector<float>& data() const {
        require(PixelFormat::Rgba32F, "data()");
        return rgba_;
    }

    // Rgba8 only (else gz::Error): the 4 bytes of pixel (x, y), and all of them.
    const uint8_t* pixel8(int x, int y) const {
        require(PixelFormat::Rgba8, "pixel8()");
        return &rgba8_[at(x, y)];
    }
    uint8_t* pixel8(int x, int y) {
        require(PixelFormat::Rgba8, "pixel8()");
        return &rgba8_[at(x, y)];
    }
    const std::vector<uint8_t>& bytes() const {
        require(PixelFormat::Rgba8, "bytes()");
        return rgba8_;
    }

    // Channel c (0..3: R G B A) of pixel (x, y) as a float, in either format: the float itself,
    // or byte / 255 (as toFormat(PixelFormat::Rgba32F) gives it).
    float value(int x, int y, int c) const {
        const size_t i = at(x, y) + size_t(c);
        return format_ == PixelFormat::Rgba32F ? rgba_[i] : float(rgba8_[i]) / 255.f;
    }

    // The image as 8-bit RGBA, the way it is stored in 8-bit files: each value clamped to [0, 1]
    // and rounded to the nearest of 0..255 (toUnorm8: linear, no sRGB curve, as OpenGL writes
    // it). An Rgba8 image returns its bytes.
    std::vector<uint8_t> toRgba8() const;

    // The image in `format`: Rgba32F -> Rgba8 by toUnorm8 per value (the bytes of toRgba8());
    // Rgba8 -> Rgba32F by v / 255 in float, the float nearest to v/255, so that converting back
    // gives the same bytes; the same format: a copy.
    Image toFormat(PixelFormat format) const;

    // Writes the image, format by extension (png, bmp, tga, jpg, ppm, tif, exr, ...: every
    // format OpenImageIO writes). 8-bit formats get toRgba8() (an Rgba8 image's own bytes);
    // EXR and HDR keep the unclamped floats of an Rgba32F image, and get v / 255 (as
    // toFormat(PixelFormat::Rgba32F)) from an Rgba8 one. The file is written to a temporary
    // beside `path` and renamed over it, so a failed save never leaves a half-written or
    // clobbered file. Throws gz::Error naming the path on failure. Defined in the Gz::io
    // library.
    // PNG, BMP, TGA, JPEG and PPM are encoded by Gz itself (as OpenImageIO 2.4 encodes them);
    // the other formats by OpenImageIO, in the gz_image_oiio module that the first such save
    // loads: $GZ_OIIO_MODULE, else gz_image_oiio.so in the running program's folder, else
    // ../<libdir>/gz/ from there (as `cmake --install` lays it out beside bin/), else, in a
    // program built against the installed package (find_package(Gz)), the package's own module
    // wherever its prefix is, else where Gz was configured to be installed. Without the module
    // those saves fail with a gz::Error that names the file, the format and where the module
    // was looked for.
    void save(const std::string& path) const;

  private:
    [[noreturn]] void wrongFormat(const char* accessor) const;
    void require(PixelFormat f, const char* accessor) const {
        if (format_ != f) wrongFormat(accessor);
    }
    size_t at(int x, int y) const { return (size_t(y) * w_ + x) * 4; } // pixel (x, y)'s first value

    int w_ = 0, h_ = 0;
    PixelFormat format_ = PixelFormat::Rgba32F;
    std::vector<float> rgba_;    // Rgba32F
    std::vector<uint8_t> rgba8_; // Rgba8
};

// One 8-bit value from a linear float, as toRgba8() stores it.
inline uint8_t toUnorm8(float v) {
    if (!(v > 0.f)) return 0; // also NaN
    if (v >= 1.f) return 255;
    return uint8_t(v * 255.f + 0.5f);
}

} // namespace gz
