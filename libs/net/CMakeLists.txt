# planecast::net — DICOM networking (SPEC §12): DCMTK dcmnet (DIMSE) and libcurl (DICOMweb),
# both private. The slow tests run a real Orthanc on 127.0.0.1 (docs/net.md).
find_package(DCMTK REQUIRED CONFIG)
find_package(CURL REQUIRED)
find_package(Threads REQUIRED)
file(GLOB _net_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
file(GLOB _net_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/*_test.cpp)
file(GLOB _net_slow_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/slow/*_test.cpp)
set(_net_dcmtk DCMTK::dcmtls DCMTK::dcmnet DCMTK::dcmdata DCMTK::oflog DCMTK::ofstd)
planecast_add_module(net
  SOURCES ${_net_sources}
  DEPS planecast::core
  PRIVATE_DEPS ${_net_dcmtk} CURL::libcurl nlohmann_json::nlohmann_json Threads::Threads
  TEST_SOURCES ${_net_tests}
  SLOW_TEST_SOURCES ${_net_slow_tests}
  TEST_DEPS ${_net_dcmtk} CURL::libcurl nlohmann_json::nlohmann_json Threads::Threads)
if(PLANECAST_BUILD_TESTS)
  # The tests run the apps (planecast-report for --send and --on-study).
  add_dependencies(planecast_net_tests planecast-fetch planecast-listen)
  if(TARGET planecast_net_slow_tests)
    add_dependencies(planecast_net_slow_tests planecast-fetch planecast-listen planecast-report)
  endif()
endif()
