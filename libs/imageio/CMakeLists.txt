# planecast::imageio — 2-D images to and from PNG, TIFF and EXR. The only library that includes
# OpenImageIO; its CMake package is broken on Debian 12, so pkg-config it (STYLE §2).
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
planecast_add_module(imageio
  SOURCES src/image.cpp src/render_image.cpp
  DEPS planecast::core
  PRIVATE_DEPS PkgConfig::OIIO
  TEST_SOURCES test/image_test.cpp
               test/render_image_test.cpp
  TEST_DEPS planecast::testing)
