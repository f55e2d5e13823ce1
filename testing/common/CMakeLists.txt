# planecast_testing: the fixtures the tests (and the resample benchmark's accuracy check) share
# (issue 13): apps run as processes, the slice truth of a stack, small phantom volumes. Not a
# module of the toolkit: nothing in libs/*/src uses it.
add_library(planecast_testing STATIC src/process.cpp)
add_library(planecast::testing ALIAS planecast_testing)
target_include_directories(planecast_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(planecast_testing PUBLIC planecast::core planecast::phantom planecast_options
                                        PRIVATE planecast_warnings)
