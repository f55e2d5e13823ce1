// SPDX-License-Identifier: Apache-2.0 — planecast/testing/canaries.hpp (planecast_testing): the
// PHI canaries of the end-to-end report and cohort tests, and the search for them in an output
// folder (header-only: GoogleTest assertions).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <planecast/testing/process.hpp>

namespace planecast::testing {

/// Canary strings: patient name, ID, birth date, accession, institution, study date and time.
inline const std::vector<std::string> kCanaries{
    "ZQXCANARYNAME", "ZQXID4711", "19230817", "ZQXACC0815", "ZQXINSTITUT", "20190923", "235959"};

/// Every file under `dir` (names and contents) must be free of the canaries.
inline void expect_no_canary(const std::filesystem::path& dir) {
    for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
        for (const auto& c : kCanaries)
            EXPECT_EQ(e.path().string().find(c), std::string::npos) << c << " in a file name";
        if (!e.is_regular_file()) continue;
        const std::string bytes = bytes_of(e.path());
        for (const auto& c : kCanaries)
            EXPECT_EQ(bytes.find(c), std::string::npos) << c << " in " << e.path();
    }
}

}  // namespace planecast::testing
