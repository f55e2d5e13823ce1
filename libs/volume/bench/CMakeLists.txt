# planecast_bench_resample: head-paper with 15° tilt, planecast's resample vs plain
# itk::ResampleImageFilter defaults (docs/volume.md). Built when PLANECAST_BUILD_BENCHMARKS.
add_executable(planecast_bench_resample resample_bench_itk.cpp)
target_link_libraries(planecast_bench_resample PRIVATE planecast::volume planecast::phantom planecast::testing
                                                       ${ITK_LIBRARIES} planecast_warnings)
target_include_directories(planecast_bench_resample SYSTEM PRIVATE ${ITK_INCLUDE_DIRS})
set_source_files_properties(resample_bench_itk.cpp PROPERTIES COMPILE_OPTIONS "-O2")
