// SPDX-License-Identifier: Apache-2.0 — testing/dicom/time_points_app_test.cpp: planecast-import
// of a 4-D series (issue 31): a 4-D NIfTI/NRRD/MHA with the median interval on the time axis and
// every time in the sidecar, --time-point N, and the documented exit codes of refused shapes.
#include <fstream>
#include <sstream>
#include <string>

#include "dicom_apps.hpp"
#include "perfusion_fixture.hpp"
#include "reference_compare.hpp"
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <planecast/volume/source.hpp>

namespace {

namespace fs = std::filesystem;
using namespace planecast::dicom::test;
using namespace planecast::testing;

std::string text_of(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

TEST(TimePointsApp, ImportWritesA4dNiftiWithTheMedianIntervalAndEveryTime) {
    TempDir in, out;
    write_perfusion(in.path());
    const Outcome r = run(cmd({kImport, q(in.path()), "--out", q(out.path() / "p.nii")}));
    ASSERT_EQ(r.code, 0) << r.out;
    const Nifti n = read_nifti(out.path() / "p.nii");
    EXPECT_EQ(n.volumes, kTimes);
    EXPECT_EQ(n.dim[2], kSlices);
    EXPECT_NEAR(n.pixdim_t, 1.5, 1e-6);
    ASSERT_EQ(n.values.size(), static_cast<std::size_t>(8 * 6 * kSlices * kTimes));
    for (int t = 0; t < kTimes; ++t)
        EXPECT_EQ(n.volume(t).values[3], value_of(t, 0) - 1024.0) << "time point " << t;
    const auto side = nlohmann::json::parse(text_of(out.path() / "p.json"));
    ASSERT_EQ(side["VolumeTiming"].size(), static_cast<std::size_t>(kTimes));
    EXPECT_NEAR(side["VolumeTiming"][19].get<double>(), 28.5, 1e-6);
    EXPECT_EQ(side["time_key"], "TemporalPositionIdentifier");
    EXPECT_EQ(side["time_point"], "all");
    EXPECT_EQ(side["geometry"]["extent"][2], kSlices);
}

TEST(TimePointsApp, NrrdAndMhaCarryATimeAxis) {
    TempDir in, out;
    write_perfusion(in.path());
    ASSERT_EQ(run(cmd({kImport, q(in.path()), "--out", q(out.path() / "p.nrrd")})).code, 0);
    EXPECT_NE(text_of(out.path() / "p.nrrd").find("dimension: 4"), std::string::npos);
    ASSERT_EQ(run(cmd({kImport, q(in.path()), "--out", q(out.path() / "p.mha")})).code, 0);
    EXPECT_NE(text_of(out.path() / "p.mha").find("NDims = 4"), std::string::npos);
}

TEST(TimePointsApp, OneTimePointAndABadTimePointExitCodes) {
    TempDir in, out;
    write_perfusion(in.path());
    const Outcome one =
        run(cmd({kImport, q(in.path()), "--out", q(out.path() / "t7.nii"), "--time-point", "7"}));
    ASSERT_EQ(one.code, 0) << one.out;
    const Nifti n = read_nifti(out.path() / "t7.nii");
    EXPECT_EQ(n.volumes, 1);
    EXPECT_EQ(n.values[0], value_of(7, 0) - 1024.0);
    const Outcome bad =
        run(cmd({kImport, q(in.path()), "--out", q(out.path() / "x.nii"), "--time-point", "20"}));
    EXPECT_EQ(bad.code, 2) << bad.out;  // usage
    EXPECT_NE(bad.out.find("the series has 20 time point(s)"), std::string::npos) << bad.out;
    EXPECT_FALSE(fs::exists(out.path() / "x.nii"));
}

TEST(TimePointsApp, RefusedShapesExitFiveNamingTheTimePoint) {
    for (const char* shape : {"short", "shifted"}) {
        TempDir in, out;
        Perfusion p;
        if (std::string(shape) == "short")
            p.short_time = 7;
        else
            p.shifted = 4, p.z_shift_mm = 0.5;
        write_perfusion(in.path(), p);
        const Outcome r = run(cmd({kImport, q(in.path()), "--out", q(out.path() / "p.nii")}));
        EXPECT_EQ(r.code, 5) << shape << ": " << r.out;  // Unsupported
        EXPECT_NE(
            r.out.find(std::string(shape) == "short" ? "time point 8 of 20" : "time point 5 of 20"),
            std::string::npos)
            << r.out;
        EXPECT_EQ(entries(out.path()), 0u) << "nothing written";
        const Outcome s = run(cmd({kScan, q(in.path()), "--json"}));
        EXPECT_EQ(s.code, 0) << s.out;
        EXPECT_NE(
            s.out.find(std::string(shape) == "short" ? "time_point_short" : "time_point_positions"),
            std::string::npos);
    }
}

}  // namespace

namespace {

// The one volume source (planecast-render, -window, -report, Python) takes one time point
TEST(TimePointsSource, LoadVolumeSourceTakesTheNamedTimePoint) {
    TempDir in;
    write_perfusion(in.path());
    planecast::volume::SourceOptions so;
    so.grid = planecast::volume::SourceGrid::AcquiredUnlessIrregularOrSheared;
    so.time_point = "7";
    const auto src = planecast::volume::load_volume_source(in.path(), so);
    EXPECT_EQ(src.provenance.time_points, static_cast<std::size_t>(kTimes));
    EXPECT_EQ(src.provenance.time_point, 7);
    ASSERT_TRUE(src.provenance.time && src.provenance.time->time_s);
    EXPECT_NEAR(*src.provenance.time->time_s, 10.5, 1e-6);
    for (std::int64_t k = 0; k < kSlices; ++k)
        EXPECT_EQ(src.volume.at(2, 3, k), value_of(7, static_cast<int>(k)) - 1024.0);
    so.time_point = "all";
    EXPECT_THROW(planecast::volume::load_volume_source(in.path(), so), planecast::Error);
    so.time_point = "";
    const auto first = planecast::volume::load_volume_source(in.path(), so);
    EXPECT_EQ(first.volume.at(2, 3, 0), value_of(0, 0) - 1024.0);
    ASSERT_FALSE(first.provenance.notes.empty());
    EXPECT_NE(first.provenance.notes.front().find("time point 0 (TemporalPositionIdentifier 1)"),
              std::string::npos)
        << first.provenance.notes.front();
}

}  // namespace
