// image_oiio.h — the interface of gz_image_oiio, the module through which Image::save writes
// the formats Gz does not encode itself (TIFF, EXR, HDR, ...) with OpenImageIO.
//
// Consumes: an image (32-bit float or 8-bit RGBA), a path whose extension names the format.
// Produces: the encoded file, in memory where OpenImageIO can encode the format there.
//
// The module is the only part of Gz::io that links OpenImageIO, and Image::save dlopen()s it
// the first time a file needs it (image_io.cpp): a program that writes only PNG, BMP, TGA,
// JPEG or PPM never loads OpenImageIO and its ~250 shared libraries. A plain C entry point,
// looked up by name, with a version number that both sides check.
#pragma once

#include <cstddef>

extern "C" {

// Bumped whenever anything below changes.
#define GZ_IMAGE_OIIO_VERSION 1
#define GZ_IMAGE_OIIO_ENTRY "gz_image_oiio_write"

enum GzImageOiioResult {
    GZ_IMAGE_OIIO_OK = 0,
    GZ_IMAGE_OIIO_NO_FORMAT = 1, // OpenImageIO has no writer for this extension
    GZ_IMAGE_OIIO_FAILED = 2,    // the writer failed; `error` says why
    GZ_IMAGE_OIIO_VERSION_MISMATCH = 3,
};

// Takes the encoded file (all of it, in one or more pieces, in order); returns 0 when it could
// not (out of memory).
typedef int (*GzImageOiioSink)(void* context, const void* data, size_t size);

// Encodes a width x height image in the format OpenImageIO picks for `formatPath`'s extension.
// Pixels: `rgba32f` (a float file: EXR, HDR) or else `rgba8`, 4 values per pixel, row 0 at the
// top; 4 channels are stored (alpha unassociated) when the format supports alpha, else 3.
// Where the format can be encoded in memory, the bytes go to `sink` and *inMemory is set to 1;
// otherwise the module writes the file at `filePath` itself (*inMemory = 0). On failure, a
// one-line message (without the path) goes to `error` (NUL-terminated, at most errorSize
// bytes).
typedef int (*GzImageOiioWrite)(int version, const char* formatPath, const char* filePath,
                                int width, int height, const float* rgba32f,
                                const unsigned char* rgba8, GzImageOiioSink sink, void* sinkContext,
                                int* inMemory, char* error, size_t errorSize);

} // extern "C"
