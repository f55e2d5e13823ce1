// SPDX-License-Identifier: Apache-2.0 — atomic outputs leave nothing behind on failure.
#include <fstream>

#include <gtest/gtest.h>

#include <planecast/core/atomic_file.hpp>
#include <planecast/core/error.hpp>

namespace planecast::core {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const char* name) {
    const fs::path d = fs::temp_directory_path() / ("planecast_core_test_" + std::string(name));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

TEST(AtomicOutput, CommitRenamesAndAbandonRemoves) {
    const fs::path d = fresh_dir("atomic");
    {
        AtomicOutput out(d / "a.txt");
        std::ofstream(out.temp_path()) << "x";
        out.commit();
    }
    EXPECT_TRUE(fs::exists(d / "a.txt"));
    {
        AtomicOutput out(d / "b.txt");
        std::ofstream(out.temp_path()) << "x";
    }
    EXPECT_FALSE(fs::exists(d / "b.txt"));
    EXPECT_EQ(std::distance(fs::directory_iterator(d), fs::directory_iterator()), 1);
}

TEST(AtomicOutput, MissingFolderIsAWriteError) {
    try {
        AtomicOutput out("/nonexistent-planecast/x.nrrd");
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), Errc::WriteFailed);
        EXPECT_NE(std::string(e.what()).find("x.nrrd"), std::string::npos);
    }
}

TEST(AtomicDirectory, AbandonedDirectoryLeavesNothing) {
    const fs::path d = fresh_dir("atomic_dir");
    {
        AtomicDirectory out(d / "series");
        std::ofstream(out.temp_path() / "1.dcm") << "x";
    }
    EXPECT_TRUE(fs::is_empty(d));
    {
        AtomicDirectory out(d / "series");
        std::ofstream(out.temp_path() / "1.dcm") << "x";
        out.commit();
    }
    EXPECT_TRUE(fs::exists(d / "series" / "1.dcm"));
}

}  // namespace
}  // namespace planecast::core
