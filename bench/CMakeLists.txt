add_executable(gz_bench shade_bench.cpp)
target_link_libraries(gz_bench PRIVATE gz_engine gz_options benchmark::benchmark benchmark::benchmark_main)
