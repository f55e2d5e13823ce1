# planecast::cohort — a cohort as one task per study (issue 16, SPEC §11): plan, a bounded local
# process pool or a Slurm job array (sbatch, squeue), resume by content key, the cohort summary.
planecast_add_module(cohort
  SOURCES src/plan.cpp src/task.cpp src/run.cpp src/summary.cpp src/util.cpp src/slurm.cpp
          src/qc_columns.cpp
  DEPS planecast::core
  PRIVATE_DEPS planecast::dicom planecast::report nlohmann_json::nlohmann_json
  TEST_SOURCES test/slurm_output_test.cpp test/resume_summary_test.cpp
  TEST_DEPS nlohmann_json::nlohmann_json)
if(TARGET planecast_cohort_tests)
  # The unit tests read the Slurm outputs through the library's internal header
  target_include_directories(planecast_cohort_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
endif()
