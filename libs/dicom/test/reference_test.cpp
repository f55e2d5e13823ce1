// SPDX-License-Identifier: Apache-2.0 — libs/dicom/test/reference_test.cpp: every series of the
// shared real-DICOM set is found, its hard property warned, imported, and matched to dcm2niix's
// output.
#include <algorithm>
#include <filesystem>
#include <string>

#include "reference_compare.hpp"
#include <gtest/gtest.h>

#include <planecast/dicom/series.hpp>

namespace {

namespace fs = std::filesystem;
using namespace planecast;
using namespace planecast::dicom;
using planecast::dicom::test::Compare;

const fs::path kShared = PLANECAST_SHARED_DIR;

#define REQUIRE_SHARED()                                                                  \
    if (!fs::is_directory(kShared / "dicom") || !fs::is_directory(kShared / "reference")) \
    GTEST_SKIP() << "shared DICOM data absent at " << kShared

// "_N.nii" (built by append: GCC 12 warns falsely, -Wrestrict, on "_" + std::string).
std::string numbered(int n) {
    std::string s(1, '_');
    s.append(std::to_string(n)).append(".nii");
    return s;
}

fs::path reference(const std::string& folder, const std::string& suffix) {
    for (const auto& e : fs::directory_iterator(kShared / "reference" / folder)) {
        const std::string n = e.path().filename().string();
        if (n.size() >= suffix.size() &&
            n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0)
            return e.path();
    }
    ADD_FAILURE() << "no reference *" << suffix << " in " << folder;
    return {};
}

std::vector<SeriesInfo> scan_folder(const std::string& folder, ScanReport* report = nullptr) {
    ScanReport unused;
    return scan(kShared / "dicom" / folder, report ? *report : unused);
}

const SeriesInfo* by_number(const std::vector<SeriesInfo>& all, int number,
                            const std::string& frame_type_end = "") {
    for (const auto& s : all) {
        if (s.meta.series_number != number) continue;
        const auto& ft = s.meta.frame_type;
        if (frame_type_end.empty() || (ft.size() >= frame_type_end.size() &&
                                       ft.compare(ft.size() - frame_type_end.size(),
                                                  frame_type_end.size(), frame_type_end) == 0))
            return &s;
    }
    return nullptr;
}

const Warning* find_warning(const std::vector<Warning>& ws, WarningKind k) {
    auto it = std::find_if(ws.begin(), ws.end(), [&](const Warning& w) { return w.kind == k; });
    return it == ws.end() ? nullptr : &*it;
}

// Imports `s` and matches it, voxels and geometry, to dcm2niix's output `folder`/*`suffix`
ImportedSeries import_matching(const SeriesInfo& s, const std::string& folder,
                               const std::string& suffix, const test::ValueCompare& vc = {}) {
    auto im = import_series(s);
    test::expect_matches(im.volume, test::read_nifti(reference(folder, suffix)), Compare::Full, vc);
    return im;
}

TEST(ReferenceSeries, TiltedHeadKeepsShearAndWarnsTilt) {
    REQUIRE_SHARED();
    const auto all = scan_folder("ct_philips_head_tilt_minus18p5");
    ASSERT_EQ(all.size(), 1u);
    const Warning* tilt = find_warning(all[0].warnings, WarningKind::GantryTilt);
    ASSERT_NE(tilt, nullptr);
    EXPECT_NEAR(tilt->value, 18.5, 0.01);
    const auto im = import_series(all[0]);
    const auto ref = test::read_nifti(reference("ct_philips_head_tilt_minus18p5", "_201.nii.hdr"));
    // dcm2niix's raw affine ignores the shear: compare column 0, the origin, and the slice
    // spacing along the normal (its pixdim[3] = 2.5 mm · cos 18.5°).
    test::expect_matches(im.volume, ref, Compare::TiltedStack);
    const auto& g = im.volume.geometry();
    const core::Vec3 n =
        core::normalized(core::cross(g.direction.column(0), g.direction.column(1)));
    EXPECT_NEAR(std::abs(core::dot(g.direction.column(2), n)) * g.spacing.z, ref.pixdim[2], 1e-3);
    EXPECT_NEAR(g.spacing.z, 2.5, 1e-6);  // true step between IPPs
    EXPECT_FALSE(g.is_orthonormal());
}

TEST(ReferenceSeries, MixedFolderSkipsLocalizerAndNonImages) {
    REQUIRE_SHARED();
    ScanReport report;
    const auto all = scan_folder("ct_philips_head_study_mixed_localizer", &report);
    EXPECT_NE(find_warning(report.notes, WarningKind::LocalizerSkipped), nullptr);
    EXPECT_NE(find_warning(report.notes, WarningKind::NonImageSkipped), nullptr);
    const SeriesInfo* axial = by_number(all, 201);
    ASSERT_NE(axial, nullptr);
    EXPECT_EQ(axial->slices.size(), 28u);
    // The RGB dose page (S4010_I50) is listed as a colour series of the same study, after the
    // two image stacks, and never imported; it is not among the skipped files.
    ASSERT_EQ(all.size(), 3u);
    const SeriesInfo& dose = all[2];
    EXPECT_EQ(dose.kind, SeriesKind::ColourImages);
    EXPECT_FALSE(dose.importable());
    EXPECT_TRUE(dose.slices.empty());
    ASSERT_EQ(dose.instance_files.size(), 1u);
    EXPECT_EQ(dose.instance_files[0].filename(), "S4010_I50");
    EXPECT_EQ(dose.study_uid, axial->study_uid);
    EXPECT_NE(dose.unsupported.find("colour Secondary Capture image (RGB"), std::string::npos)
        << dose.unsupported;
    for (const auto& sk : report.skipped) EXPECT_NE(sk.file.filename(), "S4010_I50") << sk.reason;
    EXPECT_THROW(import_series(dose), Error);
    import_matching(*axial, "ct_philips_head_study_mixed_localizer", "_201.nii.hdr");
    // The secondary-capture survey (series 401) carries geometry and voxels
    const SeriesInfo* survey = by_number(all, 401);
    ASSERT_NE(survey, nullptr);
    import_matching(*survey, "ct_philips_head_study_mixed_localizer", "_401.nii");
}

TEST(ReferenceSeries, ReversedPancreasFindsTheMissingSlice) {
    REQUIRE_SHARED();
    const auto all = scan_folder("ct_tcia_pancreas_reversed_missing_slice");
    ASSERT_EQ(all.size(), 1u);
    const Warning* gap = find_warning(all[0].warnings, WarningKind::MissingSlice);
    ASSERT_NE(gap, nullptr);
    EXPECT_EQ(gap->count, 1);
    EXPECT_NEAR(gap->value, 6.0, 1e-3);
    ASSERT_TRUE(gap->position.has_value());
    EXPECT_NEAR(gap->position->z, 319.91, 1e-3);
    import_matching(all[0], "ct_tcia_pancreas_reversed_missing_slice", "_201.nii.hdr");
}

TEST(ReferenceSeries, TransferSyntaxZooDecodesEveryFileIdentically) {
    REQUIRE_SHARED();
    const auto all = scan_folder("mr_siemens_transfer_syntax_zoo");
    ASSERT_EQ(all.size(), 9u);
    for (int n = 1; n <= 9; ++n) {
        SCOPED_TRACE(numbered(n));
        const SeriesInfo* s = by_number(all, n);
        ASSERT_NE(s, nullptr);
        EXPECT_NE(find_warning(s->warnings, WarningKind::Mosaic), nullptr);
        import_matching(*s, "mr_siemens_transfer_syntax_zoo", numbered(n));
    }
}

TEST(ReferenceSeries, EnhancedMrSplitsMagnitudeAndFieldMap) {
    REQUIRE_SHARED();
    const auto all = scan_folder("mr_philips_enhanced_multiframe_fmap");
    ASSERT_EQ(all.size(), 2u);
    EXPECT_NE(find_warning(all[0].warnings, WarningKind::MixedAcquisition), nullptr);
    const SeriesInfo* mag = by_number(all, 801, "\\M");
    const SeriesInfo* fmap = by_number(all, 801, "FIELD_MAP");
    ASSERT_NE(mag, nullptr);
    ASSERT_NE(fmap, nullptr);
    // dcm2niix scales Philips data with its private scale factors (2005,100E; "Philips precise"
    // values) rather than the standard per-frame RescaleSlope/Intercept, so stored values are
    // compared, and our rescale is checked against the per-frame tags below.
    import_matching(*mag, "mr_philips_enhanced_multiframe_fmap", "_e1.nii",
                    {1e-3, true, mag->slices[0].slope, mag->slices[0].intercept, nullptr});
    const auto f =
        import_matching(*fmap, "mr_philips_enhanced_multiframe_fmap", "_e2_fieldmaphz.nii",
                        {1e-3, true, fmap->slices[0].slope, fmap->slices[0].intercept, nullptr});
    // Per-frame Pixel Value Transformation: each frame type keeps its own rescale
    EXPECT_NEAR(mag->slices[0].slope, 1.27985347985347, 1e-9);
    EXPECT_NEAR(fmap->slices[0].slope, 0.24420024420024, 1e-9);
    EXPECT_NEAR(fmap->slices[0].intercept, -500.0, 1e-9);
    EXPECT_EQ(f.volume.type(), core::VoxelType::Float32);
    EXPECT_NEAR(f.volume.at(0, 0, 0), fmap->slices[0].slope * 2047 - 500.0, 1e-3);
}

TEST(ReferenceSeries, EnhancedCtUsesPerFramePositions) {
    REQUIRE_SHARED();
    const auto all = scan_folder("ct_enhanced_multiframe_nema_ct0012");
    ASSERT_EQ(all.size(), 1u);
    import_matching(all[0], "ct_enhanced_multiframe_nema_ct0012", "_3.nii");
}

TEST(ReferenceSeries, TwelveBitMasksJunkHighBitsAndSignExtends) {
    REQUIRE_SHARED();
    const auto all = scan_folder("mr_siemens_12bit_dirty_high_bits");
    ASSERT_EQ(all.size(), 3u);
    for (int n = 2; n <= 4; ++n) {
        SCOPED_TRACE(numbered(n));
        const SeriesInfo* s = by_number(all, n);
        ASSERT_NE(s, nullptr);
        const auto im = import_series(*s);
        // dcm2niix v1.0.20220720 masks to 12 bits but does not sign-extend PixelRepresentation 1
        // (it writes 0x0F0F = 3855 where the DICOM value is -241, MANIFEST); the reference is
        // sign-extended from bit 11 before comparing.
        // The scanner wrote 42 words above bit 11; series 3 adds the author's 0xFFFF stripes
        const Warning* junk = find_warning(im.warnings, WarningKind::JunkHighBits);
        ASSERT_NE(junk, nullptr);
        EXPECT_EQ(junk->count, n == 3 ? 170 : 42);  // signed 0xFFFF is a sign extension (-1)
        test::ValueCompare vc;
        if (n == 4) vc.fix_reference = [](double r) { return r >= 2048 ? r - 4096 : r; };
        test::expect_matches(
            im.volume, test::read_nifti(reference("mr_siemens_12bit_dirty_high_bits", numbered(n))),
            Compare::Full, vc);
    }
}

TEST(ReferenceSeries, DeflateImageDecodesWithExplicitNoGeometryWarning) {
    REQUIRE_SHARED();
    const auto all = scan_folder("ot_deflate_single_image");
    ASSERT_EQ(all.size(), 1u);
    ASSERT_NE(find_warning(all[0].warnings, WarningKind::NoGeometry), nullptr);
    const auto im = import_series(all[0]);
    // No geometry: dcm2niix's affine is its own convention (unit, row axis flipped), so the
    // voxels are compared under that flip and the affine is not compared.
    const auto ref = test::read_nifti(reference("ot_deflate_single_image", ".nii"));
    ASSERT_EQ(ref.values.size(), im.volume.size());
    std::int64_t bad = 0;
    for (std::int64_t j = 0; j < ref.dim[1]; ++j)
        for (std::int64_t i = 0; i < ref.dim[0]; ++i)
            bad += ref.values[static_cast<std::size_t>(j * ref.dim[0] + i)] !=
                   im.volume.at(i, ref.dim[1] - 1 - j, 0);
    EXPECT_EQ(bad, 0);
}

TEST(ReferenceSeries, FragmentedJpeg2000SagittalMatches) {
    REQUIRE_SHARED();
    const auto all = scan_folder("mr_siemens_t1_sag_j2k_fragmented");
    ASSERT_EQ(all.size(), 1u);
    EXPECT_EQ(all[0].orientation, "sagittal");
    import_matching(all[0], "mr_siemens_t1_sag_j2k_fragmented", "_6001.nii");
}

}  // namespace
