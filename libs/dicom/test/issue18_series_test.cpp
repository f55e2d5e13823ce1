// SPDX-License-Identifier: Apache-2.0 — libs/dicom/test/issue18_series_test.cpp: issue 18
// regressions in series assembly and decoding: symlink loops, off-axis slices, pixel padding
// ranges, spacing-only splits, bad slices, non-image objects.
#include <algorithm>
#include <filesystem>
#include <string>

#include "synthetic_fixture.hpp"
#include <gtest/gtest.h>

#include <planecast/core/error.hpp>
#include <planecast/dicom/series.hpp>

namespace {

namespace fs = std::filesystem;
using namespace planecast;
using namespace planecast::dicom;
using namespace planecast::dicom::test;  // Slice, TempDir, write_stack, find

// A 4-slice stack in `dir` whose slice 2 stands at ImagePositionPatient `position`, scanned
std::vector<SeriesInfo> scan_with_slice_2_at(const fs::path& dir, const std::string& position) {
    write_stack(dir, 4, [&](Slice& s) {
        if (s.z == 2) s.position = position;
    });
    ScanReport r;
    return scan(dir, r);
}

TEST(Issue18, P02_ScanCountsEachFileOnceThroughSymlinkLoops) {
    TempDir t;
    const fs::path a = write_symlink_loop_stack(t.path());
    fs::create_symlink("s0.dcm", a / "again.dcm");  // a second name for one file
    ScanReport r;
    const auto series = scan(a, r);
    EXPECT_EQ(r.files_seen, 4);
    ASSERT_EQ(series.size(), 1u);
    EXPECT_EQ(series[0].slices.size(), 4u);
    EXPECT_EQ(find(series[0].warnings, WarningKind::DuplicatePosition), nullptr);
}

TEST(Issue18, P07_OffAxisSliceIsWarnedAndRefused) {
    TempDir t;
    // Slice 2 moved 10 mm sideways (x), i.e. 20 pixels of 0.5 mm
    const auto series = scan_with_slice_2_at(t.path(), "0\\-20\\2");
    ASSERT_EQ(series.size(), 1u);
    const Warning* w = find(series[0].warnings, WarningKind::OffAxisSlice);
    ASSERT_NE(w, nullptr) << "no warning for a slice 10 mm off the stack";
    EXPECT_NE(w->message.find("s2.dcm"), std::string::npos) << w->message;
    EXPECT_NEAR(w->value, 10.0, 1e-6);
    try {
        (void)import_series(series[0]);
        ADD_FAILURE() << "an off-axis slice was placed on the regular grid";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), Errc::Unsupported) << e.what();
        EXPECT_NE(std::string(e.what()).find("s2.dcm"), std::string::npos) << e.what();
    }
    // A sub-threshold offset (0.02 pixel) is not an off-axis slice
    TempDir u;
    const auto ok = scan_with_slice_2_at(u.path(), "-9.99\\-20\\2");
    ASSERT_EQ(ok.size(), 1u);
    EXPECT_EQ(find(ok[0].warnings, WarningKind::OffAxisSlice), nullptr);
    EXPECT_NO_THROW((void)import_series(ok[0]));
}

TEST(Issue18, P08_PixelPaddingRangeLimitMakesTheWholeRangePadding) {
    TempDir t;
    write_stack(t.path(), 3, [](Slice& s) {
        s.intercept = 0.0;
        s.pixels.resize(static_cast<std::size_t>(s.rows * s.columns));
        for (std::size_t n = 0; n < s.pixels.size(); ++n)
            s.pixels[n] = static_cast<std::uint16_t>(n * 40);  // 0 .. 1880
        s.edit = [](DcmDataset& ds) {
            ds.putAndInsertUint16(DCM_PixelPaddingValue, 0);
            ds.putAndInsertUint16(DCM_PixelPaddingRangeLimit, 1000);
        };
    });
    ScanReport r;
    const auto series = scan(t.path(), r);
    ASSERT_EQ(series.size(), 1u);
    ImportOptions o;
    o.padding_hu = -1024.0;
    const auto im = import_series(series[0], o);
    ASSERT_EQ(im.volume.type(), core::VoxelType::Int16);
    const auto v = im.volume.int16();
    const std::size_t slice = 8 * 6;
    for (std::size_t n = 0; n < slice; ++n) {
        const int stored = static_cast<int>(n * 40);
        const int want = stored <= 1000 ? -1024 : stored;
        ASSERT_EQ(v[n], want) << "stored " << stored;
    }
}

TEST(Issue18, P10_SpacingOnlyDifferenceIsAMixedAcquisitionNotALocalizer) {
    for (int odd : {2, 3}) {
        TempDir t;
        write_stack(t.path(), 6, [&](Slice& s) {
            if (s.z < odd) s.spacing = "0.6\\0.9";
        });
        ScanReport r;
        const auto series = scan(t.path(), r);
        EXPECT_EQ(series.size(), 2u) << odd << " slices of another spacing";
        for (const auto& s : series)
            EXPECT_NE(find(s.warnings, WarningKind::MixedAcquisition), nullptr) << odd;
        EXPECT_TRUE(r.skipped.empty()) << odd << ": " << r.skipped.front().reason;
    }
}

TEST(Issue18, P12_TruncatedSliceInTheMiddleIsRefusedLikeACorruptOne) {
    TempDir t;
    write_stack(t.path(), 5);
    fs::resize_file(t.path() / "s2.dcm", fs::file_size(t.path() / "s2.dcm") - 40);
    ScanReport r;
    const auto series = scan(t.path(), r);
    ASSERT_EQ(series.size(), 1u);
    EXPECT_NE(find(series[0].warnings, WarningKind::BadSlice), nullptr);
    try {
        (void)import_series(series[0]);
        ADD_FAILURE() << "imported a shorter volume with the later slices misplaced";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), Errc::BadDicom);
        EXPECT_NE(std::string(e.what()).find("s2.dcm"), std::string::npos) << e.what();
    }
}

TEST(Issue18, P14_StructuredReportOnlyIsUnsupportedNamingTheFile) {
    TempDir t;
    DcmFileFormat ff;
    DcmDataset& ds = *ff.getDataset();
    ds.putAndInsertString(DCM_SOPClassUID, UID_BasicTextSRStorage);
    ds.putAndInsertString(DCM_SOPInstanceUID, "1.2.826.0.1.3680043.9.7433.9.1");
    ds.putAndInsertString(DCM_SeriesInstanceUID, "1.2.826.0.1.3680043.9.7433.9.2");
    ds.putAndInsertString(DCM_Modality, "SR");
    ASSERT_TRUE(ff.saveFile((t.path() / "report.dcm").c_str(), EXS_LittleEndianExplicit).good());
    ScanReport r;
    const auto all = scan(t.path(), r);
    try {
        (void)select_series(all, r, t.path().string(), "");
        ADD_FAILURE() << "a structured report was selected";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), Errc::Unsupported) << e.what();
        const std::string what = e.what();
        EXPECT_EQ(what.rfind((t.path() / "report.dcm").string() + ": ", 0), 0u) << what;
    }
}

}  // namespace
