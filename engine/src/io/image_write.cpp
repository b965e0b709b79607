// image_write.cpp — PNG (libpng), JPEG (libjpeg), BMP, TGA and PPM encoders into memory.
#include "io/image_write.h"

#include <gz/mesh.h>

#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>

#include <jpeglib.h>
#include <png.h>
#include <zlib.h>

namespace gz::io {
namespace {

// Little-endian fields into a fixed-size header.
void put16(unsigned char* at, unsigned v) {
    at[0] = uint8_t(v);
    at[1] = uint8_t(v >> 8);
}
void put32(unsigned char* at, uint32_t v) {
    put16(at, v & 0xffff);
    put16(at + 2, v >> 16);
}

// vector::insert of a range draws false -Wstringop-overflow warnings from GCC 12.
void append(std::vector<unsigned char>& out, const void* data, size_t size) {
    const size_t at = out.size();
    out.resize(at + size);
    if (size) std::memcpy(out.data() + at, data, size);
}

// Rows bottom-up, each pixel B G R A: the pixel layout BMP and TGA share.
void appendBgraBottomUp(std::vector<unsigned char>& out, int width, int height,
                        const uint8_t* rgba8) {
    size_t at = out.size();
    out.resize(at + size_t(width) * height * 4);
    for (int y = height - 1; y >= 0; --y) {
        const uint8_t* row = rgba8 + size_t(y) * width * 4;
        for (int x = 0; x < width; ++x, at += 4) {
            const uint8_t* p = row + size_t(x) * 4;
            out[at] = p[2], out[at + 1] = p[1], out[at + 2] = p[0], out[at + 3] = p[3];
        }
    }
}

// A 40-byte BITMAPINFOHEADER, 32 bits per pixel, uncompressed; 4-byte pixels need no row
// padding.
std::vector<unsigned char> encodeBmp(int width, int height, const uint8_t* rgba8) {
    const uint64_t pixelBytes = uint64_t(width) * height * 4;
    if (pixelBytes > UINT32_MAX - 54) throw Error("too large for a BMP file");
    unsigned char header[54] = {'B', 'M'};
    put32(header + 2, uint32_t(54 + pixelBytes)); // file size; 4 bytes reserved
    put32(header + 10, 54);                       // offset of the pixels
    put32(header + 14, 40);                       // BITMAPINFOHEADER
    put32(header + 18, uint32_t(width));
    put32(header + 22, uint32_t(height)); // positive: rows bottom-up
    put16(header + 26, 1);                // planes
    put16(header + 28, 32);               // bits per pixel; compression 0: BI_RGB
    put32(header + 34, uint32_t(pixelBytes));
    // Pixels per metre (unknown), colors used and important: 0.
    std::vector<unsigned char> out;
    out.reserve(sizeof header + pixelBytes);
    append(out, header, sizeof header);
    appendBgraBottomUp(out, width, height, rgba8);
    return out;
}

// Uncompressed true-color TGA, 32 bits with 8 of alpha, origin bottom-left, and the TGA 2.0
// extension area whose attributes type (3) says the alpha is unassociated.
std::vector<unsigned char> encodeTga(int width, int height, const uint8_t* rgba8) {
    if (width > 0xffff || height > 0xffff) throw Error("too large for a TGA file (65535 pixels)");
    unsigned char header[18] = {0, 0, 2}; // no ID, no color map, true-color; origin (0, 0)
    put16(header + 12, unsigned(width));
    put16(header + 14, unsigned(height));
    header[16] = 32;   // bits per pixel
    header[17] = 0x08; // 8 alpha bits, origin bottom-left
    unsigned char extension[495] = {};
    put16(extension, sizeof extension);
    extension[494] = 3; // attributes type: unassociated alpha
    const size_t extensionAt = sizeof header + size_t(width) * height * 4;
    unsigned char footer[26] = {};
    put32(footer, uint32_t(extensionAt));             // then 4 bytes: no developer area
    std::memcpy(footer + 8, "TRUEVISION-XFILE.", 18); // with its NUL
    std::vector<unsigned char> out;
    out.reserve(extensionAt + sizeof extension + sizeof footer);
    append(out, header, sizeof header);
    appendBgraBottomUp(out, width, height, rgba8);
    append(out, extension, sizeof extension);
    append(out, footer, sizeof footer);
    return out;
}

std::vector<unsigned char> encodePpm(int width, int height, const uint8_t* rgba8) {
    const std::string header =
        "P6\n" + std::to_string(width) + " " + std::to_string(height) + "\n255\n";
    const size_t pixels = size_t(width) * height;
    std::vector<unsigned char> out(header.size() + pixels * 3);
    std::memcpy(out.data(), header.data(), header.size());
    for (size_t i = 0; i < pixels; ++i) std::memcpy(&out[header.size() + i * 3], rgba8 + i * 4, 3);
    return out;
}

// --- PNG -----------------------------------------------------------------------------------
// libpng reports errors by longjmp: between the setjmp and the end no C++ object with a
// destructor may be created, so the output vector lives in the caller and the write callback
// turns bad_alloc into png_error.

struct PngSink {
    std::vector<unsigned char>* out;
    bool outOfMemory = false;
};

// What libpng said: its error, and the last warning before it (which often says more, as in
// "Invalid IHDR data" after "Image width exceeds user limit in IHDR").
struct PngMessages {
    char error[200] = "cannot start libpng";
    char warning[200] = "";
};

void pngWrite(png_structp png, png_bytep data, size_t size) {
    auto* sink = static_cast<PngSink*>(png_get_io_ptr(png));
    try {
        sink->out->insert(sink->out->end(), data, data + size);
    } catch (const std::bad_alloc&) {
        sink->outOfMemory = true;
    }
    if (sink->outOfMemory) png_error(png, "out of memory"); // not from inside the handler
}

void pngFlush(png_structp) {}

void pngError(png_structp png, png_const_charp message) {
    auto* messages = static_cast<PngMessages*>(png_get_error_ptr(png));
    std::snprintf(messages->error, sizeof messages->error, "%s", message);
    png_longjmp(png, 1);
}

void pngWarning(png_structp png, png_const_charp message) {
    auto* messages = static_cast<PngMessages*>(png_get_error_ptr(png));
    std::snprintf(messages->warning, sizeof messages->warning, "%s", message);
}

// False on failure, with libpng's messages in `messages`.
bool pngEncode(int width, int height, const uint8_t* rgba8, PngSink& sink, PngMessages& messages) {
    png_structp png =
        png_create_write_struct(PNG_LIBPNG_VER_STRING, &messages, pngError, pngWarning);
    if (!png) return false;
    png_infop info = png_create_info_struct(png);
    if (!info || setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, info ? &info : nullptr);
        return false;
    }
    png_set_write_fn(png, &sink, pngWrite, pngFlush);
    // As OpenImageIO sets them (libpng alone would pick Z_FILTERED for filtered rows).
    png_set_compression_level(png, 6);
    png_set_compression_strategy(png, Z_DEFAULT_STRATEGY);
    png_set_IHDR(png, info, png_uint_32(width), png_uint_32(height), 8, PNG_COLOR_TYPE_RGB_ALPHA,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_oFFs(png, info, 0, 0, PNG_OFFSET_PIXEL);
    png_write_info(png, info);
    for (int y = 0; y < height; ++y)
        png_write_row(png, const_cast<png_bytep>(rgba8 + size_t(y) * width * 4));
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    return true;
}

std::vector<unsigned char> encodePng(int width, int height, const uint8_t* rgba8) {
    std::vector<unsigned char> out;
    out.reserve(size_t(width) * height + 1024);
    PngSink sink{&out};
    PngMessages messages;
    if (!pngEncode(width, height, rgba8, sink, messages)) {
        if (sink.outOfMemory) throw std::bad_alloc();
        throw Error(std::string("cannot encode a PNG (libpng: ") + messages.error +
                    (*messages.warning ? std::string("; ") + messages.warning : "") + ")");
    }
    return out;
}

// --- JPEG ----------------------------------------------------------------------------------
// libjpeg's errors longjmp too (same rule as for PNG); it encodes into a buffer of its own
// (jpeg_mem_dest), copied out at the end.

struct JpegError {
    jpeg_error_mgr manager;
    std::jmp_buf jump;
    char why[JMSG_LENGTH_MAX];
};

void jpegError(j_common_ptr info) {
    auto* error = reinterpret_cast<JpegError*>(info->err);
    info->err->format_message(info, error->why);
    std::longjmp(error->jump, 1);
}

void jpegMessage(j_common_ptr) {} // warnings go nowhere (libjpeg prints them to stderr)

// What OpenImageIO 2.4 writes into every JPEG: an Exif APP1 block holding a TIFF header and an
// empty first IFD.
constexpr unsigned char kEmptyExif[] = {'E', 'x', 'i', 'f', 0, 0, 'I', 'I', 42, 0,
                                        8,   0,   0,   0,   0, 0, 0,   0,   0,  0};

bool jpegEncode(int width, int height, const uint8_t* rgb, unsigned char** bytes,
                unsigned long* size, JpegError& error) {
    jpeg_compress_struct info;
    info.err = jpeg_std_error(&error.manager);
    error.manager.error_exit = jpegError;
    error.manager.output_message = jpegMessage;
    if (setjmp(error.jump)) {
        jpeg_destroy_compress(&info);
        return false;
    }
    jpeg_create_compress(&info);
    jpeg_mem_dest(&info, bytes, size);
    info.image_width = JDIMENSION(width);
    info.image_height = JDIMENSION(height);
    info.input_components = 3;
    info.in_color_space = JCS_RGB;
    jpeg_set_defaults(&info);
    jpeg_set_quality(&info, 98, TRUE);
    info.density_unit = 0; // JFIF: aspect ratio 1:1, no resolution
    info.X_density = 1;
    info.Y_density = 1;
    jpeg_start_compress(&info, TRUE);
    jpeg_write_marker(&info, JPEG_APP0 + 1, kEmptyExif, sizeof kEmptyExif);
    while (info.next_scanline < info.image_height) {
        JSAMPROW row = const_cast<JSAMPROW>(rgb + size_t(info.next_scanline) * width * 3);
        jpeg_write_scanlines(&info, &row, 1);
    }
    jpeg_finish_compress(&info);
    jpeg_destroy_compress(&info);
    return true;
}

std::vector<unsigned char> encodeJpeg(int width, int height, const uint8_t* rgba8) {
    std::vector<unsigned char> rgb(size_t(width) * height * 3);
    for (size_t i = 0, n = size_t(width) * height; i < n; ++i)
        std::memcpy(&rgb[i * 3], rgba8 + i * 4, 3);
    unsigned char* bytes = nullptr;
    unsigned long size = 0;
    JpegError error{};
    const bool ok = jpegEncode(width, height, rgb.data(), &bytes, &size, error);
    std::vector<unsigned char> out;
    try {
        if (ok) out.assign(bytes, bytes + size);
    } catch (...) {
        std::free(bytes);
        throw;
    }
    std::free(bytes);
    if (!ok) throw Error(std::string("cannot encode a JPEG (libjpeg: ") + error.why + ")");
    return out;
}

constexpr BuiltinFormat kPng{"png", encodePng}, kBmp{"bmp", encodeBmp}, kTga{"tga", encodeTga},
    kJpeg{"jpeg", encodeJpeg}, kPpm{"ppm", encodePpm};

struct Extension {
    const char* ext;
    const BuiltinFormat* format;
};
constexpr Extension kExtensions[] = {{".png", &kPng},  {".bmp", &kBmp},  {".tga", &kTga},
                                     {".tpic", &kTga}, {".jpg", &kJpeg}, {".jpeg", &kJpeg},
                                     {".jpe", &kJpeg}, {".jif", &kJpeg}, {".jfif", &kJpeg},
                                     {".jfi", &kJpeg}, {".ppm", &kPpm}};

} // namespace

const BuiltinFormat* builtinFormat(const std::string& ext) {
    for (const Extension& e : kExtensions)
        if (ext == e.ext) return e.format;
    return nullptr;
}

std::vector<std::string> builtinExtensions() {
    std::vector<std::string> all;
    for (const Extension& e : kExtensions) all.push_back(e.ext);
    return all;
}

} // namespace gz::io
