# planecast_bench_render: Google Benchmark of the two samplers on the paper's workloads (SPEC §8).
# Not a ctest gate; docs/render.md has the command and the measured numbers.
add_executable(planecast_bench_render render_bench.cpp)
target_link_libraries(planecast_bench_render PRIVATE planecast::render planecast::phantom
                      benchmark::benchmark planecast_warnings planecast_options)
