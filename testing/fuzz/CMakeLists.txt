# libFuzzer targets (issue 14, docs/reliability.md). Clang only and ITK-free: configure a separate
# tree with CXX=clang++-14 -DPLANECAST_FUZZ=ON and build the planecast_fuzz_* targets
# (scripts/fuzz.sh does both and runs them).
#   planecast_fuzz_dicom  one DICOM file: header parse, series assembly, pixel decode (every codec)
#   planecast_fuzz_scene  render-scene JSON, camera resolution, the TF lookup table
#   planecast_fuzz_tf     transfer-function JSON and Slicer presets.xml
#   planecast_fuzz_presets  Slicer presets.xml (every VolumeProperty) and window-presets JSON
option(PLANECAST_FUZZ "Build the libFuzzer targets (requires clang)" OFF)
if(PLANECAST_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PLANECAST_FUZZ needs clang (-fsanitize=fuzzer); got ${CMAKE_CXX_COMPILER_ID}")
  endif()
  set(_pc_fuzz_flags -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
  # Coverage and sanitizer instrumentation for the parsing code (the third-party libraries are the
  # uninstrumented system builds; libs/render, linked only for settings validation and the camera,
  # stays uninstrumented: its ray-loop instantiations take minutes to compile with ASan).
  foreach(lib IN ITEMS core phantom dicom window)
    target_compile_options(planecast_${lib} PRIVATE ${_pc_fuzz_flags})
  endforeach()

  function(planecast_add_fuzzer name)
    add_executable(planecast_fuzz_${name} ${ARGN})
    target_compile_options(planecast_fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(planecast_fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  endfunction()

  planecast_add_fuzzer(dicom dicom_fuzz.cpp)
  target_link_libraries(planecast_fuzz_dicom PRIVATE planecast::dicom planecast_warnings)

  # The scene parser is compiled in directly: libs/scene also holds the volume loader, which links
  # libs/volume (ITK, which Clang cannot compile here).
  planecast_add_fuzzer(scene scene_fuzz.cpp ${PROJECT_SOURCE_DIR}/libs/scene/src/scene.cpp)
  target_include_directories(planecast_fuzz_scene PRIVATE ${PROJECT_SOURCE_DIR}/libs/scene/include)
  target_link_libraries(planecast_fuzz_scene PRIVATE planecast::render planecast::window
                                                     nlohmann_json::nlohmann_json planecast_warnings)

  planecast_add_fuzzer(tf tf_fuzz.cpp)
  target_link_libraries(planecast_fuzz_tf PRIVATE planecast::window planecast_warnings)

  planecast_add_fuzzer(presets presets_fuzz.cpp)
  target_link_libraries(planecast_fuzz_presets PRIVATE planecast::window planecast_warnings)
endif()
