# Libraries in data-flow order; each depends only on those above it (docs/architecture.md).
foreach(lib IN ITEMS core phantom dicom net volume window imageio render scene metrics bench report
                    cohort)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${lib}/CMakeLists.txt)
    add_subdirectory(${lib})
    set_property(GLOBAL APPEND PROPERTY PLANECAST_LIBRARIES ${lib})
  endif()
endforeach()
