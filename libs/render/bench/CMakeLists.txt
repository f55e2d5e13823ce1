# planecast_bench_render: Google Benchmark of the two samplers on the paper's workloads (SPEC §8).
# Not a ctest gate; docs/render.md has the command and the measured numbers.
add_executable(planecast_bench_render render_bench.cpp)
target_link_libraries(planecast_bench_render PRIVATE planecast::render planecast::phantom
                      benchmark::benchmark planecast_warnings planecast_options)

# The same renderer with no effect code at all (clip, jitter, skipping, shading, gradient opacity,
# early termination compiled out), and the bench linked to it: the baseline for "an effect a scene
# does not declare costs nothing" (compare its brute-force rows with planecast_bench_render's).
add_library(planecast_render_noeffects STATIC ../src/camera.cpp ../src/names.cpp ../src/prepare.cpp ../src/render.cpp
            ../src/render_trilinear.cpp ../src/render_plane.cpp ../src/render_crossings.cpp
            ../src/render_knots.cpp ../src/render_tricubic.cpp ../src/render_preint.cpp ../src/preintegrate.cpp)
target_include_directories(planecast_render_noeffects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../include)
target_compile_definitions(planecast_render_noeffects PUBLIC PLANECAST_RENDER_NO_EFFECTS)
target_compile_options(planecast_render_noeffects PRIVATE -ffp-contract=off)
target_link_libraries(planecast_render_noeffects PUBLIC planecast::core planecast::window
                      planecast_options PRIVATE planecast_warnings)
add_executable(planecast_bench_render_noeffects render_bench.cpp)
target_link_libraries(planecast_bench_render_noeffects PRIVATE planecast_render_noeffects
                      planecast::phantom benchmark::benchmark planecast_warnings planecast_options)

# planecast_bench_render_kernel: one crossing against one trilinear sample, brute-force head MIP
# on one thread, per CPU second, plus the machine's read bandwidth and gather throughput (the
# roofline of docs/render.md).
add_executable(planecast_bench_render_kernel kernel_bench.cpp)
target_link_libraries(planecast_bench_render_kernel PRIVATE planecast::render planecast::phantom
                      benchmark::benchmark planecast_warnings planecast_options)
