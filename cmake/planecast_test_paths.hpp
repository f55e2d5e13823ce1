// cmake/planecast_test_paths.hpp — force-included into every test translation unit.
// The checkout, shared-data and build folders are absolute paths that differ between clones, so
// they are not compiled into each test (that would make every test object a compiler-cache miss in
// a fresh clone); one generated file per build tree defines them (planecast_test_paths.cpp.in).
#pragma once

extern "C" const char* planecast_test_source_dir();
extern "C" const char* planecast_test_shared_dir();
extern "C" const char* planecast_test_binary_dir();

#define PLANECAST_SOURCE_DIR planecast_test_source_dir()
#define PLANECAST_SHARED_DIR planecast_test_shared_dir()
#define PLANECAST_BINARY_DIR planecast_test_binary_dir()
