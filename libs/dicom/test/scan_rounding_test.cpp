// SPDX-License-Identifier: Apache-2.0 — libs/dicom/test/scan_rounding_test.cpp: shear is decided
// from the geometry with a tolerance that rounding of the stored decimals cannot exceed (issue 11
// point 2): a double-oblique phantom whose ImagePositionPatient values are rounded to 1–4 decimals
// is an orthogonal stack; a real 1° tilt still is a sheared one.
#include <cmath>
#include <cstdio>
#include <string>

#include "synthetic_fixture.hpp"
#include <dcmtk/dcmdata/dctk.h>
#include <gtest/gtest.h>

#include <planecast/dicom/series.hpp>
#include <planecast/dicom/write.hpp>
#include <planecast/phantom/scene.hpp>

namespace {

namespace fs = std::filesystem;
using namespace planecast;
using namespace planecast::dicom;

// A 20°/20° double-oblique head (as data-synthetic/scenes/oblique.json), stacked along the
// normal: every coordinate of ImagePositionPatient changes from slice to slice.
phantom::Scene oblique_scene() {
    const std::string json = R"({"phantom": "head",
      "geometry": {"extent": [48, 48, 30], "spacing": [0.5, 0.5, 1.25],
        "orientation": [0.939692620786, 0.342020143326, 0.0,
                        -0.321393804843, 0.883022221559, 0.342020143326]},
      "storage": {"rescale_intercept": -1024}})";
    return phantom::parse_scene(json, "oblique", "oblique-rounded");
}

// The same grid axial, with a gantry tilt (IPPs along patient z, IOP tilted about x).
phantom::Scene tilted_scene(double tilt_deg) {
    const std::string json = R"({"phantom": "head",
      "geometry": {"extent": [48, 48, 30], "spacing": [0.5, 0.5, 1.25]},
      "storage": {"rescale_intercept": -1024},
      "acquisition": {"tilt_deg": )" +
                             std::to_string(tilt_deg) + "}}";
    return phantom::parse_scene(json, "tilted", "tilted-rounded");
}

// Rewrites every file's ImagePositionPatient with `decimals` decimals (%.Nf), as scanners do.
void round_positions(const fs::path& dir, int decimals) {
    for (const auto& e : fs::directory_iterator(dir)) {
        DcmFileFormat f;
        ASSERT_TRUE(f.loadFile(e.path().c_str()).good());
        ASSERT_TRUE(f.loadAllDataIntoMemory().good());  // saved over the file it came from
        DcmDataset& ds = *f.getDataset();
        std::string text;
        for (unsigned long i = 0; i < 3; ++i) {
            Float64 v = 0.0;
            ASSERT_TRUE(ds.findAndGetFloat64(DCM_ImagePositionPatient, v, i).good());
            char b[32];
            std::snprintf(b, sizeof b, "%.*f", decimals, v);
            text.append(i ? "\\" : "").append(b);
        }
        ASSERT_TRUE(ds.putAndInsertString(DCM_ImagePositionPatient, text.c_str()).good());
        ASSERT_TRUE(f.saveFile(e.path().c_str(), EXS_LittleEndianExplicit).good());
    }
}

bool has(const std::vector<Warning>& ws, WarningKind k) {
    for (const auto& w : ws)
        if (w.kind == k) return true;
    return false;
}

}  // namespace

TEST(ShearTolerance, PositionsRoundedToOneToFourDecimalsAreNoShear) {
    for (int decimals = 1; decimals <= 4; ++decimals) {
        test::TempDir dir;
        write_study(oblique_scene(), dir.path(), 2);
        round_positions(dir.path(), decimals);
        ScanReport report;
        const auto all = scan(dir.path(), report);
        ASSERT_EQ(all.size(), 1u);
        const SeriesInfo& s = all.front();
        const auto& d = s.geometry.direction;
        const core::Vec3 n = core::normalized(core::cross(d.column(0), d.column(1)));
        const double angle = std::acos(std::min(1.0, core::dot(n, d.column(2))));
        std::printf(
            "[ rounding ] %d decimal(s): stack axis %.3g rad off the normal, orthonormal %d, "
            "GantryTilt warning %d, %zu slices\n",
            decimals, angle, s.geometry.is_orthonormal(1e-9),
            has(s.warnings, WarningKind::GantryTilt), s.slices.size());
        EXPECT_FALSE(has(s.warnings, WarningKind::GantryTilt)) << decimals << " decimals";
        EXPECT_TRUE(s.geometry.is_orthonormal(1e-9)) << decimals << " decimals";
        EXPECT_EQ(s.slices.size(), 30u);
        EXPECT_NEAR(s.geometry.spacing[2], 1.25, 2e-3 + std::pow(10.0, -decimals));
    }
}

TEST(ShearTolerance, ARealOneDegreeTiltIsStillAShear) {
    // 1° over 30 slices of 1.25 mm: 0.63 mm of drift, more than a 0.5 mm pixel
    test::TempDir dir;
    write_study(tilted_scene(1.0), dir.path(), 2);
    round_positions(dir.path(), 2);
    ScanReport report;
    const auto all = scan(dir.path(), report);
    ASSERT_EQ(all.size(), 1u);
    EXPECT_TRUE(has(all.front().warnings, WarningKind::GantryTilt));
    EXPECT_FALSE(all.front().geometry.is_orthonormal(1e-6));
}

TEST(ShearTolerance, OnlyTheTiltedSharedSeriesIsSheared) {
    const fs::path root = fs::path(PLANECAST_SHARED_DIR) / "dicom";
    if (!fs::exists(root)) GTEST_SKIP() << root << " not present";
    for (const auto& e : fs::directory_iterator(root)) {
        if (!e.is_directory()) continue;
        ScanReport report;
        const auto all = scan(e.path(), report);
        for (const auto& s : all) {
            if (!s.importable()) continue;
            const bool tilted = has(s.warnings, WarningKind::GantryTilt);
            std::printf("[ rounding ] %s series %d: %zu slices, sheared %d\n",
                        e.path().filename().c_str(), s.index, s.slices.size(), tilted);
            EXPECT_EQ(tilted, e.path().filename() == "ct_philips_head_tilt_minus18p5")
                << e.path() << " series " << s.index;
        }
    }
}
