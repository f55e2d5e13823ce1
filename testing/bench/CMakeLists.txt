# End-to-end tests of planecast-bench on a tiny phantom volume: outputs, cache, resume, bad input.
if(TARGET planecast-bench AND TARGET planecast_volume)
  planecast_add_test(planecast_bench_app_tests LABEL fast SOURCES bench_app_test.cpp
                     DEPS planecast::testing planecast::bench planecast::volume planecast::phantom planecast::dicom planecast::dicom_write planecast::core
                          nlohmann_json::nlohmann_json)
  add_dependencies(planecast_bench_app_tests planecast-bench)
endif()
