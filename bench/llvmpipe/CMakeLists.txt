# gz_llvmpipe: renders scene scripts with Mesa's llvmpipe (OpenGL 3.3 core through OSMesa) and
# with Gz, side by side, timing both and comparing their images. Built only where OSMesa is
# installed (Debian: libosmesa6-dev); libOSMesa exports the whole GL API itself, so it is the only
# GL library linked.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMesa QUIET IMPORTED_TARGET osmesa)
if(NOT OSMesa_FOUND)
    message(STATUS "OSMesa not found (pkg-config osmesa; Debian: libosmesa6-dev): "
                   "gz_llvmpipe is not built")
    return()
endif()

add_executable(gz_llvmpipe llvmpipe_peer.cpp)
target_include_directories(gz_llvmpipe PRIVATE ${PROJECT_SOURCE_DIR}/engine/src
                                               ${PROJECT_SOURCE_DIR})
target_link_libraries(gz_llvmpipe PRIVATE gz_io gz_options PkgConfig::OSMesa)
