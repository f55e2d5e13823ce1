# planecast::volume — the only library that includes ITK, and only in its sources (GCC only):
# volume file IO (volume_io*.cpp) and resampling to a gridded volume (resample*.cpp).
find_package(ITK 5.2 REQUIRED)
file(GLOB _volume_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
file(GLOB _volume_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/*_test.cpp)
file(GLOB _volume_slow_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/slow/*_test.cpp)
planecast_add_module(volume
  SOURCES ${_volume_sources}
  DEPS planecast::core planecast::dicom
  PRIVATE_DEPS ${ITK_LIBRARIES}
  TEST_SOURCES ${_volume_tests}
  SLOW_TEST_SOURCES ${_volume_slow_tests}
  TEST_DEPS planecast::phantom planecast::testing)
target_include_directories(planecast_volume SYSTEM PRIVATE ${ITK_INCLUDE_DIRS})
# ITK translation units: -O2 (not -O3) keeps their compile time down; ITK code is not the hot path.
file(GLOB _volume_itk_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*_itk.cpp)
set_source_files_properties(${_volume_itk_sources} PROPERTIES COMPILE_OPTIONS "-O2")
target_link_libraries(planecast_volume PRIVATE nlohmann_json::nlohmann_json)
if(PLANECAST_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
