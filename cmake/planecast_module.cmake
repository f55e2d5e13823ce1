# Helpers that keep every library and app declared the same way (STYLE §3.2).

# Warnings for our own code only; third-party headers come in as SYSTEM includes.
add_library(planecast_warnings INTERFACE)
target_compile_options(planecast_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                                                    $<$<BOOL:${PLANECAST_WERROR}>:-Werror>)
# GCC 12 reports false -Wmaybe-uninitialized inside libstdc++ (<regex>, std::function) once
# sanitizer instrumentation is on; the Release build keeps the warning.
if(PLANECAST_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(planecast_warnings INTERFACE -Wno-maybe-uninitialized)
endif()

# Sanitizers apply to every target that links planecast_options (all of ours).
add_library(planecast_options INTERFACE)
if(PLANECAST_SANITIZE)
  string(REPLACE ";" "," _pc_san "${PLANECAST_SANITIZE}")
  target_compile_options(planecast_options INTERFACE -fsanitize=${_pc_san} -fno-omit-frame-pointer
                                                     -fno-sanitize-recover=all)
  target_link_options(planecast_options INTERFACE -fsanitize=${_pc_san})
endif()

# planecast_add_module(name SOURCES ... DEPS ... PRIVATE_DEPS ... TEST_SOURCES ... TEST_DEPS ...
#                      [SLOW_TEST_SOURCES ...])
# Tests from TEST_SOURCES carry the ctest label "fast" (run under the sanitizers too);
# SLOW_TEST_SOURCES build a second binary labelled "slow".
function(planecast_add_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS;PRIVATE_DEPS;TEST_SOURCES;TEST_DEPS;SLOW_TEST_SOURCES"
                        ${ARGN})
  add_library(planecast_${name} STATIC ${M_SOURCES})
  add_library(planecast::${name} ALIAS planecast_${name})
  target_include_directories(planecast_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                               PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_features(planecast_${name} PUBLIC cxx_std_20)
  target_link_libraries(planecast_${name} PUBLIC ${M_DEPS} planecast_options
                                          PRIVATE ${M_PRIVATE_DEPS} planecast_warnings)
  if(PLANECAST_BUILD_TESTS AND M_TEST_SOURCES)
    planecast_add_test(planecast_${name}_tests LABEL fast SOURCES ${M_TEST_SOURCES}
                       DEPS planecast::${name} ${M_TEST_DEPS})
  endif()
  if(PLANECAST_BUILD_TESTS AND M_SLOW_TEST_SOURCES)
    planecast_add_test(planecast_${name}_slow_tests LABEL slow SOURCES ${M_SLOW_TEST_SOURCES}
                       DEPS planecast::${name} ${M_TEST_DEPS})
  endif()
endfunction()

# planecast_add_test(target LABEL fast|slow SOURCES ... DEPS ...): one gtest binary whose
# TEST()s are discovered one by one into ctest.
# With PLANECAST_BUILD_SLOW_TESTS=OFF (the sanitizer tree of scripts/test.sh, which runs only
# label fast) a slow binary is still declared, so add_dependencies() and the like on it work,
# but it is left out of `all` and registers no test.
option(PLANECAST_BUILD_SLOW_TESTS "Build and register the tests labelled slow" ON)
function(planecast_add_test target)
  cmake_parse_arguments(T "" "LABEL" "SOURCES;DEPS" ${ARGN})
  set(_pc_skip OFF)
  if(T_LABEL STREQUAL "slow" AND NOT PLANECAST_BUILD_SLOW_TESTS)
    set(_pc_skip ON)
  endif()
  if(_pc_skip)
    add_executable(${target} EXCLUDE_FROM_ALL ${T_SOURCES})
  else()
    add_executable(${target} ${T_SOURCES})
  endif()
  target_link_libraries(${target} PRIVATE ${T_DEPS} GTest::gtest_main planecast_warnings
                                          planecast_options)
  # PLANECAST_SOURCE_DIR / _SHARED_DIR / _BINARY_DIR come from one generated file per build tree
  # (cmake/planecast_test_paths.hpp says why), not from -D flags.
  if(NOT TARGET planecast_test_paths)
    configure_file(${PROJECT_SOURCE_DIR}/cmake/planecast_test_paths.cpp.in
                   ${PROJECT_BINARY_DIR}/planecast_test_paths.cpp @ONLY)
    add_library(planecast_test_paths STATIC ${PROJECT_BINARY_DIR}/planecast_test_paths.cpp)
    target_compile_options(planecast_test_paths INTERFACE
                           -include ${PROJECT_SOURCE_DIR}/cmake/planecast_test_paths.hpp)
  endif()
  target_link_libraries(${target} PRIVATE planecast_test_paths)
  if(_pc_skip)
    return()
  endif()
  gtest_discover_tests(${target} PROPERTIES LABELS ${T_LABEL} DISCOVERY_TIMEOUT 60
                       WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endfunction()

# planecast_add_app(planecast-step SOURCES ... DEPS ...): one small executable per workflow step.
function(planecast_add_app name)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE ${A_DEPS} planecast::app planecast_warnings
                                        planecast_options)
endfunction()

# planecast_test_app(target MACRO app): MACRO is the path of the app `app` (built first), as a
# std::string made at run time from PLANECAST_BINARY_DIR: an absolute path in the compile flags
# would make the test's objects a compiler-cache miss in every fresh clone (see
# cmake/planecast_test_paths.hpp). Apps are in BUILD/bin (CMAKE_RUNTIME_OUTPUT_DIRECTORY).
function(planecast_test_app target macro app)
  target_compile_definitions(${target} PRIVATE
    "${macro}=(std::string(PLANECAST_BINARY_DIR).append(\"/bin/${app}\"))")
  add_dependencies(${target} ${app})
endfunction()
