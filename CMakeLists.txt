# planecast: DICOM-aware CT volume toolkit (import, resample, window, render, bench, report).
cmake_minimum_required(VERSION 3.25)
# C is enabled because ITK's HDF5 lookup runs a C try_compile (STYLE §2).
project(planecast VERSION 0.1.0 LANGUAGES C CXX)

option(PLANECAST_BUILD_TESTS "Build the GoogleTest suites" ON)
option(PLANECAST_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(PLANECAST_WERROR "Treat warnings in planecast's own code as errors" OFF)
set(PLANECAST_SANITIZE "" CACHE STRING "Sanitizers, e.g. address;undefined")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# Where the shared real-data set lives (../shared beside the checkout); tests skip if absent.
set(PLANECAST_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "shared/ test data")

include(cmake/planecast_module.cmake)

if(PLANECAST_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(PLANECAST_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
find_package(PkgConfig REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

add_subdirectory(libs)
include(cmake/planecast_module_graph.cmake)
planecast_write_module_graph()
add_subdirectory(apps)
add_subdirectory(testing)
