# Cross-module and end-to-end tests: apps run as a chain on generated data.
file(GLOB _pc_testing_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS _pc_testing_dirs)
  # Without tests only the fuzz targets and the shared fixtures (planecast_testing, which the
  # resample benchmark uses too) remain (scripts/fuzz.sh).
  if(NOT PLANECAST_BUILD_TESTS AND NOT dir MATCHES "/(fuzz|common)$")
    continue()
  endif()
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
