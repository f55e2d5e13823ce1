# End-to-end cohort tests (issue 16): phantom studies written with planecast::dicom, the
# planecast-cohort and planecast-report binaries run as processes; a single-node Slurm cluster
# (munged, slurmctld, slurmd on 127.0.0.1) started by the fixture; headless Chromium. Label slow.
planecast_add_test(planecast_cohort_e2e_tests LABEL slow
  SOURCES cohort_e2e_test.cpp slurm_e2e_test.cpp slurm_fault_test.cpp
  DEPS planecast::testing planecast::dicom planecast::dicom_write planecast::phantom planecast::core nlohmann_json::nlohmann_json)
add_dependencies(planecast_cohort_e2e_tests planecast-cohort planecast-report)
