# planecast::dicom — the only library that includes DCMTK: scanning, series assembly and
# decoding (scan_*.cpp, read_*.cpp) and the synthetic-study writer (write_*.cpp).
find_package(DCMTK REQUIRED CONFIG)
file(GLOB _dicom_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
file(GLOB _dicom_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/*_test.cpp)
file(GLOB _dicom_slow_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/slow/*_test.cpp)
# JPEG 2000 through OpenJPEG: DCMTK's free edition has no J2K codec (issue 3).
pkg_check_modules(OPENJP2 REQUIRED IMPORTED_TARGET libopenjp2)
set(_dicom_dcmtk DCMTK::dcmdata DCMTK::dcmimgle DCMTK::dcmimage DCMTK::dcmjpeg DCMTK::dcmjpls
                 DCMTK::dcmsr DCMTK::ofstd)
planecast_add_module(dicom
  SOURCES ${_dicom_sources}
  DEPS planecast::core planecast::phantom
  PRIVATE_DEPS ${_dicom_dcmtk} nlohmann_json::nlohmann_json PkgConfig::OPENJP2
  TEST_SOURCES ${_dicom_tests}
  SLOW_TEST_SOURCES ${_dicom_slow_tests}
  TEST_DEPS ${_dicom_dcmtk} nlohmann_json::nlohmann_json)
