# The library graph as CMake builds it, written to ${PROJECT_BINARY_DIR}/module-graph.md at
# configure time; hygiene.ArchitectureTableMatchesBuildGraph compares it with the table in
# docs/architecture.md (cmake/check_module_graph.cmake), so the documented graph cannot drift.
# One line per library in data-flow order: "lib: dep dep ..." (direct planecast dependencies,
# public and private).
function(planecast_write_module_graph)
  get_property(libs GLOBAL PROPERTY PLANECAST_LIBRARIES)
  set(out "")
  foreach(lib IN LISTS libs)
    get_target_property(links planecast_${lib} LINK_LIBRARIES)
    set(deps "")
    foreach(l IN LISTS links)
      if(l MATCHES "^planecast::([a-z_]+)$")
        list(APPEND deps ${CMAKE_MATCH_1})
      endif()
    endforeach()
    # Sorted in data-flow order, so the table reads the same way.
    set(ordered "")
    foreach(candidate IN LISTS libs)
      if(candidate IN_LIST deps)
        list(APPEND ordered ${candidate})
      endif()
    endforeach()
    list(JOIN ordered " " line)
    string(APPEND out "${lib}: ${line}\n")
  endforeach()
  file(WRITE ${PROJECT_BINARY_DIR}/module-graph.md "${out}")
endfunction()
