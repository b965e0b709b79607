cmake_minimum_required(VERSION 3.25)
project(Gz VERSION 0.2.0 DESCRIPTION "SIMD data-oriented CPU shading engine" LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GZ_NATIVE "Build every target with -march=native (binaries then run only on this CPU)" OFF)
option(GZ_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GZ_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(GZ_SANITIZE "Build every Gz target with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

include(GNUInstallDirs)

# --- Dependencies (Debian 12 packages; ./setup.sh installs them) -------------------------------
# xsimd 8.1's exported target links `xtl`; Debian's xtl-dev provides it, otherwise stand in an
# empty target (xsimd uses xtl only for xtl::xcomplex, which Gz does not).
find_package(xtl QUIET)
if(NOT TARGET xtl)
    add_library(xtl INTERFACE IMPORTED)
endif()
find_package(xsimd REQUIRED)
find_package(glm REQUIRED)
find_package(TBB REQUIRED)
find_package(Threads REQUIRED)

# --- Flags shared by every Gz target ------------------------------------------------------------
add_library(gz_options INTERFACE)
target_compile_options(gz_options INTERFACE
    -Wall -Wextra -Wpedantic -Wno-unused-parameter
    # Bit-exactness between the 8-lane kernels and their scalar twin: the compiler may not fuse
    # a*b+c on its own; kernels call madd(), which is an explicit FMA where the ISA has one.
    -ffp-contract=off
    -fno-math-errno)
if(GZ_NATIVE)
    target_compile_options(gz_options INTERFACE -march=native)
endif()
# ASan + UBSan on everything that links gz_options (the engine, its kernels, the programs, the
# tests). -fno-sanitize-recover makes a UBSan finding abort the process, so it fails its test
# instead of printing a line nobody reads. The flags must reach the link too (runtimes).
set(GZ_SANITIZE_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
if(GZ_SANITIZE)
    target_compile_options(gz_options INTERFACE ${GZ_SANITIZE_FLAGS})
    target_link_options(gz_options INTERFACE ${GZ_SANITIZE_FLAGS})
endif()

# --- Kernels: one source, built once per ISA level ----------------------------------------------
# Each kernels_<isa>.cpp includes the lane vocabulary and the kernel templates inside namespace
# gz::<isa>, so no inline function built with -mavx2 can be merged with its baseline twin.
add_library(gz_kernels_avx2 OBJECT engine/src/pipeline/kernels_avx2.cpp)
add_library(gz_kernels_sse2 OBJECT engine/src/pipeline/kernels_sse2.cpp)
add_library(gz_kernels_avx512 OBJECT engine/src/pipeline/kernels_avx512.cpp)
foreach(k gz_kernels_avx2 gz_kernels_sse2 gz_kernels_avx512)
    target_include_directories(${k} PRIVATE ${PROJECT_SOURCE_DIR} engine/include engine/src)
    target_link_libraries(${k} PRIVATE gz_options xsimd)
    set_target_properties(${k} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endforeach()
if(NOT GZ_NATIVE)
    target_compile_options(gz_kernels_avx2 PRIVATE -mavx2 -mfma)
endif()
# The AVX-512 lighting needs its flags even under GZ_NATIVE on a CPU without AVX-512 (the
# dispatch never runs it there).
target_compile_options(gz_kernels_avx512 PRIVATE -mavx2 -mfma -mavx512f)
# GCC 12 reads its own _mm512_undefined_* (`__m512 __Y = __Y;`, the pass-through operand of
# the unmasked AVX-512 intrinsics) as uninitialized.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(gz_kernels_avx512 PRIVATE -Wno-uninitialized -Wno-maybe-uninitialized)
endif()

# --- The engine (no image or mesh-file I/O: unit tests link only this) -------------------------
add_library(gz_engine STATIC
    simd/cpu.cpp
    engine/src/api/embed.cpp
    engine/src/api/gz.cpp
    engine/src/api/image.cpp
    engine/src/io/tris.cpp
    engine/src/pipeline/bin.cpp
    engine/src/pipeline/dispatch.cpp
    engine/src/pipeline/draw.cpp
    engine/src/pipeline/frame.cpp
    engine/src/pipeline/setup.cpp
    engine/src/script/script.cpp
    $<TARGET_OBJECTS:gz_kernels_avx2>
    $<TARGET_OBJECTS:gz_kernels_sse2>
    $<TARGET_OBJECTS:gz_kernels_avx512>)
# Only the public headers are part of the interface; engine/src and the repository root (simd/)
# stay private, so they never show up in the installed target.
target_include_directories(gz_engine
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/engine/include>
           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${PROJECT_SOURCE_DIR} engine/src)
# gz_options is build-only ($<BUILD_INTERFACE:>): as a private dependency of a static library it
# would otherwise be exported as $<LINK_ONLY:gz_options> and have to be installed too. TBB and
# Threads are exported as $<LINK_ONLY:...>: the package config finds them for the final link.
target_link_libraries(gz_engine PUBLIC glm::glm
    PRIVATE $<BUILD_INTERFACE:gz_options> TBB::tbb Threads::Threads)
# A sanitized static engine needs the sanitizer runtimes in whatever links it, installed
# consumers included (in-tree programs get them from gz_options as well).
if(GZ_SANITIZE)
    target_link_options(gz_engine INTERFACE ${GZ_SANITIZE_FLAGS})
endif()
set_target_properties(gz_engine PROPERTIES EXPORT_NAME engine)
add_library(Gz::engine ALIAS gz_engine)

# --- I/O: image files, and mesh files through assimp ------------------------------------------
# Neither OpenImageIO nor assimp is linked into Gz::io, so a program that links it (gzrender)
# starts without loading them and their ~260 shared libraries (0.3 s before they were split
# off): Image::save encodes PNG, BMP, TGA, JPEG and PPM itself (libpng, libjpeg) and loads
# OpenImageIO, in the gz_image_oiio module, only for a file of another format; assimp runs in
# the gz_import program.
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
find_package(ZLIB REQUIRED)
# OpenImageIO through pkg-config: Debian 12's CMake export of it names files of other packages
# (/usr/bin/iconvert, PyImath, /usr/include/opencv4) and fails unless those are installed.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OpenImageIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_package(assimp REQUIRED)

# The module Image::save dlopen()s for the formats it does not encode itself (image_oiio.h).
# Built next to the programs (bin/), where they find it; installed in <libdir>/gz.
add_library(gz_image_oiio MODULE engine/src/io/image_oiio.cpp)
target_include_directories(gz_image_oiio PRIVATE engine/src)
target_link_libraries(gz_image_oiio PRIVATE gz_options PkgConfig::OpenImageIO)
set_target_properties(gz_image_oiio PROPERTIES PREFIX "" EXPORT_NAME image_oiio
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
add_library(Gz::image_oiio ALIAS gz_image_oiio)

# assimp reads mesh files in a process of its own, gz_import (engine/src/io/import_process.h): a
# file that crashes or exhausts it then costs an error, not the caller's process. Both gz_io
# (loadMesh, which starts it) and gz_import itself hold the protocol and the list of extensions
# assimp reads (assimp_extensions.cpp, which needs no assimp); only gz_import the reader. So a
# program that links gz_io (gzrender) does not load assimp and its dependencies at start-up.
add_library(gz_import_protocol OBJECT engine/src/io/import_process.cpp engine/src/io/gltf_faces.cpp
    engine/src/io/assimp_extensions.cpp)
target_include_directories(gz_import_protocol PRIVATE ${PROJECT_SOURCE_DIR} engine/include engine/src)
target_link_libraries(gz_import_protocol PRIVATE gz_options glm::glm)
add_library(gz_assimp_import OBJECT engine/src/io/assimp_import.cpp)
target_include_directories(gz_assimp_import PRIVATE ${PROJECT_SOURCE_DIR} engine/include engine/src)
target_link_libraries(gz_assimp_import PRIVATE gz_options glm::glm assimp::assimp)

add_executable(gz_import engine/cli/gz_import.cpp $<TARGET_OBJECTS:gz_assimp_import>
    $<TARGET_OBJECTS:gz_import_protocol>)
target_include_directories(gz_import PRIVATE ${PROJECT_SOURCE_DIR} engine/src)
target_link_libraries(gz_import PRIVATE gz_engine gz_options assimp::assimp)
set_target_properties(gz_import PROPERTIES EXPORT_NAME import)
add_executable(Gz::import ALIAS gz_import)

add_library(gz_io STATIC engine/src/io/image_io.cpp engine/src/io/image_write.cpp
    engine/src/io/mesh_import.cpp $<TARGET_OBJECTS:gz_import_protocol>)
target_include_directories(gz_io PRIVATE ${PROJECT_SOURCE_DIR} engine/src)
target_link_libraries(gz_io PUBLIC gz_engine
    PRIVATE $<BUILD_INTERFACE:gz_options> PNG::PNG JPEG::JPEG ZLIB::ZLIB ${CMAKE_DL_LIBS})
# The last places loadMesh and Image::save look for gz_import and the module: where
# `cmake --install` puts them (see importerPath in gz/mesh_io.h, oiioModulePath in image_io.h).
target_compile_definitions(gz_io PRIVATE
    GZ_IMPORTER_INSTALLED="${CMAKE_INSTALL_FULL_LIBEXECDIR}/gz/gz_import"
    GZ_OIIO_MODULE_RELATIVE="${CMAKE_INSTALL_LIBDIR}/gz/$<TARGET_FILE_NAME:gz_image_oiio>"
    GZ_OIIO_MODULE_INSTALLED="${CMAKE_INSTALL_FULL_LIBDIR}/gz/$<TARGET_FILE_NAME:gz_image_oiio>"
    GZ_OIIO_MODULE_NAME="$<TARGET_FILE_NAME:gz_image_oiio>")
# Whatever links gz_io in this tree finds gz_import and the module next to itself (bin/): build
# them first.
add_dependencies(gz_io gz_import gz_image_oiio)
set_target_properties(gz_io PROPERTIES EXPORT_NAME io)
add_library(Gz::io ALIAS gz_io)

# --- Programs -----------------------------------------------------------------------------------
add_executable(gzrender engine/cli/gzrender.cpp)
target_include_directories(gzrender PRIVATE ${PROJECT_SOURCE_DIR} engine/src)
target_link_libraries(gzrender PRIVATE gz_io gz_options)

add_executable(gz_embed_example engine/examples/embed_example.cpp)
target_link_libraries(gz_embed_example PRIVATE gz_engine gz_options)

# The seed's application against gz/seed.h (tests/seed_program_test.cpp runs it).
add_executable(gz_seed_example engine/examples/seed_main.cpp)
target_link_libraries(gz_seed_example PRIVATE gz_io gz_options)

add_executable(gz_teapot_gen data/teapot_gen.cpp)
target_link_libraries(gz_teapot_gen PRIVATE gz_options)

if(GZ_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
if(GZ_BUILD_BENCH)
    find_package(benchmark QUIET)
    if(benchmark_FOUND)
        add_subdirectory(bench)
    endif()
endif()

# --- Install: gzrender, static libraries, public headers, CMake package -------------------------
# `cmake --install build --prefix P` installs P/bin/gzrender, which finds P/libexec/gz/gz_import
# and P/<libdir>/gz/gz_image_oiio.so from its own folder; then in another project:
#     find_package(Gz REQUIRED)                   # Gz::engine (and Gz::io if its deps are found)
#     find_package(Gz REQUIRED COMPONENTS io)     # Gz::io required
# Two export sets, so that a Gz::engine user needs none of the I/O libraries installed:
# GzConfig.cmake loads GzIoTargets.cmake only when the I/O dependencies are found.
# The kernel objects ($<TARGET_OBJECTS:...> in gz_engine's sources) are inside libgz_engine.a,
# so the kernel OBJECT libraries themselves are neither installed nor exported.
set(GZ_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/Gz)
install(TARGETS gz_engine EXPORT GzTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS gz_io EXPORT GzIoTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS gz_import EXPORT GzIoTargets
    RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/gz)
install(TARGETS gz_image_oiio EXPORT GzIoTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/gz)
install(TARGETS gzrender RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY engine/include/gz DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
    FILES_MATCHING PATTERN "*.h")
install(EXPORT GzTargets NAMESPACE Gz:: DESTINATION ${GZ_INSTALL_CMAKEDIR})
install(EXPORT GzIoTargets NAMESPACE Gz:: DESTINATION ${GZ_INSTALL_CMAKEDIR})

include(CMakePackageConfigHelpers)
configure_package_config_file(engine/cmake/GzConfig.cmake.in
    ${PROJECT_BINARY_DIR}/GzConfig.cmake INSTALL_DESTINATION ${GZ_INSTALL_CMAKEDIR})
# 0.x: a minor version may break the API, so only the same major.minor is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/GzConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/GzConfig.cmake ${PROJECT_BINARY_DIR}/GzConfigVersion.cmake
    DESTINATION ${GZ_INSTALL_CMAKEDIR})
