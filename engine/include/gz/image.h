// gz/image.h — a resolved frame: linear RGBA floats, row 0 at the top.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace gz {

// A W x H image of unclamped linear RGBA floats, row-major, row 0 = the top row (as saved).
class Image {
  public:
    Image() = default;
    Image(int width, int height) : w_(width), h_(height), rgba_(size_t(width) * height * 4, 0.f) {}

    int width() const { return w_; }
    int height() const { return h_; }
    const float* pixel(int x, int y) const { return &rgba_[(size_t(y) * w_ + x) * 4]; }
    float* pixel(int x, int y) { return &rgba_[(size_t(y) * w_ + x) * 4]; }
    const std::vector<float>& data() const { return rgba_; }

    // The image as 8-bit RGBA, the way it is stored in 8-bit files: each value clamped to [0, 1]
    // and rounded to the nearest of 0..255 (linear, no sRGB curve, as OpenGL writes it).
    std::vector<uint8_t> toRgba8() const;

    // Writes the image, format by extension (png, bmp, tga, jpg, ppm, tif, exr, ...: every
    // format OpenImageIO writes). 8-bit formats get toRgba8(); EXR and HDR keep the unclamped
    // floats. The file is written to a temporary beside `path` and renamed over it, so a failed
    // save never leaves a half-written or clobbered file. Throws gz::Error naming the path on
    // failure. Defined in the Gz::io library.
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
    int w_ = 0, h_ = 0;
    std::vector<float> rgba_;
};

// One 8-bit value from a linear float, as toRgba8() stores it.
inline uint8_t toUnorm8(float v) {
    if (!(v > 0.f)) return 0; // also NaN
    if (v >= 1.f) return 255;
    return uint8_t(v * 255.f + 0.5f);
}

} // namespace gz
