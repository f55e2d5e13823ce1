# The `planecast` Python module: a C++ extension (planecast._planecast, pybind11) over the same
# libraries the apps use, plus a thin pure-Python layer (python/planecast/*.py). Built into
# BUILD/python (PYTHONPATH=BUILD/python), installed by `cmake --install` into
# PREFIX/${PLANECAST_PYTHON_INSTALL_DIR}. docs/python.md.
set(PLANECAST_PYTHON_INSTALL_DIR
    "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages"
    CACHE STRING "Install folder of the planecast Python package, relative to the prefix")
set(_pc_pkg ${PROJECT_BINARY_DIR}/python/planecast)

pybind11_add_module(planecast_python MODULE src/module.cpp src/volume.cpp src/steps.cpp
                     src/quality.cpp src/options.cpp)
set_target_properties(planecast_python PROPERTIES
  OUTPUT_NAME _planecast
  LIBRARY_OUTPUT_DIRECTORY ${_pc_pkg})
target_include_directories(planecast_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# The libraries' symbols stay inside the module (bound locally, as in an app executable: no
# PLT/GOT indirection inside the engine) and cannot clash with another extension's.
target_link_options(planecast_python PRIVATE -Wl,--exclude-libs,ALL)
target_link_libraries(planecast_python PRIVATE
  planecast::core planecast::dicom planecast::volume planecast::window planecast::imageio
  planecast::render planecast::scene planecast::bench planecast::report planecast::phantom
  planecast_warnings planecast_options)

# The pure-Python layer, copied beside the extension (re-copied when a file changes).
file(GLOB _pc_py CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/planecast/*.py)
foreach(f IN LISTS _pc_py)
  get_filename_component(n ${f} NAME)
  configure_file(${f} ${_pc_pkg}/${n} COPYONLY)
endforeach()

# The OpenImageIO codec module (libs/imageio, loaded on the first image) is installed beside the
# extension, which finds it through its run path ($ORIGIN; BUILD/lib in the build tree).
set_target_properties(planecast_python PROPERTIES INSTALL_RPATH "$ORIGIN")
install(TARGETS planecast_python planecast_imageio_oiio
        LIBRARY DESTINATION ${PLANECAST_PYTHON_INSTALL_DIR}/planecast)
install(FILES ${_pc_py} DESTINATION ${PLANECAST_PYTHON_INSTALL_DIR}/planecast)

# pytest suite (python/tests), run by ctest with Debian's interpreter and the build tree's
# module and apps. conftest.py turns "no tests collected" (exit 5) into a failure.
if(PLANECAST_BUILD_TESTS)
  add_test(NAME planecast_python_pytest
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider -rs
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(planecast_python_pytest PROPERTIES
    LABELS "slow;python"
    TIMEOUT 1800
    FAIL_REGULAR_EXPRESSION "no tests ran"
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PLANECAST_BIN=${PROJECT_BINARY_DIR}/bin;PLANECAST_SOURCE_DIR=${PROJECT_SOURCE_DIR};PLANECAST_SHARED_DIR=${PLANECAST_SHARED_DIR};PLANECAST_BINARY_DIR=${PROJECT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg")
endif()
