// image_write.h — the 8-bit image formats Gz encodes itself (part of Gz::io).
//
// Consumes: an image as 8-bit RGBA (an RGBA8 Image's bytes(), else Image::toRgba8(); row 0 at
// the top). Produces: the bytes of a PNG, BMP, TGA, JPEG or binary PPM file, in memory.
//
// Image::save (image_io.cpp) writes these formats without OpenImageIO, whose shared library and
// its dependencies cost a program about a quarter of a second to load; every other format goes
// to OpenImageIO in a module loaded on first use (image_oiio.h). Each encoder stores what
// OpenImageIO 2.4 stores for Image::save, so that a file keeps its decoded pixels and channels
// whichever way it is written (tests/image_write_test.cpp compares the two):
// - PNG: 8-bit RGBA, unassociated alpha, libpng's default filters and zlib level 6, an oFFs
//   chunk of (0, 0); byte-identical to OpenImageIO's.
// - BMP: 32-bit BGRA (BI_RGB, 40-byte header), rows bottom-up; OpenImageIO's bytes except the
//   header's image size, which OpenImageIO sets to the pixel count and this to the byte count.
// - TGA: uncompressed 32-bit BGRA with 8 alpha bits, rows bottom-up, and a TGA 2.0 extension
//   area (attributes type 3: unassociated alpha) and footer.
// - JPEG: RGB (alpha dropped), quality 98, 4:2:0, baseline Huffman tables, a JFIF header and
//   an empty Exif block; byte-identical to OpenImageIO's (both call the same libjpeg).
// - PPM: binary (P6) RGB, maxval 255; byte-identical.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace gz::io {

struct BuiltinFormat {
    const char* name; // "png"
    std::vector<unsigned char> (*encode)(int width, int height, const uint8_t* rgba8);
};

// The built-in encoder for files with extension `ext` (lower case, with the dot: ".png"), or
// nullptr when Gz leaves the format to OpenImageIO. Extensions as OpenImageIO names them:
// .png; .bmp; .tga .tpic; .jpg .jpeg .jpe .jif .jfif .jfi; .ppm (OpenImageIO writes no .dib).
const BuiltinFormat* builtinFormat(const std::string& ext);

// Every extension builtinFormat() knows, for tests.
std::vector<std::string> builtinExtensions();

} // namespace gz::io
