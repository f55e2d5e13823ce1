// SPDX-License-Identifier: Apache-2.0 — planecast/testing/test_dir.hpp (planecast_testing): a
// fresh temporary folder per test (header-only: GoogleTest names the running test).
#pragma once

#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

namespace planecast::testing {

/// TMPDIR/PREFIX_PID_TEST, the running test's own folder: emptied if it exists, then created.
inline std::filesystem::path fresh_test_dir(const std::string& prefix) {
    std::string name = prefix;
    name.append("_").append(std::to_string(::getpid())).append("_");
    name.append(::testing::UnitTest::GetInstance()->current_test_info()->name());
    const std::filesystem::path d = std::filesystem::temp_directory_path() / name;
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d;
}

}  // namespace planecast::testing
