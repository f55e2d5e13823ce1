# planecast::metrics — image error metrics (SPEC §7); no I/O, no third-party dependency.
planecast_add_module(metrics
  SOURCES src/metrics.cpp
  DEPS planecast::core
  TEST_SOURCES test/metrics_test.cpp)
