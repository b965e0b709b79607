// image_io.cpp — Image::save through OpenImageIO (part of Gz::io).
#include <gz/image.h>
#include <gz/mesh.h>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <system_error>
#include <unistd.h>

namespace gz {
namespace {

std::string lowerExtension(const std::filesystem::path& p) {
    std::string ext = p.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    return ext;
}

bool isFloatFormat(const std::string& ext) { return ext == ".exr" || ext == ".hdr"; }

} // namespace

void Image::save(const std::string& path) const {
    namespace fs = std::filesystem;
    const fs::path target(path);
    if (width() <= 0 || height() <= 0) throw Error(path + ": cannot save an empty image");
    auto out = OIIO::ImageOutput::create(path);
    if (!out) throw Error(path + ": no image format for this extension (" + OIIO::geterror() + ")");

    // Float formats keep the unclamped values; the others store toRgba8() (linear).
    const bool asFloat = isFloatFormat(lowerExtension(target));
    const int channels = out->supports("alpha") ? 4 : 3;
    OIIO::ImageSpec spec(width(), height(), channels,
                         asFloat ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
    if (channels == 4) spec.alpha_channel = 3;

    const size_t pixels = size_t(width()) * height();
    std::vector<float> floats;
    std::vector<uint8_t> bytes;
    if (asFloat) {
        floats.resize(pixels * channels);
        for (size_t i = 0; i < pixels; ++i)
            for (int c = 0; c < channels; ++c) floats[i * channels + c] = data()[i * 4 + c];
    } else {
        const std::vector<uint8_t> rgba = toRgba8();
        bytes.resize(pixels * channels);
        for (size_t i = 0; i < pixels; ++i)
            for (int c = 0; c < channels; ++c) bytes[i * channels + c] = rgba[i * 4 + c];
    }

    // Write beside the target under a temporary name with the same extension, then rename: a
    // failure never leaves a half-written or clobbered file at `path`.
    fs::path tmp = target;
    tmp.replace_filename("." + target.filename().string() + ".tmp" + std::to_string(getpid()) +
                         target.extension().string());
    auto fail = [&](const std::string& why) {
        std::error_code ec;
        fs::remove(tmp, ec);
        throw Error(path + ": " + why);
    };
    if (!out->open(tmp.string(), spec)) fail("cannot write (" + out->geterror() + ")");
    const bool ok = asFloat ? out->write_image(OIIO::TypeDesc::FLOAT, floats.data())
                            : out->write_image(OIIO::TypeDesc::UINT8, bytes.data());
    if (!ok) fail("write failed (" + out->geterror() + ")");
    if (!out->close()) fail("write failed (" + out->geterror() + ")");
    std::error_code ec;
    fs::rename(tmp, target, ec);
    if (ec) fail("cannot rename the written file into place (" + ec.message() + ")");
}

} // namespace gz
