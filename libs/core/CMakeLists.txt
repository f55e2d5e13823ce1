# planecast::core — geometry, volume type, errors, checks, the process runner; standard library only.
find_package(Threads REQUIRED)
planecast_add_module(core
  SOURCES src/geometry.cpp src/check.cpp src/volume.cpp src/atomic_file.cpp src/progress.cpp
          src/parallel.cpp src/output_paths.cpp src/statistics.cpp src/text.cpp src/process.cpp
  DEPS Threads::Threads
  TEST_SOURCES test/geometry_test.cpp test/volume_test.cpp test/atomic_file_test.cpp
               test/parallel_test.cpp test/output_paths_test.cpp test/statistics_test.cpp
               test/text_hash_test.cpp test/process_test.cpp)
