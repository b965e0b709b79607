// image_io.cpp — Image::save through OpenImageIO (part of Gz::io).
#include <gz/image.h>
#include <gz/mesh.h>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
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

// Writes `bytes` to `path` and syncs it; any failure (a full disk, a file-size limit) calls
// fail(why), which throws.
template <class Fail>
void writeWhole(const std::filesystem::path& path, const std::vector<unsigned char>& bytes,
                Fail&& fail) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) fail(std::string("cannot write (") + std::strerror(errno) + ")");
    size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            const std::string why = n < 0 ? std::strerror(errno) : "no progress";
            ::close(fd);
            fail("write failed (" + why + ")");
        }
        done += size_t(n);
    }
    if (::fsync(fd) != 0 || ::close(fd) != 0)
        fail(std::string("write failed (") + std::strerror(errno) + ")");
}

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
    if (channels == 4) {
        spec.alpha_channel = 3;
        // Gz colors are not premultiplied: without this, PNG output divides them by alpha.
        spec.attribute("oiio:UnassociatedAlpha", 1);
    }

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

    // Encode into memory where the format allows it (every common one does), then write the
    // bytes ourselves, each call checked: some OpenImageIO writers do not report a short write.
    // The file goes beside the target under a temporary name and is renamed over it, so a
    // failure never leaves a half-written or clobbered file at `path`.
    fs::path tmp = target;
    tmp.replace_filename("." + target.filename().string() + ".tmp" + std::to_string(getpid()) +
                         target.extension().string());
    auto fail = [&](const std::string& why) {
        std::error_code ec;
        fs::remove(tmp, ec);
        throw Error(path + ": " + why);
    };
    std::vector<unsigned char> encoded;
    OIIO::Filesystem::IOVecOutput memory(encoded);
    const bool inMemory = out->supports("ioproxy") && out->set_ioproxy(&memory);
    if (!out->open(tmp.string(), spec)) fail("cannot write (" + out->geterror() + ")");
    const bool ok = asFloat ? out->write_image(OIIO::TypeDesc::FLOAT, floats.data())
                            : out->write_image(OIIO::TypeDesc::UINT8, bytes.data());
    if (!ok) fail("write failed (" + out->geterror() + ")");
    if (!out->close()) fail("write failed (" + out->geterror() + ")");
    if (inMemory) writeWhole(tmp, encoded, fail);
    std::error_code ec;
    fs::rename(tmp, target, ec);
    if (ec) fail("cannot rename the written file into place (" + ec.message() + ")");
}

} // namespace gz
