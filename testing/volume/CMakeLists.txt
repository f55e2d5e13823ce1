# Resampling against the acquired slices' own geometry (issue 4): in-process sheared stacks (fast);
# DICOM chains (phantom scenes written and imported, real series in shared/; slow: DICOM IO and
# the phantom per voxel take a minute under ASan) when planecast::dicom exists.
planecast_add_test(planecast_volume_truth_tests LABEL fast
  SOURCES resample_truth_test.cpp
  DEPS planecast::volume planecast::phantom planecast::testing)
target_include_directories(planecast_volume_truth_tests PRIVATE ${PROJECT_SOURCE_DIR}/libs/volume/test)
if(TARGET planecast_dicom)
  planecast_add_test(planecast_volume_dicom_tests LABEL slow
    SOURCES import_resample_test.cpp
    DEPS planecast::volume planecast::phantom planecast::dicom planecast::dicom_write
         planecast::testing)
endif()
# planecast-resample's bad-input contract (issue 4, acceptance 4), run as a process.
if(TARGET planecast-resample)
  planecast_add_test(planecast_volume_app_tests LABEL fast
    SOURCES resample_app_test.cpp
    DEPS planecast::volume planecast::testing nlohmann_json::nlohmann_json)
  add_dependencies(planecast_volume_app_tests planecast-resample)
endif()
# The documented two-step chain import → file → resample, as processes (issue 11 point 1).
if(TARGET planecast_dicom AND TARGET planecast-import AND TARGET planecast-resample)
  planecast_add_test(planecast_volume_file_chain_tests LABEL slow
    SOURCES file_chain_test.cpp
    DEPS planecast::volume planecast::phantom planecast::dicom planecast::dicom_write
         planecast::testing nlohmann_json::nlohmann_json)
  planecast_test_app(planecast_volume_file_chain_tests PLANECAST_IMPORT_EXE planecast-import)
  planecast_test_app(planecast_volume_file_chain_tests PLANECAST_RESAMPLE_EXE planecast-resample)
endif()
