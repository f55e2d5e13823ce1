# End-to-end tests of planecast-render: bad input (fast) and images/determinism (slow: each run
# of the app loads ITK and OpenImageIO, about a second here).
if(TARGET planecast-render AND TARGET planecast_volume)
  planecast_add_test(planecast_render_app_tests LABEL fast SOURCES render_app_test.cpp
                     DEPS planecast::volume planecast::imageio planecast::core nlohmann_json::nlohmann_json)
  add_dependencies(planecast_render_app_tests planecast-render)
  planecast_add_test(planecast_render_app_slow_tests LABEL slow SOURCES render_app_slow_test.cpp
                     DEPS planecast::volume planecast::imageio planecast::core nlohmann_json::nlohmann_json)
  add_dependencies(planecast_render_app_slow_tests planecast-render planecast-import
                   planecast-resample)
endif()
