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

# The `planecast` Python module (python/, docs/python.md): pybind11 from Debian, built for
# Debian's own interpreter (whose numpy/pytest/nibabel packages the tests use), not whichever
# python3 comes first on PATH. Its libraries are then compiled position-independent.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the planecast module")
endif()
set(PYBIND11_FINDPYTHON ON)
# pybind11_add_module links with -flto unless CMAKE_INTERPROCEDURAL_OPTIMIZATION is defined: a
# serial LTO link that ccache cannot cache, over the module's glue only (the libraries it wraps
# are not LTO objects). Off unless asked for (-DCMAKE_INTERPROCEDURAL_OPTIMIZATION=ON: everywhere).
if(NOT DEFINED CMAKE_INTERPROCEDURAL_OPTIMIZATION)
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
endif()
find_package(pybind11 2.6 CONFIG QUIET)
set(_pc_python_default OFF)
if(pybind11_FOUND AND Python_FOUND)
  set(_pc_python_default ON)
endif()
option(PLANECAST_BUILD_PYTHON "Build the planecast Python module (needs pybind11)" ${_pc_python_default})
if(PLANECAST_BUILD_PYTHON)
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "PLANECAST_BUILD_PYTHON=ON needs pybind11 (Debian: pybind11-dev python3-dev)")
  endif()
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

add_subdirectory(libs)
include(cmake/planecast_module_graph.cmake)
planecast_write_module_graph()
add_subdirectory(apps)
add_subdirectory(testing)
if(PLANECAST_BUILD_PYTHON)
  add_subdirectory(python)
endif()
