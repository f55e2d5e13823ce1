# End-to-end tests of planecast-render: bad input (fast) and images/determinism (slow: each run
# of the app loads ITK and OpenImageIO, about a second here).
if(TARGET planecast-render AND TARGET planecast_volume)
  planecast_add_test(planecast_render_app_tests LABEL fast SOURCES render_app_test.cpp
                     DEPS planecast::testing planecast::volume planecast::imageio planecast::core nlohmann_json::nlohmann_json)
  add_dependencies(planecast_render_app_tests planecast-render)
  planecast_add_test(planecast_render_app_slow_tests LABEL slow SOURCES render_app_slow_test.cpp
                     DEPS planecast::testing planecast::volume planecast::imageio planecast::core nlohmann_json::nlohmann_json)
  add_dependencies(planecast_render_app_slow_tests planecast-render planecast-import
                   planecast-resample)
endif()

# Golden images (issue 13 point 4): both samplers, every mode, 64 × 64 linear float EXR in
# testing/render/goldens/, max |Δ| 1e-5. `cmake --build BUILD --target update-goldens` rewrites
# them after an intended change of the image (review and commit the files).
if(TARGET planecast_render AND TARGET planecast_imageio)
  planecast_add_test(planecast_render_golden_tests LABEL fast SOURCES golden_test.cpp
                     DEPS planecast::render planecast::phantom planecast::imageio planecast::core)
  add_custom_target(update-goldens
    COMMAND ${CMAKE_COMMAND} -E env PLANECAST_UPDATE_GOLDENS=1
            $<TARGET_FILE:planecast_render_golden_tests>
    DEPENDS planecast_render_golden_tests
    COMMENT "Rewriting testing/render/goldens/*.exr from this build's renderer"
    VERBATIM)
endif()
