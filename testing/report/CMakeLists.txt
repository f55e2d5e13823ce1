# End-to-end report tests (issue 8): phantom studies written with planecast::dicom, the
# planecast-report binary run as a process (its logs are checked for PHI), headless Chromium,
# pdftotext, dciodvfy and dcmdump. All heavy: label slow.
planecast_add_test(planecast_report_e2e_tests LABEL slow
  SOURCES report_e2e_test.cpp
  DEPS planecast::testing planecast::dicom planecast::dicom_write planecast::phantom planecast::core nlohmann_json::nlohmann_json)
add_dependencies(planecast_report_e2e_tests planecast-report planecast-scan planecast-import)

# Output-folder safety, interrupted runs, flags checked first, MR handling (issue 19): each test
# runs planecast-report as a process on a small phantom (a few seconds each): label slow.
planecast_add_test(planecast_report_safety_tests LABEL slow
  SOURCES report_safety_test.cpp
  DEPS planecast::testing planecast::dicom planecast::dicom_write planecast::phantom planecast::core)
add_dependencies(planecast_report_safety_tests planecast-report)

# --pdf into hostile folder names runs nothing but Chromium; failing Chromium described; no
# empty scenes/ (issue 25). Several report runs and headless Chromium: label slow.
planecast_add_test(planecast_report_pdf_tests LABEL slow
  SOURCES report_pdf_test.cpp
  DEPS planecast::testing planecast::dicom planecast::dicom_write planecast::phantom planecast::core)
add_dependencies(planecast_report_pdf_tests planecast-report)
