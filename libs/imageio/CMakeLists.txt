# planecast::imageio — 2-D images to and from PNG, TIFF and EXR. The only library that includes
# OpenImageIO; its CMake package is broken on Debian 12, so pkg-config it (STYLE §2).
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
planecast_add_module(imageio
  SOURCES src/image.cpp src/render_image.cpp src/codec.cpp
  DEPS planecast::core
  PRIVATE_DEPS ${CMAKE_DL_LIBS}
  TEST_SOURCES test/image_test.cpp
               test/render_image_test.cpp
               test/codec_test.cpp
  TEST_DEPS planecast::testing)

# The OpenImageIO codec: a module that planecast_imageio dlopens on the first image read or
# write (src/codec.hpp), so that a process that writes no image never maps OpenImageIO's ~260
# shared libraries (about 0.5 s CPU per start). Built into BUILD/lib; every binary that links
# planecast_imageio gets that folder as its run path (a link flag travels like a library, through
# the static libraries that link imageio privately) and depends on the module being built.
add_library(planecast_imageio_oiio MODULE src/oiio_codec.cpp)
set_target_properties(planecast_imageio_oiio PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(planecast_imageio_oiio PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/src
  $<TARGET_PROPERTY:planecast_core,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_features(planecast_imageio_oiio PRIVATE cxx_std_20)
target_link_libraries(planecast_imageio_oiio PRIVATE PkgConfig::OIIO planecast_options
                                                     planecast_warnings)
# The module uses only core's header-only error.hpp; no planecast code is linked into it twice.
target_link_options(planecast_imageio_oiio PRIVATE LINKER:--no-undefined)
add_dependencies(planecast_imageio planecast_imageio_oiio)
# Under the sanitizers the codec is linked in instead: LeakSanitizer's exit-time scan crashed
# ("Tracer caught signal 11") in processes that had dlopen'ed OpenImageIO (its libraries' dynamic
# TLS), so the ASan tree checks the codec itself and the Release tree checks the loading.
if(PLANECAST_SANITIZE)
  target_sources(planecast_imageio PRIVATE src/oiio_codec.cpp)
  target_link_libraries(planecast_imageio PRIVATE PkgConfig::OIIO)
  target_compile_definitions(planecast_imageio PUBLIC PLANECAST_IMAGEIO_LINKED=1)
endif()
target_compile_definitions(planecast_imageio PRIVATE
  PLANECAST_IMAGEIO_MODULE_DIR="${PROJECT_BINARY_DIR}/lib")
target_link_libraries(planecast_imageio INTERFACE "-Wl,-rpath,${PROJECT_BINARY_DIR}/lib")
