// image_oiio.cpp — the gz_image_oiio module: an image encoded by OpenImageIO (see image_oiio.h).
#include "io/image_oiio.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <vector>

namespace {

int report(char* error, size_t errorSize, int result, const char* why) {
    if (errorSize > 0) std::snprintf(error, errorSize, "%s", why);
    return result;
}
int report(char* error, size_t errorSize, int result, const std::string& why) {
    return report(error, errorSize, result, why.c_str());
}

// OpenImageIO's messages can span lines; Gz's errors are one line.
std::string oneLine(std::string s) {
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
    for (char& c : s)
        if (c == '\n' || c == '\r') c = ' ';
    return s;
}

int write(const char* formatPath, const char* filePath, int width, int height, const float* rgba32f,
          const unsigned char* rgba8, GzImageOiioSink sink, void* sinkContext, int* inMemory,
          char* error, size_t errorSize) {
    auto out = OIIO::ImageOutput::create(formatPath);
    if (!out) return report(error, errorSize, GZ_IMAGE_OIIO_NO_FORMAT, oneLine(OIIO::geterror()));

    const bool asFloat = rgba32f != nullptr;
    const int channels = out->supports("alpha") ? 4 : 3;
    OIIO::ImageSpec spec(width, height, channels,
                         asFloat ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
    if (channels == 4) {
        spec.alpha_channel = 3;
        // Gz colors are not premultiplied: without this, PNG output divides them by alpha.
        spec.attribute("oiio:UnassociatedAlpha", 1);
    }
    const size_t pixels = size_t(width) * height;
    std::vector<float> floats;
    std::vector<unsigned char> bytes;
    if (asFloat) {
        floats.resize(pixels * channels);
        for (size_t i = 0; i < pixels; ++i)
            for (int c = 0; c < channels; ++c) floats[i * channels + c] = rgba32f[i * 4 + c];
    } else {
        bytes.resize(pixels * channels);
        for (size_t i = 0; i < pixels; ++i)
            for (int c = 0; c < channels; ++c) bytes[i * channels + c] = rgba8[i * 4 + c];
    }

    // Encoded into memory where the format allows it (every common one does): the caller then
    // writes the bytes itself, each call checked, as some OpenImageIO writers do not report a
    // short write.
    std::vector<unsigned char> encoded;
    OIIO::Filesystem::IOVecOutput memory(encoded);
    *inMemory = out->supports("ioproxy") && out->set_ioproxy(&memory);
    const auto failed = [&](const char* what) {
        return report(error, errorSize, GZ_IMAGE_OIIO_FAILED,
                      std::string(what) + " (" + oneLine(out->geterror()) + ")");
    };
    if (!out->open(filePath, spec)) return failed("cannot write");
    const bool ok = asFloat ? out->write_image(OIIO::TypeDesc::FLOAT, floats.data())
                            : out->write_image(OIIO::TypeDesc::UINT8, bytes.data());
    if (!ok) return failed("write failed");
    if (!out->close()) return failed("write failed");
    if (*inMemory && !sink(sinkContext, encoded.data(), encoded.size()))
        return report(error, errorSize, GZ_IMAGE_OIIO_FAILED, "out of memory");
    return GZ_IMAGE_OIIO_OK;
}

} // namespace

extern "C" __attribute__((visibility("default"))) int
gz_image_oiio_write(int version, const char* formatPath, const char* filePath, int width,
                    int height, const float* rgba32f, const unsigned char* rgba8,
                    GzImageOiioSink sink, void* sinkContext, int* inMemory, char* error,
                    size_t errorSize) {
    *inMemory = 0;
    if (version != GZ_IMAGE_OIIO_VERSION)
        return report(error, errorSize, GZ_IMAGE_OIIO_VERSION_MISMATCH,
                      "the module speaks version " + std::to_string(GZ_IMAGE_OIIO_VERSION) +
                          ", the program " + std::to_string(version));
    // No exception may cross the C boundary.
    try {
        return write(formatPath, filePath, width, height, rgba32f, rgba8, sink, sinkContext,
                     inMemory, error, errorSize);
    } catch (const std::exception& e) {
        return report(error, errorSize, GZ_IMAGE_OIIO_FAILED, e.what());
    } catch (...) {
        return report(error, errorSize, GZ_IMAGE_OIIO_FAILED, "unknown exception");
    }
}

// The entry point has the type image_io.cpp calls it through.
[[maybe_unused]] static constexpr GzImageOiioWrite kEntryType = &gz_image_oiio_write;
