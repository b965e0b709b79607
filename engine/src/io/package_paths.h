// package_paths.h — where the installed package that a program was built against keeps
// gz_import and the image module.
//
// A program that finds Gz with find_package(Gz) and links Gz::io gets one generated source
// compiled in (GzConfig.cmake: gz_io_package.cpp) that defines these two functions with the
// paths of the package as it was found, wherever its prefix was installed or moved to. Gz::io
// declares them weak: in programs built without the package (this build tree's own) they are
// absent, and the lookups go on to the prefix Gz was configured with.
#pragma once

extern "C" {
__attribute__((weak)) const char* gzPackageImporter();
__attribute__((weak)) const char* gzPackageOiioModule();
}

namespace gz::io {
// The package's path, or "" without one.
inline const char* packageImporter() { return gzPackageImporter ? gzPackageImporter() : ""; }
inline const char* packageOiioModule() { return gzPackageOiioModule ? gzPackageOiioModule() : ""; }
} // namespace gz::io
