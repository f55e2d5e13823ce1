# One small executable per workflow step; all logic lives in libs/.
add_library(planecast_app INTERFACE)
add_library(planecast::app ALIAS planecast_app)
target_include_directories(planecast_app INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/common/include)
target_link_libraries(planecast_app INTERFACE planecast::core CLI11::CLI11)

foreach(app IN ITEMS phantom scan import resample window render bench report fetch listen cohort)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${app}/CMakeLists.txt)
    add_subdirectory(${app})
  endif()
endforeach()
