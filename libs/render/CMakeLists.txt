# planecast::render — ray casting with the trilinear and plane-based samplers (SPEC §6). No I/O,
# no third-party dependency; core for volumes and threads, window for the transfer functions.
file(GLOB _render_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/*_test.cpp)
planecast_add_module(render
  SOURCES src/camera.cpp src/names.cpp src/prepare.cpp src/render.cpp src/render_trilinear.cpp src/render_plane.cpp
          src/render_crossings.cpp src/render_knots.cpp src/render_tricubic.cpp src/render_preint.cpp src/preintegrate.cpp
  DEPS planecast::core planecast::window
  TEST_SOURCES ${_render_tests}
  TEST_DEPS planecast::phantom planecast::testing)
# Goldens and determinism must not depend on the compiler fusing multiply-adds (STYLE §3.2).
target_compile_options(planecast_render PRIVATE -ffp-contract=off)
if(PLANECAST_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
