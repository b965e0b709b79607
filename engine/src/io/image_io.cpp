// image_io.cpp — Image::save: PNG, BMP, TGA, JPEG and PPM through Gz's own encoders
// (image_write.h), every other format through OpenImageIO in the gz_image_oiio module
// (image_oiio.h), loaded on first use (part of Gz::io).
#include "io/image_io.h"
#include "io/package_paths.h"

#include "io/image_oiio.h"
#include "io/image_write.h"

#include <gz/mesh.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <dlfcn.h>
#include <fcntl.h>
#include <filesystem>
#include <mutex>
#include <new>
#include <system_error>
#include <unistd.h>
#include <vector>

#ifndef GZ_OIIO_MODULE_NAME
#define GZ_OIIO_MODULE_NAME "gz_image_oiio.so"
#endif
#ifndef GZ_OIIO_MODULE_RELATIVE
#define GZ_OIIO_MODULE_RELATIVE "lib/gz/gz_image_oiio.so"
#endif
#ifndef GZ_OIIO_MODULE_INSTALLED
#define GZ_OIIO_MODULE_INSTALLED ""
#endif

namespace gz {
namespace io {
namespace {

namespace fs = std::filesystem;

constexpr const char* kModuleName = GZ_OIIO_MODULE_NAME;

std::string lowerExtension(const fs::path& p) {
    std::string ext = p.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    return ext;
}

bool isFloatFormat(const std::string& ext) { return ext == ".exr" || ext == ".hdr"; }

bool isFile(const fs::path& p) {
    std::error_code ec;
    return fs::is_regular_file(p, ec);
}

// The folder of the running program, or "" where /proc does not say.
fs::path programFolder() {
    std::error_code ec;
    const fs::path self = fs::read_symlink("/proc/self/exe", ec);
    return ec ? fs::path() : self.parent_path();
}

// Writes `bytes` to `path` and syncs it; any failure (a full disk, a file-size limit) calls
// fail(why), which throws.
template <class Fail>
void writeWhole(const fs::path& path, const std::vector<unsigned char>& bytes, Fail&& fail) {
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

// Where oiioModulePath() looks without GZ_OIIO_MODULE, in order.
std::vector<fs::path> moduleCandidates() {
    std::vector<fs::path> all;
    if (const fs::path folder = programFolder(); !folder.empty()) {
        all.push_back(folder / kModuleName);
        all.push_back((folder / ".." / GZ_OIIO_MODULE_RELATIVE).lexically_normal());
    }
    if (*packageOiioModule()) all.push_back(packageOiioModule());
    if (*GZ_OIIO_MODULE_INSTALLED) all.push_back(GZ_OIIO_MODULE_INSTALLED);
    return all;
}

// The module's entry point, loaded once per process (never unloaded: OpenImageIO keeps
// threads and static state). A failure to load is not remembered, so every save that needs the
// module says why it cannot have it.
GzImageOiioWrite oiioModule(const std::string& path, const std::string& ext) {
    static std::mutex mutex;
    static GzImageOiioWrite entry = nullptr;
    const std::lock_guard<std::mutex> lock(mutex);
    if (entry) return entry;
    const std::string what =
        path + ": cannot write " + (ext.empty() ? "files without an extension" : ext + " files") +
        ": Gz writes them with OpenImageIO, through its module " + kModuleName + ", ";
    const std::string module = oiioModulePath();
    if (module.empty()) {
        std::string looked;
        for (const fs::path& p : moduleCandidates())
            looked += (looked.empty() ? "" : ", ") + p.string();
        throw Error(what + "which was not found (looked for " + looked +
                    "; point GZ_OIIO_MODULE at it)");
    }
    if (!isFile(module)) throw Error(what + "but GZ_OIIO_MODULE " + module + " is not a file");
    void* handle = ::dlopen(module.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
        const char* why = ::dlerror();
        throw Error(what + "which cannot be loaded from " + module + " (" +
                    (why ? why : "dlopen failed") + ")");
    }
    void* symbol = ::dlsym(handle, GZ_IMAGE_OIIO_ENTRY);
    if (!symbol) {
        ::dlclose(handle);
        throw Error(what + "but " + module + " has no " + GZ_IMAGE_OIIO_ENTRY);
    }
    entry = reinterpret_cast<GzImageOiioWrite>(symbol);
    return entry;
}

int appendTo(void* context, const void* data, size_t size) {
    auto* out = static_cast<std::vector<unsigned char>*>(context);
    const auto* bytes = static_cast<const unsigned char*>(data);
    try {
        out->insert(out->end(), bytes, bytes + size);
        return 1;
    } catch (const std::bad_alloc&) {
        return 0;
    }
}

} // namespace

std::string oiioModulePath() {
    if (const char* env = std::getenv("GZ_OIIO_MODULE"); env && *env) return env;
    for (const fs::path& p : moduleCandidates())
        if (isFile(p)) return p.string();
    return "";
}

void saveImage(const Image& image, const std::string& path, ImageWriter writer) {
    const fs::path target(path);
    if (image.width() <= 0 || image.height() <= 0)
        throw Error(path + ": cannot save an empty image");
    const std::string ext = lowerExtension(target);
    const BuiltinFormat* builtin = writer == ImageWriter::Auto ? builtinFormat(ext) : nullptr;
    // Without a built-in encoder, the module must be there before anything is written.
    const GzImageOiioWrite oiioWrite = builtin ? nullptr : oiioModule(path, ext);

    // The file goes beside the target under a temporary name and is renamed over it, so a
    // failure never leaves a half-written or clobbered file at `path`.
    std::string tmpName = ".";
    tmpName += target.filename().string();
    tmpName += ".tmp" + std::to_string(getpid());
    tmpName += target.extension().string();
    fs::path tmp = target;
    tmp.replace_filename(tmpName);
    auto fail = [&](const std::string& why) {
        std::error_code ec;
        fs::remove(tmp, ec);
        throw Error(path + ": " + why);
    };

    // Float formats keep the unclamped values of an RGBA32F image (an RGBA8 image's as v / 255);
    // the others store toRgba8() (linear): an RGBA8 image's own bytes, not a copy.
    const bool bytesOwn = image.format() == PixelFormat::Rgba8;
    std::vector<uint8_t> converted;
    const auto rgba8 = [&]() -> const uint8_t* {
        if (bytesOwn) return image.bytes().data();
        converted = image.toRgba8();
        return converted.data();
    };
    std::vector<unsigned char> encoded;
    bool inMemory = true;
    if (builtin) {
        try {
            encoded = builtin->encode(image.width(), image.height(), rgba8());
        } catch (const Error& e) {
            throw Error(path + ": " + e.what());
        }
    } else {
        const bool asFloat = isFloatFormat(ext);
        Image floats; // an RGBA8 image's values for a float format
        if (asFloat && bytesOwn) floats = image.toFormat(PixelFormat::Rgba32F);
        const float* rgba32f = asFloat ? (bytesOwn ? floats : image).data().data() : nullptr;
        const uint8_t* bytes = asFloat ? nullptr : rgba8();
        char why[1024] = "";
        int memory = 0;
        const int result =
            oiioWrite(GZ_IMAGE_OIIO_VERSION, path.c_str(), tmp.c_str(), image.width(),
                      image.height(), rgba32f, bytes, appendTo, &encoded, &memory, why, sizeof why);
        if (result == GZ_IMAGE_OIIO_NO_FORMAT)
            fail(std::string("no image format for this extension (") + why + ")");
        if (result == GZ_IMAGE_OIIO_VERSION_MISMATCH)
            fail("cannot use the OpenImageIO module " + oiioModulePath() + " (" + why + ")");
        if (result != GZ_IMAGE_OIIO_OK) fail(why);
        inMemory = memory != 0;
    }
    if (inMemory) writeWhole(tmp, encoded, fail);
    std::error_code ec;
    fs::rename(tmp, target, ec);
    if (ec) fail("cannot rename the written file into place (" + ec.message() + ")");
}

} // namespace io

void Image::save(const std::string& path) const {
    io::saveImage(*this, path, io::ImageWriter::Auto);
}

} // namespace gz
