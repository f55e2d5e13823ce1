# planecast::window — HU windowing (DICOM VOI LUT functions, presets), MPR planes through a
# gridded volume, volume-rendering transfer functions. No I/O: parsers take strings.
planecast_add_module(window
  SOURCES src/transfer.cpp src/transfer_presets.cpp src/voi.cpp src/presets.cpp src/mpr.cpp
          src/file_window.cpp src/request.cpp
  DEPS planecast::core
  PRIVATE_DEPS nlohmann_json::nlohmann_json
  TEST_SOURCES test/transfer_test.cpp test/voi_test.cpp test/presets_test.cpp test/mpr_test.cpp
               test/request_test.cpp
  TEST_DEPS nlohmann_json::nlohmann_json)

# Windowing throughput on the head-paper volume vs memcpy bandwidth (docs/window.md).
if(PLANECAST_BUILD_BENCHMARKS)
  add_executable(planecast_window_bench bench/window_bench.cpp)
  target_link_libraries(planecast_window_bench PRIVATE planecast::window benchmark::benchmark
                                                       planecast_warnings planecast_options)
endif()
