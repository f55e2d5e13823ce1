# planecast::dicom — the only library that includes DCMTK: scanning, series assembly and
# decoding (scan_*.cpp, read_*.cpp) and the derived objects (write_derived_*.cpp).
# planecast::dicom_write — the synthetic-study writer (write_study.cpp, write_common.cpp,
# write_enhanced.cpp, write_extras.cpp): the one part that needs the phantom, so the readers
# carry no phantom (issue 13).
find_package(DCMTK REQUIRED CONFIG)
set(_dicom_write_sources write_common.cpp write_enhanced.cpp write_extras.cpp write_study.cpp)
list(TRANSFORM _dicom_write_sources PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/src/)
file(GLOB _dicom_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM _dicom_sources ${_dicom_write_sources})
file(GLOB _dicom_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/*_test.cpp)
file(GLOB _dicom_slow_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/slow/*_test.cpp)
# JPEG 2000 through OpenJPEG: DCMTK's free edition has no J2K codec (issue 3).
pkg_check_modules(OPENJP2 REQUIRED IMPORTED_TARGET libopenjp2)
set(_dicom_dcmtk DCMTK::dcmdata DCMTK::dcmimgle DCMTK::dcmimage DCMTK::dcmjpeg DCMTK::dcmjpls
                 DCMTK::dcmsr DCMTK::ofstd)
planecast_add_module(dicom
  SOURCES ${_dicom_sources}
  DEPS planecast::core
  PRIVATE_DEPS ${_dicom_dcmtk} nlohmann_json::nlohmann_json PkgConfig::OPENJP2
  TEST_SOURCES ${_dicom_tests}
  SLOW_TEST_SOURCES ${_dicom_slow_tests}
  TEST_DEPS planecast::dicom_write planecast::phantom ${_dicom_dcmtk} nlohmann_json::nlohmann_json)
planecast_add_module(dicom_write
  SOURCES ${_dicom_write_sources}
  DEPS planecast::core planecast::phantom
  PRIVATE_DEPS planecast::dicom ${_dicom_dcmtk})
