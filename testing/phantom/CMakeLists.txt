# Cross-tool tests of planecast-phantom: the app's error handling and determinism (fast), and
# the written studies against dciodvfy and dcm2niix (slow; skipped when the tools are absent).
planecast_add_test(planecast_phantom_cli_tests LABEL fast SOURCES phantom_cli_test.cpp
                   DEPS planecast::core nlohmann_json::nlohmann_json)
add_dependencies(planecast_phantom_cli_tests planecast-phantom)
planecast_add_test(planecast_phantom_tools_tests LABEL slow SOURCES phantom_tools_test.cpp
                   DEPS planecast::phantom planecast::core)
add_dependencies(planecast_phantom_tools_tests planecast-phantom)
