// SPDX-License-Identifier: Apache-2.0 — libs/dicom/test/series_contract_test.cpp: the observable
// contract of scan/import on synthetic series: sort by IPP, spacing and shear from positions, HU
// scaling, masking, padding, warnings, codecs (cf. ITK's GDCMSeriesFileNamesContractGTest).
#include <cmath>

#include "synthetic_fixture.hpp"
#include <dcmtk/dcmdata/dcrleerg.h>
#include <dcmtk/dcmjpeg/djencode.h>
#include <dcmtk/dcmjpls/djencode.h>
#include <gtest/gtest.h>

#include <planecast/dicom/report_json.hpp>
#include <planecast/dicom/series.hpp>

namespace {

namespace fs = std::filesystem;
using namespace planecast;
using namespace planecast::dicom;
using namespace planecast::dicom::test;  // Slice, TempDir, find

TEST(SeriesContract, SortsByPositionNotNameAndAppliesRescale) {
    TempDir t;
    const int order[] = {3, 0, 4, 1, 2};  // file names disagree with positions
    for (int i = 0; i < 5; ++i) {
        Slice s;
        s.z = 2.0 * order[i];
        test::write_slice(t.path() / ("a" + std::to_string(i) + ".dcm"), s);
    }
    ScanReport r;
    const auto series = scan(t.path(), r);
    ASSERT_EQ(series.size(), 1u);
    const auto& g = series[0].geometry;
    EXPECT_EQ(g.extent[0], 6);
    EXPECT_EQ(g.extent[1], 8);
    EXPECT_EQ(g.extent[2], 5);
    EXPECT_DOUBLE_EQ(g.spacing.x, 0.75);  // column spacing = PixelSpacing[1]
    EXPECT_DOUBLE_EQ(g.spacing.y, 0.5);
    EXPECT_NEAR(g.spacing.z, 2.0, 1e-9);
    EXPECT_NEAR(g.origin.z, 0.0, 1e-9);
    EXPECT_TRUE(series[0].warnings.empty());
    const auto im = import_series(series[0]);
    ASSERT_EQ(im.volume.type(), core::VoxelType::Int16);
    for (int k = 0; k < 5; ++k) {
        Slice ref;
        ref.z = 2.0 * k;
        EXPECT_EQ(im.volume.at(2, 3, k), test::default_value(ref, 2, 3) - 1024) << k;
    }
}

TEST(SeriesContract, TiltedStackKeepsItsShearAndReportsTheAngle) {
    TempDir t;
    const double tilt = 20.0 * 3.14159265358979 / 180.0;
    // Rows tilted about x; slices advance along patient z only (gantry tilt)
    const std::string iop =
        "1\\0\\0\\0\\" + std::to_string(std::cos(tilt)) + "\\" + std::to_string(-std::sin(tilt));
    for (int k = 0; k < 4; ++k) {
        Slice s;
        s.orientation = iop;
        s.z = 3.0 * k;
        test::write_slice(t.path() / ("t" + std::to_string(k) + ".dcm"), s);
    }
    ScanReport r;
    const auto series = scan(t.path(), r);
    ASSERT_EQ(series.size(), 1u);
    const Warning* w = find(series[0].warnings, WarningKind::GantryTilt);
    ASSERT_NE(w, nullptr);
    EXPECT_NEAR(w->value, 20.0, 0.01);
    const auto& g = series[0].geometry;
    EXPECT_NEAR(g.spacing.z, 3.0, 1e-9);
    EXPECT_NEAR(g.direction.column(2).z, 1.0, 1e-9);  // k axis = slice offset, not the normal
    EXPECT_FALSE(g.is_orthonormal());
}

TEST(SeriesContract, MissingDuplicateAndIrregularSlicesAreWarned) {
    TempDir t;
    const double zs[] = {0, 1, 2, 4, 5, 5, 6.5, 7.5};
    int i = 0;
    for (double z : zs) {
        Slice s;
        s.z = z;
        test::write_slice(t.path() / ("s" + std::to_string(i++) + ".dcm"), s);
    }
    ScanReport r;
    const auto series = scan(t.path(), r);
    ASSERT_EQ(series.size(), 1u);
    const auto& ws = series[0].warnings;
    const Warning* gap = find(ws, WarningKind::MissingSlice);
    ASSERT_NE(gap, nullptr);
    EXPECT_EQ(gap->count, 1);
    EXPECT_NEAR(gap->position->z, 2.0, 1e-9);
    const Warning* dup = find(ws, WarningKind::DuplicatePosition);
    ASSERT_NE(dup, nullptr);
    EXPECT_NEAR(dup->position->z, 5.0, 1e-9);
    const Warning* irr = find(ws, WarningKind::IrregularSpacing);
    ASSERT_NE(irr, nullptr);
    EXPECT_NEAR(irr->value, 1.5, 1e-9);
    EXPECT_EQ(series[0].slices.size(), 7u);
}

TEST(SeriesContract, TwoSeriesUidsAndAStrayLocalizerAreSeparated) {
    TempDir t;
    for (int k = 0; k < 4; ++k) {
        Slice a;
        a.z = k;
        test::write_slice(t.path() / ("a" + std::to_string(k) + ".dcm"), a);
        Slice b;
        b.series_uid = "1.2.826.0.1.3680043.9.7433.1.2";
        b.series_number = 2;
        b.z = k;
        test::write_slice(t.path() / ("b" + std::to_string(k) + ".dcm"), b);
    }
    Slice loc;  // same UID as series 1, sagittal: inconsistent with the stack
    loc.orientation = "0\\1\\0\\0\\0\\-1";
    test::write_slice(t.path() / "loc.dcm", loc);
    ScanReport r;
    const auto series = scan(t.path(), r);
    ASSERT_EQ(series.size(), 2u);
    EXPECT_EQ(series[0].slices.size(), 4u);
    EXPECT_EQ(series[1].slices.size(), 4u);
    EXPECT_NE(find(r.notes, WarningKind::LocalizerSkipped), nullptr);
}

TEST(SeriesContract, JunkHighBitsAreMaskedAndSignedValuesSignExtended) {
    TempDir t;
    Slice s;
    s.rows = 1;
    s.columns = 4;
    s.pixel_representation = 1;
    s.intercept = 0.0;
    s.pixels = {0xF0FF, 0x0F0F, 0xFFFF, 0x0001};  // 12 bits stored: 0xFF, -241, -1, 1
    test::write_slice(t.path() / "x.dcm", s);
    ScanReport r;
    const auto im = import_series(scan(t.path(), r).at(0));
    EXPECT_EQ(im.volume.at(0, 0, 0), 255);
    EXPECT_EQ(im.volume.at(1, 0, 0), -241);
    EXPECT_EQ(im.volume.at(2, 0, 0), -1);
    EXPECT_EQ(im.volume.at(3, 0, 0), 1);
    const Warning* junk = find(im.warnings, WarningKind::JunkHighBits);
    ASSERT_NE(junk, nullptr);
    EXPECT_EQ(junk->count, 1);  // 0xF0FF; 0xFFFF is a plain sign extension
}

TEST(SeriesContract, PaddingSlopeZeroAndFractionalRescale) {
    TempDir t;
    Slice s;
    s.rows = 1;
    s.columns = 3;
    s.pixels = {7, 100, 200};
    s.edit = [](DcmDataset& ds) { ds.putAndInsertUint16(DCM_PixelPaddingValue, 7); };
    test::write_slice(t.path() / "pad.dcm", s);
    ScanReport r;
    auto im = import_series(scan(t.path(), r).at(0));
    EXPECT_EQ(im.volume.at(0, 0, 0), -1024);
    EXPECT_EQ(im.volume.at(1, 0, 0), 100 - 1024);
    EXPECT_NE(find(im.warnings, WarningKind::PixelPadding), nullptr);

    TempDir t2;
    s.edit = nullptr;
    s.slope = 0.0;
    test::write_slice(t2.path() / "zero.dcm", s);
    ScanReport r2;
    const auto series2 = scan(t2.path(), r2);
    EXPECT_NE(find(series2.at(0).warnings, WarningKind::InvalidRescale), nullptr);

    TempDir t3;
    s.slope = 0.5;
    s.intercept = 0.25;
    test::write_slice(t3.path() / "frac.dcm", s);
    ScanReport r3;
    im = import_series(scan(t3.path(), r3).at(0));
    ASSERT_EQ(im.volume.type(), core::VoxelType::Float32);
    EXPECT_FLOAT_EQ(static_cast<float>(im.volume.at(2, 0, 0)), 100.25f);
}

TEST(SeriesContract, EveryTransferSyntaxDecodesToTheSameValues) {
    DJEncoderRegistration::registerCodecs();
    DJLSEncoderRegistration::registerCodecs();
    DcmRLEEncoderRegistration::registerCodecs();
    const E_TransferSyntax syntaxes[] = {
        EXS_LittleEndianImplicit, EXS_BigEndianExplicit, EXS_DeflatedLittleEndianExplicit,
        EXS_RLELossless,          EXS_JPEGProcess14SV1,  EXS_JPEGLSLossless};
    for (const auto ts : syntaxes) {
        TempDir t;
        for (int k = 0; k < 2; ++k) {
            Slice s;
            s.z = k;
            s.syntax = ts;
            test::write_slice(t.path() / ("ts" + std::to_string(k) + ".dcm"), s);
        }
        ScanReport r;
        const auto series = scan(t.path(), r);
        ASSERT_EQ(series.size(), 1u) << DcmXfer(ts).getXferName();
        const auto im = import_series(series[0]);
        Slice ref;
        ref.z = 1;
        EXPECT_EQ(im.volume.at(5, 7, 1), test::default_value(ref, 5, 7) - 1024)
            << DcmXfer(ts).getXferName();
    }
}

TEST(SeriesContract, JsonOutputsCarryNoPatientData) {
    TempDir t;
    test::write_slice(t.path() / "one.dcm", Slice{});
    ScanReport r;
    const auto series = scan(t.path(), r);
    const std::string js =
        scan_json(series, r) + sidecar_json(import_series(series.at(0))) + scan_table(series, r);
    EXPECT_EQ(js.find("Secret"), std::string::npos);
    EXPECT_EQ(js.find("PHI-12345"), std::string::npos);
    EXPECT_NE(js.find("synthetic"), std::string::npos);  // the description is kept
}

}  // namespace
