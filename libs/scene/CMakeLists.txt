# planecast::scene — the render-scene JSON format, parsed strictly into render settings.
planecast_add_module(scene
  SOURCES src/scene.cpp src/overrides.cpp src/render_stats.cpp
  DEPS planecast::render planecast::window planecast::core
  PRIVATE_DEPS nlohmann_json::nlohmann_json
  TEST_SOURCES test/scene_test.cpp
               test/render_stats_test.cpp)
