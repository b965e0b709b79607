// image_io.h — Image::save's writers, for tests (part of Gz::io).
#pragma once

#include <gz/image.h>

#include <string>

namespace gz::io {

enum class ImageWriter {
    Auto,        // Image::save: the built-in encoder where there is one (image_write.h), else
                 // OpenImageIO through the gz_image_oiio module
    OpenImageIO, // always the module (the way every format was written before the built-in ones)
};

// Image::save(path) with the writer chosen by `writer`.
void saveImage(const Image& image, const std::string& path, ImageWriter writer);

// The gz_image_oiio module Image::save loads for the formats it does not encode itself:
// $GZ_OIIO_MODULE when set (whether or not it is a file: no search then), else gz_image_oiio.so
// in the running program's folder, else <libdir>/gz/gz_image_oiio.so from the folder above it
// (an installed bin/), else the one `cmake --install` puts in the prefix Gz was configured with;
// "" when there is none of those.
std::string oiioModulePath();

} // namespace gz::io
