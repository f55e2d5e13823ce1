# Project hygiene as tests: third-party headers stay private, code is clang-formatted.
add_test(NAME hygiene.PublicHeadersIncludeNoThirdPartyLibrary
         COMMAND sh -c "! grep -rnE '#include *[<\"](itk|dcmtk/|OpenImageIO/|CLI/|nlohmann/|curl/)' libs/*/include"
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(hygiene.PublicHeadersIncludeNoThirdPartyLibrary PROPERTIES LABELS fast)

find_program(CLANG_FORMAT NAMES clang-format clang-format-14)
if(CLANG_FORMAT)
  add_test(NAME hygiene.SourcesAreClangFormatted
           COMMAND sh -c "find libs apps testing data-synthetic python -name '*.cpp' -o -name '*.hpp' | xargs ${CLANG_FORMAT} --dry-run --Werror"
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(hygiene.SourcesAreClangFormatted PROPERTIES LABELS fast)
endif()

# docs/architecture.md's module table is the build's library graph (cmake/planecast_module_graph.cmake).
add_test(NAME hygiene.ArchitectureTableMatchesBuildGraph
         COMMAND ${CMAKE_COMMAND} -DGRAPH=${PROJECT_BINARY_DIR}/module-graph.md
                 -DDOC=${PROJECT_SOURCE_DIR}/docs/architecture.md
                 -P ${PROJECT_SOURCE_DIR}/cmake/check_module_graph.cmake)
set_tests_properties(hygiene.ArchitectureTableMatchesBuildGraph PROPERTIES LABELS fast)

# No shell between planecast and the programs it starts (issue 25): std::system, popen and
# posix_spawn outside libs/core's process runner fail this test (testing/hygiene/no_shell.sh).
add_test(NAME hygiene.NoShellOutsideTheProcessRunner
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/no_shell.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(hygiene.NoShellOutsideTheProcessRunner PROPERTIES LABELS fast)
