# Project hygiene as tests: third-party headers stay private, code is clang-formatted.
add_test(NAME hygiene.PublicHeadersIncludeNoThirdPartyLibrary
         COMMAND sh -c "! grep -rnE '#include *[<\"](itk|dcmtk/|OpenImageIO/|CLI/|nlohmann/|curl/)' libs/*/include"
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(hygiene.PublicHeadersIncludeNoThirdPartyLibrary PROPERTIES LABELS fast)

find_program(CLANG_FORMAT NAMES clang-format clang-format-14)
if(CLANG_FORMAT)
  add_test(NAME hygiene.SourcesAreClangFormatted
           COMMAND sh -c "find libs apps testing data-synthetic -name '*.cpp' -o -name '*.hpp' | xargs ${CLANG_FORMAT} --dry-run --Werror"
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(hygiene.SourcesAreClangFormatted PROPERTIES LABELS fast)
endif()
