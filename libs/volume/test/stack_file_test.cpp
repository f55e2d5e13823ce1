// SPDX-License-Identifier: Apache-2.0 — libs/volume/test/stack_file_test.cpp: planecast-resample's
// input: a volume file's own slice offsets, or those (or positions) an offsets JSON gives, and
// the errors naming that JSON file.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

#include <planecast/core/error.hpp>
#include <planecast/volume/stack_file.hpp>
#include <planecast/volume/volume_io.hpp>

namespace fs = std::filesystem;
namespace pv = planecast::volume;
using planecast::Errc;
using planecast::Error;
using planecast::core::Geometry;
using planecast::core::Volume;

namespace {

class StackFile : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() /
               ("planecast_stack_file_" + std::to_string(::getpid()) + "_" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
        Geometry g;
        g.extent = {3, 2, 4};
        g.spacing = {0.5, 0.5, 2.0};
        g.origin = {1.0, 2.0, 3.0};
        Volume v = Volume::make_int16(g);
        for (int k = 0; k < 4; ++k) v.set(1, 1, k, 100.0 * k);
        volume_ = dir_ / "stack.nrrd";
        pv::write_volume(volume_, v, offsets_);  // an uneven stack keeps its offsets in the file
    }
    void TearDown() override { fs::remove_all(dir_); }

    fs::path json(const std::string& name, const std::string& text) const {
        const fs::path p = dir_ / name;
        std::ofstream(p) << text;
        return p;
    }

    fs::path dir_, volume_;
    const std::vector<double> offsets_{0.0, 2.0, 5.0, 7.0};
};

}  // namespace

TEST_F(StackFile, OffsetsComeFromTheFileByDefault) {
    const pv::Stack s = pv::read_stack(volume_, "");
    EXPECT_EQ(s.volume.geometry().extent, (std::array<std::int64_t, 3>{3, 2, 4}));
    EXPECT_EQ(s.volume.at(1, 1, 3), 300.0);
    ASSERT_EQ(s.slice_offsets_mm.size(), 4u);
    for (std::size_t k = 0; k < 4; ++k) EXPECT_NEAR(s.slice_offsets_mm[k], offsets_[k], 1e-9);
}

TEST_F(StackFile, OffsetsJsonReplacesTheFilesOffsets) {
    const std::vector<double> mine{0.0, 1.0, 3.0, 6.0};
    EXPECT_EQ(pv::read_stack(volume_, json("a.json", "[0, 1, 3, 6]")).slice_offsets_mm, mine);
    EXPECT_EQ(pv::read_stack(volume_, json("o.json", R"({"slice_offsets_mm": [0, 1, 3, 6]})"))
                  .slice_offsets_mm,
              mine);
}

TEST_F(StackFile, PositionsAreProjectedOnTheSliceAxis) {
    // Identity direction: the offsets are the z positions less the first slice's
    const pv::Stack s = pv::read_stack(
        volume_, json("p.json", R"({"slice_positions_lps_mm": [[1, 2, 3], [1, 2, 4.5],
                                   [1, 2, 7], [1, 2, 8]]})"));
    ASSERT_EQ(s.slice_offsets_mm.size(), 4u);
    const std::vector<double> want{0.0, 1.5, 4.0, 5.0};
    for (std::size_t k = 0; k < 4; ++k) EXPECT_NEAR(s.slice_offsets_mm[k], want[k], 1e-9);
}

TEST_F(StackFile, BadOffsetsFilesAreNamed) {
    const fs::path missing = dir_ / "missing.json";
    try {
        pv::read_stack(volume_, missing);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), Errc::InputMissing);
        EXPECT_EQ(std::string(e.what()), missing.string() + ": cannot open for reading");
    }
    for (const char* text : {"{\"offsets\": [1]}", "[1, \"x\"]", "not json"}) {
        const fs::path p = json("bad.json", text);
        try {
            pv::read_stack(volume_, p);
            FAIL() << text;
        } catch (const Error& e) {
            EXPECT_EQ(e.code(), Errc::BadInput) << text;
            const std::string m = e.what();
            EXPECT_EQ(m.rfind(p.string() + ": expected a JSON array of slice offsets or "
                                           "\"slice_offsets_mm\" / \"slice_positions_lps_mm\" (",
                              0),
                      0u)
                << m;
        }
    }
}
