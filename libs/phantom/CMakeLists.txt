# planecast::phantom — analytic head and heart phantoms (ground truth) and phantom scene files.
file(GLOB _phantom_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
file(GLOB _phantom_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/*_test.cpp)
planecast_add_module(phantom
  SOURCES ${_phantom_sources}
  DEPS planecast::core
  PRIVATE_DEPS nlohmann_json::nlohmann_json
  TEST_SOURCES ${_phantom_tests})
