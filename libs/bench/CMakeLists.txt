# planecast::bench — the benchmark sweep of planecast-bench: timing, error against the SPEC §7
# reference and the analytic truth, equal-error speed-up, cached points, CSV/JSON and gnuplot.
planecast_add_module(bench
  SOURCES src/sweep.cpp src/speedup.cpp src/cache.cpp src/outputs.cpp
          src/options.cpp
  DEPS planecast::render planecast::metrics planecast::phantom planecast::core
  PRIVATE_DEPS planecast::scene planecast::volume planecast::imageio nlohmann_json::nlohmann_json
  TEST_SOURCES test/speedup_test.cpp test/cache_test.cpp
               test/options_test.cpp
  TEST_DEPS nlohmann_json::nlohmann_json)
if(TARGET planecast_bench_tests)
  target_include_directories(planecast_bench_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
endif()

# Cached points are keyed by the build: version, compiler, build type and git describe at
# configure time (docs/bench.md).
find_package(Git QUIET)
set(_bench_git "no-git")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --tags
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE _bench_git
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE _bench_git_rc)
  if(NOT _bench_git_rc EQUAL 0)
    set(_bench_git "no-git")
  endif()
endif()
set(_bench_id "planecast ${PROJECT_VERSION} ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} ${CMAKE_BUILD_TYPE} git:${_bench_git}")
set_source_files_properties(src/sweep.cpp PROPERTIES COMPILE_DEFINITIONS
                            "PLANECAST_BENCH_BUILD_ID=\"${_bench_id}\"")
