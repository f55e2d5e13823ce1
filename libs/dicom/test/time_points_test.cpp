// SPDX-License-Identifier: Apache-2.0 — libs/dicom/test/time_points_test.cpp: images at repeated
// positions grouped into time points (issue 31): a shuffled CT perfusion series imports every
// time point unmixed, true duplicates are still dropped, and refused 4-D shapes are named.
#include <algorithm>
#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include "perfusion_fixture.hpp"
#include <gtest/gtest.h>

namespace {

namespace fs = std::filesystem;
using namespace planecast::dicom;
using namespace planecast::dicom::test;

// Every voxel of slice k of `v` is time point t's (HU = stored − 1024)
void expect_time_point(const planecast::core::Volume& v, int t) {
    ASSERT_EQ(v.geometry().extent[2], kSlices);
    std::set<int> wrong;
    for (std::int64_t k = 0; k < kSlices; ++k)
        if (v.at(3, 2, k) != value_of(t, static_cast<int>(k)) - 1024.0)
            wrong.insert(static_cast<int>(k));
    EXPECT_TRUE(wrong.empty()) << wrong.size() << " slices of time point " << t
                               << " come from another time point (a chimera)";
}

// The regression of issue 31: today's import took each slice from whichever file came first
// at its position. Only the pre-existing API is used, so this ran (and failed) before the fix.
TEST(TimePoints, ShuffledPerfusionIsNotAChimera) {
    TempDir d;
    write_perfusion(d.path());
    ScanReport r;
    const auto series = scan(d.path(), r);
    ASSERT_EQ(series.size(), 1u);
    EXPECT_EQ(series[0].slices.size(), static_cast<std::size_t>(kSlices));
    expect_time_point(import_series(series[0]).volume, 0);
}

TEST(TimePoints, EveryTimePointImportedInTimeOrderWithItsTime) {
    TempDir d;
    write_perfusion(d.path());
    ScanReport r;
    const auto series = scan(d.path(), r);
    ASSERT_EQ(series.size(), 1u);
    const SeriesInfo& s = series[0];
    ASSERT_EQ(s.time_points.size(), static_cast<std::size_t>(kTimes));
    EXPECT_EQ(s.time_key, "TemporalPositionIdentifier");
    EXPECT_TRUE(s.importable()) << s.unsupported;
    for (int t = 0; t < kTimes; ++t) {
        ASSERT_TRUE(s.time_points[static_cast<std::size_t>(t)].time_s);
        EXPECT_NEAR(*s.time_points[static_cast<std::size_t>(t)].time_s, 1.5 * t, 1e-6);
    }
    EXPECT_EQ(find(s.warnings, WarningKind::DuplicatePosition), nullptr);
    EXPECT_EQ(find(s.warnings, WarningKind::UnevenTiming), nullptr);
    ASSERT_NE(find(s.warnings, WarningKind::TimePoints), nullptr);

    ImportOptions all;
    all.time_point = kAllTimePoints;
    const ImportedSeries im = import_series(s, all);
    EXPECT_EQ(im.time_points.size(), static_cast<std::size_t>(kTimes));
    EXPECT_EQ(im.slice_positions.size(), static_cast<std::size_t>(kSlices));
    EXPECT_EQ(im.volume.geometry().extent[2], kSlices * kTimes);
    for (int t = 0; t < kTimes; ++t) expect_time_point(time_point_volume(im, t), t);
    ImportOptions one;
    one.time_point = 7;
    expect_time_point(import_series(s, one).volume, 7);
    EXPECT_THROW(time_point_volume(im, kTimes), planecast::Error);
}

TEST(TimePoints, TrueDuplicateIsStillDroppedWithItsWarning) {
    TempDir d;
    write_perfusion(d.path());
    // A second copy of one file: same position and same time point
    fs::copy_file(d.path() / "f000.dcm", d.path() / "zz_copy.dcm");
    ScanReport r;
    const auto series = scan(d.path(), r);
    ASSERT_EQ(series.size(), 1u);
    EXPECT_EQ(series[0].time_points.size(), static_cast<std::size_t>(kTimes));
    const Warning* dup = find(series[0].warnings, WarningKind::DuplicatePosition);
    ASSERT_NE(dup, nullptr);
    EXPECT_NE(dup->message.find("zz_copy.dcm dropped"), std::string::npos) << dup->message;
    EXPECT_TRUE(series[0].importable()) << series[0].unsupported;
}

// The perfusion `p` scans as one series refused with a `kind` warning holding `text`, and
// import_series refuses it as Unsupported with the same text
void expect_refused(const Perfusion& p, WarningKind kind, const std::string& text) {
    TempDir d;
    write_perfusion(d.path(), p);
    ScanReport r;
    const auto series = scan(d.path(), r);
    ASSERT_EQ(series.size(), 1u);
    const Warning* w = find(series[0].warnings, kind);
    ASSERT_NE(w, nullptr);
    EXPECT_NE(w->message.find(text), std::string::npos) << w->message;
    EXPECT_FALSE(series[0].importable());
    try {
        import_series(series[0]);
        ADD_FAILURE() << "imported a refused 4-D shape";
    } catch (const planecast::Error& e) {
        EXPECT_EQ(e.code(), planecast::Errc::Unsupported);
        EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
}

TEST(TimePoints, ATimePointShortOfASliceIsRefusedByName) {
    Perfusion p;
    p.short_time = 7;
    expect_refused(p, WarningKind::TimePointShort,
                   "time point 8 of 20 (TemporalPositionIdentifier 8) has 11 of 12");
}

TEST(TimePoints, TimePointsAtDifferentPositionsAreRefusedByName) {
    Perfusion p;
    p.shifted = 4;
    p.z_shift_mm = 0.5;
    expect_refused(p, WarningKind::TimePointPositions,
                   "time point 5 of 20 (TemporalPositionIdentifier 5) is at other positions");
}

TEST(TimePoints, UnevenTimingIsWarnedAndTheExactTimesKept) {
    TempDir d;
    Perfusion p;
    for (int t = 0; t < kTimes; ++t) p.times_s.push_back(t < 10 ? 1.0 * t : 9.0 + 3.0 * (t - 9));
    write_perfusion(d.path(), p);
    ScanReport r;
    const auto series = scan(d.path(), r);
    ASSERT_EQ(series.size(), 1u);
    const Warning* w = find(series[0].warnings, WarningKind::UnevenTiming);
    ASSERT_NE(w, nullptr);
    EXPECT_TRUE(series[0].importable()) << series[0].unsupported;
    EXPECT_NEAR(*series[0].time_points.back().time_s, 39.0, 1e-6);
}

TEST(TimePoints, CardiacPhasesAndTheirTimePointOption) {
    TempDir d;
    Perfusion p;
    p.phase_tag = "percent";
    write_perfusion(d.path(), p);
    ScanReport r;
    const auto series = scan(d.path(), r);
    ASSERT_EQ(series.size(), 1u);
    const SeriesInfo& s = series[0];
    ASSERT_EQ(s.time_points.size(), static_cast<std::size_t>(kTimes));
    EXPECT_EQ(s.time_key, "NominalPercentageOfCardiacPhase");
    ASSERT_TRUE(s.time_points[7].phase_percent);
    EXPECT_NEAR(*s.time_points[7].phase_percent, 70.0, 1e-9);
    EXPECT_EQ(parse_time_point("72%", s), 7);
    EXPECT_EQ(parse_time_point("all", s), kAllTimePoints);
    EXPECT_EQ(parse_time_point("3", s), 3);
    EXPECT_THROW(parse_time_point("20", s), planecast::Error);
    EXPECT_THROW(parse_time_point("x%", s), planecast::Error);
}

TEST(TimePoints, MosaicWithoutPositionIsListedAsUnsupported) {
    TempDir d;
    Slice s;
    s.rows = 8;
    s.columns = 8;
    s.edit = [](DcmDataset& ds) {
        ds.findAndDeleteElement(DCM_ImagePositionPatient);
        ds.putAndInsertString(DCM_Manufacturer, "UIH");
        ds.putAndInsertString(DCM_ImageType, "ORIGINAL\\PRIMARY\\M\\MOSAIC");
    };
    write_slice(d.path() / "uih.dcm", s);
    ScanReport r;
    const auto series = scan(d.path(), r);
    ASSERT_EQ(series.size(), 1u) << "listed, not only skipped";
    EXPECT_FALSE(series[0].importable());
    EXPECT_NE(series[0].unsupported.find("mosaic without ImagePositionPatient (UIH)"),
              std::string::npos)
        << series[0].unsupported;
    try {
        import_series(series[0]);
        ADD_FAILURE() << "imported a mosaic without positions";
    } catch (const planecast::Error& e) {
        EXPECT_EQ(e.code(), planecast::Errc::Unsupported) << e.what();
    }
}

}  // namespace
