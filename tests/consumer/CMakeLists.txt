# A project outside Gz's tree that uses an installed Gz, the way an embedder would:
#   cmake -S tests/consumer -B B -DCMAKE_PREFIX_PATH=<Gz install prefix> && cmake --build B
# tests/consumer/run.sh installs the main build into a temporary prefix and runs this.
cmake_minimum_required(VERSION 3.25)
project(GzConsumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

# The plain form: Gz::engine, whose dependencies (GLM, TBB, Threads) the package finds itself.
find_package(Gz 0.2 REQUIRED)

# Only the installed public headers may be on Gz::engine's include path (no engine/src, no
# source tree): a leak would let this project build here and break on a clean machine.
cmake_path(GET Gz_DIR PARENT_PATH _prefix) # <prefix>/lib/cmake
cmake_path(GET _prefix PARENT_PATH _prefix) # <prefix>/lib
cmake_path(GET _prefix PARENT_PATH _prefix) # <prefix>
get_target_property(_inc Gz::engine INTERFACE_INCLUDE_DIRECTORIES)
foreach(dir IN LISTS _inc)
    if(NOT dir STREQUAL "${_prefix}/include")
        message(FATAL_ERROR "Gz::engine exports a non-installed include directory: ${dir}")
    endif()
endforeach()

add_executable(gz_consumer main.cpp)
target_compile_options(gz_consumer PRIVATE -Wall -Wextra)
target_link_libraries(gz_consumer PRIVATE Gz::engine)

# The I/O component, asked for explicitly: its link dependencies (libpng, libjpeg, zlib) must be
# found by the package for Gz::io, and gz::Image::save must link.
option(GZ_CONSUMER_IO "Also check Gz::io (needs libpng, libjpeg, zlib; runs OpenImageIO, assimp)" ON)
if(GZ_CONSUMER_IO)
    find_package(Gz 0.2 REQUIRED COMPONENTS io)
    add_executable(gz_consumer_io main.cpp)
    # loadMesh runs the package's mesh importer, an imported executable target, and Image::save
    # loads the package's OpenImageIO module for an EXR: Gz::io finds both through the package
    # (GzConfig.cmake), wherever its prefix was moved; the importer's path is passed to check it.
    target_compile_definitions(gz_consumer_io PRIVATE GZ_CONSUMER_IO=1
        GZ_CONSUMER_IMPORTER="$<TARGET_FILE:Gz::import>")
    target_compile_options(gz_consumer_io PRIVATE -Wall -Wextra)
    target_link_libraries(gz_consumer_io PRIVATE Gz::io)
endif()
