# End-to-end tests of planecast-scan / planecast-import (exit codes, atomic outputs, no PHI).
find_package(DCMTK REQUIRED CONFIG)  # imported targets are directory-scoped
if(PLANECAST_BUILD_TESTS AND TARGET planecast-import AND TARGET planecast-scan)
  planecast_add_test(planecast_dicom_app_tests LABEL fast SOURCES import_app_test.cpp issue18_test.cpp
                     time_points_app_test.cpp ct_perfusion_test.cpp
                     DEPS planecast::dicom planecast::imageio planecast::testing planecast::phantom
                          planecast::volume
                          DCMTK::dcmdata
                          nlohmann_json::nlohmann_json)
  target_include_directories(planecast_dicom_app_tests PRIVATE ${PROJECT_SOURCE_DIR}/libs/dicom/test)
  planecast_test_app(planecast_dicom_app_tests PLANECAST_IMPORT_EXE planecast-import)
  planecast_test_app(planecast_dicom_app_tests PLANECAST_SCAN_EXE planecast-scan)
  if(TARGET planecast-window)
    add_dependencies(planecast_dicom_app_tests planecast-window)
  endif()
endif()

# The 4-D CT perfusion phantom for the import benchmark (docs/dicom.md, issue 31): a test tool.
if(PLANECAST_BUILD_TESTS)
  add_executable(make_perfusion make_perfusion.cpp)
  target_link_libraries(make_perfusion PRIVATE planecast::phantom planecast::core DCMTK::dcmdata
                                               planecast_warnings)
endif()

# The corrupt-data corpus (issue 14 point 2, docs/reliability.md): generated from ../shared/dicom
# under the build tree, every case run through planecast-scan and planecast-import (corrupted
# NRRD/NIfTI/MHA files through planecast-resample) bounded in
# time and address space. Label slow (a few minutes on 2 cores); CI runs every label.
if(PLANECAST_BUILD_TESTS AND TARGET planecast-import AND TARGET planecast-scan)
  planecast_add_test(planecast_corrupt_corpus_tests LABEL slow SOURCES corrupt_corpus_test.cpp
                     DEPS DCMTK::dcmdata)
  add_dependencies(planecast_corrupt_corpus_tests planecast-import planecast-scan planecast-resample)
  # What the corpus found, one fast test each (named after the finding).
  planecast_add_test(planecast_corrupt_findings_tests LABEL fast SOURCES corrupt_findings_test.cpp
                     DEPS planecast::dicom DCMTK::dcmdata)
  target_include_directories(planecast_corrupt_findings_tests PRIVATE
                             ${PROJECT_SOURCE_DIR}/libs/dicom/test)
  planecast_test_app(planecast_corrupt_findings_tests PLANECAST_IMPORT_EXE planecast-import)
endif()

# Repeated warnings grouped into one line (issue 13): a real series with six gaps, through
# planecast-scan, -import and -resample as processes (slow: resamples a 512 x 512 stack).
if(PLANECAST_BUILD_TESTS AND TARGET planecast-import AND TARGET planecast-scan
   AND TARGET planecast-resample)
  planecast_add_test(planecast_warning_groups_tests LABEL slow SOURCES warning_groups_test.cpp
                     DEPS planecast::testing nlohmann_json::nlohmann_json)
  planecast_test_app(planecast_warning_groups_tests PLANECAST_IMPORT_EXE planecast-import)
  planecast_test_app(planecast_warning_groups_tests PLANECAST_SCAN_EXE planecast-scan)
  planecast_test_app(planecast_warning_groups_tests PLANECAST_RESAMPLE_EXE planecast-resample)
  if(TARGET planecast-report)
    planecast_test_app(planecast_warning_groups_tests PLANECAST_REPORT_EXE planecast-report)
  endif()
endif()
