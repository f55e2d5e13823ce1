# planecast-window end to end: bad-input handling on a generated volume (fast) and peer equality
# with DCMTK's dcm2pnm on the shared CT series (slow: imports every series several times).
if(PLANECAST_BUILD_TESTS AND TARGET planecast-window)
  planecast_add_test(planecast_window_app_tests LABEL fast SOURCES window_app_test.cpp
                     DEPS planecast::imageio planecast::volume)
  add_dependencies(planecast_window_app_tests planecast-window)
  planecast_add_test(planecast_window_peer_tests LABEL slow SOURCES peer_dcm2pnm_test.cpp peer_acquired_test.cpp
                     DEPS planecast::testing planecast::imageio planecast::dicom planecast::dicom_write)
  add_dependencies(planecast_window_peer_tests planecast-window)
endif()
