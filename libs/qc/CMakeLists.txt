# planecast::qc — per-series quality and clinical measures (issue 30): the body mask and its
# masked copy, image quality (noise, NPS, HU checks, truncation, metal, table) and coronary
# calcium scoring. Pure C++ on core volumes: no third-party library.
file(GLOB _qc_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/*_test.cpp)
planecast_add_module(qc
  SOURCES src/body_mask.cpp src/image_quality.cpp src/nps.cpp src/calcium.cpp
          src/calcium_image.cpp
  DEPS planecast::core
  TEST_SOURCES ${_qc_tests})
