# planecast::report — the study report (issue 8): the whole chain in one call, written as a
# self-contained HTML page (string building only), printed to PDF by headless Chromium.
planecast_add_module(report
  SOURCES src/html.cpp src/region.cpp src/page.cpp src/report.cpp src/output_folder.cpp
          src/sidecar.cpp src/pdf.cpp
          src/options.cpp src/qc_section.cpp src/quality.cpp
  DEPS planecast::core
  PRIVATE_DEPS planecast::dicom planecast::volume planecast::window planecast::imageio
               planecast::render planecast::scene planecast::metrics planecast::bench planecast::qc
               nlohmann_json::nlohmann_json
  TEST_SOURCES test/html_test.cpp test/region_test.cpp
               test/options_test.cpp)

# Library versions known at configure time (libs/volume and libs/imageio have no getter): read
# from ITK's package version file and pkg-config, never by including their headers here.
set(_report_itk "")
if(ITK_DIR AND EXISTS "${ITK_DIR}/ITKConfigVersion.cmake")
  file(STRINGS "${ITK_DIR}/ITKConfigVersion.cmake" _itk_line REGEX "set\\(PACKAGE_VERSION ")
  string(REGEX REPLACE ".*\"([^\"]*)\".*" "\\1" _report_itk "${_itk_line}")
endif()
pkg_check_modules(PLANECAST_REPORT_OIIO QUIET OpenImageIO)
set_source_files_properties(src/page.cpp PROPERTIES COMPILE_DEFINITIONS
  "PLANECAST_REPORT_VERSION=\"${PROJECT_VERSION}\";PLANECAST_REPORT_ITK_VERSION=\"${_report_itk}\";PLANECAST_REPORT_OIIO_VERSION=\"${PLANECAST_REPORT_OIIO_VERSION}\"")
