include(GoogleTest)
find_package(GTest REQUIRED)

# The textbook reference: double precision, per pixel, sharing no code with the kernels.
add_library(gz_reference STATIC reference/reference.cpp)
target_include_directories(gz_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gz_reference PRIVATE gz_options)

# Unit tests: the engine only (no OpenImageIO, no assimp), one binary.
add_executable(gz_test
    embed_test.cpp
    facade_test.cpp
    immediate_test.cpp
    points_test.cpp
    image_test.cpp
    kernel_test.cpp
    math_probe_avx2.cpp
    math_probe_avx512.cpp
    math_probe_sse2.cpp
    math_test.cpp
    raster_test.cpp
    reference_test.cpp
    render_test.cpp
    script_test.cpp
    setup_oracle.cpp
    transform_test.cpp
    tris_test.cpp)
target_include_directories(gz_test PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/engine/src)
target_link_libraries(gz_test PRIVATE gz_engine gz_reference gz_options GTest::gtest GTest::gtest_main)
target_compile_definitions(gz_test PRIVATE GZ_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    GZ_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
# The math probes at the AVX2 and AVX-512 levels, built with those levels' flags (their code is
# in per-ISA namespaces, as the kernels', and runs only where the CPU has the ISA).
set_source_files_properties(math_probe_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
set_source_files_properties(math_probe_avx512.cpp PROPERTIES COMPILE_OPTIONS
    "-mavx2;-mfma;-mavx512f;-Wno-uninitialized;-Wno-maybe-uninitialized")
gtest_discover_tests(gz_test DISCOVERY_TIMEOUT 60)

# The CLI as a user runs it (exit codes, stderr, files): its own binary, driving gzrender.
add_executable(gz_cli_test cli_test.cpp cli_image_test.cpp cli_warnings_test.cpp
    seed_program_test.cpp)
target_link_libraries(gz_cli_test PRIVATE gz_options GTest::gtest GTest::gtest_main)
target_compile_definitions(gz_cli_test PRIVATE GZ_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    GZ_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data" GZRENDER_PATH="$<TARGET_FILE:gzrender>" GZ_IMPORT_PATH="$<TARGET_FILE:gz_import>"
    GZ_SEED_EXAMPLE_PATH="$<TARGET_FILE:gz_seed_example>"
    GZ_OIIO_MODULE_PATH="$<TARGET_FILE:gz_image_oiio>"
    GZ_OIIO_MODULE_NAME="$<TARGET_FILE_NAME:gz_image_oiio>"
    GZ_OIIO_MODULE_RELATIVE="${CMAKE_INSTALL_LIBDIR}/gz/$<TARGET_FILE_NAME:gz_image_oiio>"
    GZ_OIIO_MODULE_INSTALLED="${CMAKE_INSTALL_FULL_LIBDIR}/gz/$<TARGET_FILE_NAME:gz_image_oiio>")
add_dependencies(gz_cli_test gzrender gz_import gz_image_oiio gz_seed_example)
gtest_discover_tests(gz_cli_test DISCOVERY_TIMEOUT 60)

# Mesh import through assimp and image files: Gz::io, its own binary (it pays OpenImageIO's
# start-up once, and keeps it out of the unit tests). It reads images back with OpenImageIO and
# checks Gz's list of assimp's extensions against assimp itself, so it links both.
add_executable(gz_io_test assimp_extensions_test.cpp image_write_test.cpp import_warnings_test.cpp
    mesh_io_test.cpp readme_images_test.cpp)
target_include_directories(gz_io_test PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/engine/src)
target_link_libraries(gz_io_test PRIVATE gz_io gz_reference gz_options GTest::gtest GTest::gtest_main
    PkgConfig::OpenImageIO assimp::assimp)
target_compile_definitions(gz_io_test PRIVATE GZ_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    GZ_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    GZ_MISBEHAVE_PATH="$<TARGET_FILE:gz_import_misbehave>")
add_dependencies(gz_io_test gz_import_misbehave)
gtest_discover_tests(gz_io_test DISCOVERY_TIMEOUT 60)

# A stand-in for gz_import that crashes, hangs or replies wrongly on request (loadMesh's side of
# the import process is tested against it).
add_executable(gz_import_misbehave import_misbehave.cpp ${PROJECT_SOURCE_DIR}/engine/src/io/import_process.cpp)
target_include_directories(gz_import_misbehave PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
target_link_libraries(gz_import_misbehave PRIVATE gz_engine gz_options)

# Kernels that the scalar twin and the wide kernels must compute bit for bit live in the
# kernel objects; these tests keep inline code of the AVX2 and AVX-512 builds from leaking out
# of gz::avx2 and gz::avx512.
foreach(isa avx2 avx512)
    add_test(NAME odr_isolation_${isa}
        COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DISA=${isa}
                "-DOBJECTS=$<TARGET_OBJECTS:gz_kernels_${isa}>"
                -P ${CMAKE_CURRENT_SOURCE_DIR}/check_isa_symbols.cmake)
endforeach()

# Not a test: gz_reference_compare SCENE IMAGE... renders a script's frame with the reference
# and tells how far images Gz saved are from it (tests/tools/reference_compare.cpp).
add_executable(gz_reference_compare tools/reference_compare.cpp)
target_include_directories(gz_reference_compare PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
target_link_libraries(gz_reference_compare PRIVATE gz_io gz_reference gz_options
    PkgConfig::OpenImageIO)
