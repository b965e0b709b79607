# Micro-benchmarks: the shading kernel, the vertex stage, setup + raster by triangle size; and
# whole frames of the scenes below, without image I/O (frame_bench.cpp).
add_executable(gz_bench shade_bench.cpp pipeline_bench.cpp load_bench.cpp frame_bench.cpp)
target_compile_definitions(gz_bench PRIVATE GZ_BENCH_SCENES="${CMAKE_CURRENT_BINARY_DIR}/scenes")
target_include_directories(gz_bench PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/engine/src)
target_link_libraries(gz_bench PRIVATE gz_engine gz_options benchmark::benchmark
    benchmark::benchmark_main)

# Whole-frame scenes: the scripts in bench/scenes/ draw meshes that are generated at build time
# (the 500k-triangle sphere is 117 MB as text), so the runnable copies live in the build tree.
add_executable(gz_mesh_gen mesh_gen.cpp)
target_link_libraries(gz_mesh_gen PRIVATE gz_options)
set(_scenes ${CMAKE_CURRENT_BINARY_DIR}/scenes)
file(GLOB _scene_scripts CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scenes/*.scene)
set(_scene_outputs "")
foreach(s ${_scene_scripts})
    get_filename_component(name ${s} NAME)
    configure_file(${s} ${_scenes}/${name} COPYONLY)
endforeach()
configure_file(${PROJECT_SOURCE_DIR}/data/teapot.tris ${_scenes}/teapot.tris COPYONLY)
foreach(tris 8000 500000)
    add_custom_command(OUTPUT ${_scenes}/sphere_${tris}.tris
        COMMAND gz_mesh_gen sphere ${tris} ${_scenes}/sphere_${tris}.tris
        DEPENDS gz_mesh_gen VERBATIM)
    list(APPEND _scene_outputs ${_scenes}/sphere_${tris}.tris)
endforeach()
add_custom_target(gz_bench_scenes ALL DEPENDS ${_scene_outputs})
add_dependencies(gz_bench gz_bench_scenes)
add_subdirectory(llvmpipe)
