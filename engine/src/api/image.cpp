#include <gz/image.h>
#include <gz/mesh.h> // gz::Error

#include <string>

namespace gz {

const char* pixelFormatName(PixelFormat format) {
    switch (format) {
    case PixelFormat::Rgba8:
        return "RGBA8";
    case PixelFormat::Rgba32F:
        return "RGBA32F";
    }
    return "unknown";
}

Image::Image(int width, int height, PixelFormat format) : w_(width), h_(height), format_(format) {
    const size_t values = size_t(width) * size_t(height) * 4;
    switch (format) {
    case PixelFormat::Rgba8:
        rgba8_.assign(values, 0);
        return;
    case PixelFormat::Rgba32F:
        rgba_.assign(values, 0.f);
        return;
    }
    throw Error("Image: unknown pixel format " + std::to_string(unsigned(format)));
}

void Image::wrongFormat(const char* accessor) const {
    const bool bytes = format_ == PixelFormat::Rgba8;
    throw Error(std::string("Image::") + accessor + " on an " + pixelFormatName(format_) +
                " image (" + (bytes ? "pixel8(), bytes()" : "pixel(), data()") +
                " reach its values; value(), toRgba8() or toFormat() take either format)");
}

std::vector<uint8_t> Image::toRgba8() const {
    if (format_ == PixelFormat::Rgba8) return rgba8_;
    std::vector<uint8_t> out(rgba_.size());
    for (size_t i = 0; i < rgba_.size(); ++i) out[i] = toUnorm8(rgba_[i]);
    return out;
}

Image Image::toFormat(PixelFormat format) const {
    if (format == format_) return *this;
    Image out(w_, h_, format); // throws on an unknown format
    if (format == PixelFormat::Rgba8) {
        out.rgba8_ = toRgba8();
    } else {
        for (size_t i = 0; i < rgba8_.size(); ++i) out.rgba_[i] = float(rgba8_[i]) / 255.f;
    }
    return out;
}

} // namespace gz
