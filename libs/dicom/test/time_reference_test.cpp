// SPDX-License-Identifier: Apache-2.0 — libs/dicom/test/time_reference_test.cpp: every series of
// ../shared/dicom with a time or repeated-position dimension imported whole and equal, voxel for
// voxel and time point for time point, to Debian's dcm2niix run on the same folder at test time
// (argv, no shell; issue 31).
#include <string>
#include <vector>

#include "reference_compare.hpp"
#include "spawn_argv.hpp"
#include "synthetic_fixture.hpp"
#include <gtest/gtest.h>

namespace {

namespace fs = std::filesystem;
using namespace planecast;
using namespace planecast::dicom;
using planecast::dicom::test::Compare;
using planecast::dicom::test::spawn;

const fs::path kShared = PLANECAST_SHARED_DIR;

// dcm2niix -z n -f %s (named by series number, suffixes _e1, _ph as it adds them) into `out`
bool run_dcm2niix(const std::string& folder, const fs::path& out) {
    return spawn({"dcm2niix", "-z", "n", "-b", "n", "-f", "%s", "-o", out.string(),
                  (kShared / "dicom" / folder).string()}) == 0;
}

#define REQUIRE_PEER()                                                         \
    if (!fs::is_directory(kShared / "dicom") || spawn({"dcm2niix", "-v"}) < 0) \
    GTEST_SKIP() << "shared DICOM data or dcm2niix absent"

struct Case {
    const char* name;
    const char* folder;
    const char* reference;  ///< dcm2niix's file name (-f %s)
    int series;             ///< our scan index
    int volumes;
    PhilipsScaling scaling = PhilipsScaling::Display;
    /// Philips phase: dcm2niix writes radians (its own slope), we the DICOM rescale (mrad)
    bool phase_mrad = false;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class TimeReference : public ::testing::TestWithParam<Case> {};

TEST_P(TimeReference, EveryTimePointEqualsDcm2niix) {
    REQUIRE_PEER();
    const Case& c = GetParam();
    test::TempDir out;
    ASSERT_TRUE(run_dcm2niix(c.folder, out.path()));
    const test::Nifti ref = test::read_nifti(out.path() / c.reference);
    ASSERT_EQ(ref.volumes, c.volumes);
    ScanReport report;
    const auto all = scan(kShared / "dicom" / c.folder, report);
    ASSERT_LT(static_cast<std::size_t>(c.series), all.size());
    const SeriesInfo& s = all[static_cast<std::size_t>(c.series)];
    ASSERT_EQ(static_cast<int>(std::max<std::size_t>(1, s.time_points.size())), c.volumes)
        << s.series_uid;
    EXPECT_EQ(test::find(s.warnings, WarningKind::DuplicatePosition), nullptr);
    ImportOptions opt;
    opt.philips_scaling = c.scaling;
    opt.time_point = kAllTimePoints;
    const ImportedSeries im = import_series(s, opt);
    test::ValueCompare vc;
    if (c.phase_mrad) {
        vc.fix_reference = [](double rad) { return 1000.0 * rad; };
        vc.tolerance = 0.5;  // mrad: dcm2niix's slope 2π/4094.7 vs RescaleSlope/1000
    }
    for (int t = 0; t < c.volumes; ++t) {
        SCOPED_TRACE("time point " + std::to_string(t));
        test::expect_matches(time_point_volume(im, c.volumes > 1 ? t : 0), ref.volume(t),
                             Compare::Full, vc);
    }
}

// The GE reversed-polarity volumes (our first series of the folder: volume 1 is one; rows
// flipped) are
// dcm2niix's series 1006; the forward ones its series 6.
INSTANTIATE_TEST_SUITE_P(
    Shared, TimeReference,
    ::testing::Values(Case{"canon_dti", "mr_canon_dti_13_volumes", "9000.nii", 0, 13},
                      Case{"siemens_mosaic_dwi", "mr_siemens_mosaic_dwi_hfs", "4.nii", 1, 13},
                      Case{"ge_pepolar_forward", "mr_ge_epi_pepolar_reversed", "6.nii", 1, 2},
                      Case{"ge_pepolar_reversed", "mr_ge_epi_pepolar_reversed", "1006.nii", 0, 2},
                      Case{"philips_asl", "mr_philips_enhanced_multiecho_asl", "1903.nii", 0, 6,
                           PhilipsScaling::Float},
                      Case{"philips_echo1", "mr_philips_enhanced_multiecho_asl", "2001_e1.nii", 1,
                           1, PhilipsScaling::Float},
                      Case{"philips_echo2", "mr_philips_enhanced_multiecho_asl", "2001_e2.nii", 2,
                           1, PhilipsScaling::Float},
                      Case{"philips_echo1_phase", "mr_philips_enhanced_multiecho_asl",
                           "2001_e1_ph.nii", 3, 1, PhilipsScaling::Display, true},
                      Case{"philips_echo2_phase", "mr_philips_enhanced_multiecho_asl",
                           "2001_e2_ph.nii", 4, 1, PhilipsScaling::Display, true}),
    [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.name); });

TEST(TimeReferenceScan, ReversedPolarityVolumesAreFlaggedAndFlipped) {
    REQUIRE_PEER();
    ScanReport report;
    const auto all = scan(kShared / "dicom" / "mr_ge_epi_pepolar_reversed", report);
    ASSERT_EQ(all.size(), 2u);
    EXPECT_EQ(test::find(all[1].warnings, WarningKind::PhaseEncodingReversed), nullptr);
    ASSERT_NE(test::find(all[0].warnings, WarningKind::PhaseEncodingReversed), nullptr);
    for (const auto& tp : all[0].time_points)
        for (const auto& sl : tp.slices) EXPECT_TRUE(sl.flip_rows);
    for (const auto& sl : all[1].slices) EXPECT_FALSE(sl.flip_rows);
}

TEST(TimeReferenceScan, MosaicFilesOfOneAcquisitionAreOneSeries) {
    REQUIRE_PEER();
    ScanReport report;
    const auto all = scan(kShared / "dicom" / "mr_siemens_mosaic_dwi_hfs", report);
    ASSERT_EQ(all.size(), 2u) << "the T1 and one 4-D DWI, not 13 series";
    EXPECT_EQ(all[1].time_points.size(), 13u);
    EXPECT_EQ(all[1].files, 13);
    EXPECT_EQ(test::find(all[1].warnings, WarningKind::MixedAcquisition), nullptr);
}

}  // namespace
