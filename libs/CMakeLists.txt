# Libraries in data-flow order; each depends only on those above it (docs/architecture.md).
# A folder may declare a second library (libs/dicom declares dicom_write): it is listed by name.
foreach(lib IN ITEMS core phantom dicom dicom_write net volume qc window imageio render scene metrics
                    bench report cohort)
  if(TARGET planecast_${lib})
    set_property(GLOBAL APPEND PROPERTY PLANECAST_LIBRARIES ${lib})
  elseif(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${lib}/CMakeLists.txt)
    add_subdirectory(${lib})
    set_property(GLOBAL APPEND PROPERTY PLANECAST_LIBRARIES ${lib})
  endif()
endforeach()
