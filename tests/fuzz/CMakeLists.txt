# tests/fuzz — libFuzzer targets for the triangle parser, the scene-script parser and runner, and
# mesh import through assimp. Clang only. Two ways in:
#
#   Standalone (what run.sh does): this folder is the top-level project and pulls in the main
#   project below it, so the top-level CMakeLists.txt needs no hook:
#     CC=clang-14 CXX=clang++-14 cmake -S tests/fuzz -B build-fuzz \
#         -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined -fsanitize=fuzzer-no-link ..."
#   From the main project: `if(GZ_FUZZ) add_subdirectory(tests/fuzz) endif()` there.
#
# Either way the sanitizer flags come from CMAKE_CXX_FLAGS, so the engine is instrumented too;
# only the fuzzer executables add -fsanitize=fuzzer (libFuzzer's main) at link time.
cmake_minimum_required(VERSION 3.25)

if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
    project(GzFuzz LANGUAGES CXX)
    set(GZ_BUILD_TESTS OFF CACHE BOOL "" FORCE)
    set(GZ_BUILD_BENCH OFF CACHE BOOL "" FORCE)
    add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../.. gz)
endif()

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "tests/fuzz needs clang (libFuzzer); found ${CMAKE_CXX_COMPILER_ID}")
endif()

set(GZ_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../..)
add_custom_target(gz_fuzz) # all three, built in one parallel pass
foreach(name tris script mesh)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_compile_features(fuzz_${name} PRIVATE cxx_std_20)
    target_include_directories(fuzz_${name} PRIVATE ${GZ_ROOT} ${GZ_ROOT}/engine/src)
    target_link_libraries(fuzz_${name} PRIVATE gz_engine gz_options)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY
        ${CMAKE_BINARY_DIR}/bin)
    add_dependencies(gz_fuzz fuzz_${name})
endforeach()
target_link_libraries(fuzz_mesh PRIVATE gz_io)
add_dependencies(gz_fuzz gz_import) # loadMesh runs it (found next to fuzz_mesh, in bin/)
