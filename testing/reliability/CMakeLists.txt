# Reliability campaign (issue 14). Crash safety (point 3): SIGKILL during the apps, full disk and
# read-only output folders (tmpfs, root only, else skipped). About a minute on small inputs:
# label slow (scripts/test.sh runs every label on the Release tree).
if(TARGET planecast-report AND TARGET planecast-bench)
  planecast_add_test(planecast_crash_safety_tests LABEL slow SOURCES crash_safety_test.cpp
                     DEPS planecast::testing planecast::volume planecast::phantom planecast::dicom planecast::dicom_write planecast::core
                          nlohmann_json::nlohmann_json)
  add_dependencies(planecast_crash_safety_tests planecast-import planecast-resample
                   planecast-window planecast-render planecast-bench planecast-report
                   planecast-phantom planecast-cohort planecast-listen planecast-scan)
endif()

# PHI everywhere (issue 14 point 5): the canary study through every app, format and log;
# derived DICOM with and without --deidentify. Runs reports with Chromium: label slow.
find_package(DCMTK REQUIRED CONFIG)  # imported targets are directory-scoped
if(TARGET planecast-report AND TARGET planecast-cohort)
  planecast_add_test(planecast_phi_canary_tests LABEL slow SOURCES phi_canary_test.cpp
                     DEPS planecast::testing planecast::volume planecast::phantom planecast::dicom planecast::dicom_write planecast::imageio
                          planecast::core DCMTK::dcmdata nlohmann_json::nlohmann_json)
  add_dependencies(planecast_phi_canary_tests planecast-import planecast-resample
                   planecast-window planecast-render planecast-bench planecast-report
                   planecast-cohort planecast-scan)
  if(TARGET planecast_python)
    add_dependencies(planecast_phi_canary_tests planecast_python)
  endif()
endif()
