// SPDX-License-Identifier: Apache-2.0 — libs/dicom/test/phantom_roundtrip_test.cpp: every small
// phantom scene is written as DICOM, scanned and imported; voxels equal the analytic phantom
// quantised as stored, and exactly the warnings the scene's effects call for are raised (issue 3,
// item 2).
#include <algorithm>
#include <cmath>
#include <set>

#include "synthetic_fixture.hpp"
#include <gtest/gtest.h>

#include <planecast/dicom/series.hpp>
#include <planecast/dicom/write.hpp>
#include <planecast/phantom/phantom.hpp>
#include <planecast/phantom/scene.hpp>

namespace {

namespace fs = std::filesystem;
using namespace planecast;
using namespace planecast::dicom;

const fs::path kScenes = fs::path(PLANECAST_SOURCE_DIR) / "data-synthetic" / "scenes";

std::vector<std::string> small_scenes() {
    std::vector<std::string> names;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(kScenes, ec)) {
        if (e.path().extension() != ".json") continue;
        try {
            const auto s = phantom::read_scene(e.path());
            if (s.geometry.voxel_count() <= 64 * 64 * 64) names.push_back(e.path().stem().string());
        } catch (const Error&) {
            names.push_back(e.path().stem().string());  // let the test report the parse error
        }
    }
    std::sort(names.begin(), names.end());
    return names;
}

std::set<WarningKind> kinds(const std::vector<Warning>& ws) {
    std::set<WarningKind> k;
    for (const auto& w : ws) k.insert(w.kind);
    return k;
}

const Warning* find(const std::vector<Warning>& ws, WarningKind k) {
    for (const auto& w : ws)
        if (w.kind == k) return &w;
    return nullptr;
}

class PhantomRoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(PhantomRoundTrip, ImportEqualsPhantomAndWarnsExactlyTheEffects) {
    const phantom::Scene scene = phantom::read_scene(kScenes / (GetParam() + ".json"));
    test::TempDir dir;
    write_study(scene, dir.path(), 2);
    ScanReport report;
    const auto all = scan(dir.path(), report);
    const SeriesInfo* main = nullptr;
    for (const auto& s : all)
        if (s.meta.series_number == scene.identity.series_number) main = &s;
    ASSERT_NE(main, nullptr) << "main series not found";

    // Exactly the warnings the scene's effects call for
    const auto& acq = scene.acquisition;
    std::set<WarningKind> expect_kinds;
    if (acq.tilt_deg != 0.0) expect_kinds.insert(WarningKind::GantryTilt);
    if (!acq.missing_slices.empty()) expect_kinds.insert(WarningKind::MissingSlice);
    if (!acq.duplicate_slices.empty()) expect_kinds.insert(WarningKind::DuplicatePosition);
    if (!acq.slice_offsets_mm.empty()) expect_kinds.insert(WarningKind::IrregularSpacing);
    if (acq.padding_fov_mm > 0.0) expect_kinds.insert(WarningKind::PixelPadding);
    EXPECT_EQ(kinds(main->warnings), expect_kinds);
    std::set<WarningKind> expect_notes;
    if (scene.extras.localizer) expect_notes.insert(WarningKind::LocalizerSkipped);
    if (scene.extras.structured_report) expect_notes.insert(WarningKind::NonImageSkipped);
    EXPECT_EQ(kinds(report.notes), expect_notes);
    EXPECT_EQ(all.size(), scene.extras.second_series ? 2u : 1u);

    // The numbers carried by the warnings
    const core::Affine grid = scene.geometry.index_to_patient();
    if (const Warning* w = find(main->warnings, WarningKind::GantryTilt)) {
        EXPECT_NEAR(w->value, std::abs(acq.tilt_deg), 0.01);
    }
    if (const Warning* w = find(main->warnings, WarningKind::MissingSlice)) {
        ASSERT_TRUE(w->position.has_value());
        const core::Vec3 before =
            grid.apply({0, 0, static_cast<double>(acq.missing_slices[0] - 1)});
        EXPECT_NEAR(core::norm(*w->position - before), 0.0, 1e-3);
        EXPECT_EQ(w->count, static_cast<std::int64_t>(acq.missing_slices.size()));
    }
    if (const Warning* w = find(main->warnings, WarningKind::DuplicatePosition)) {
        ASSERT_TRUE(w->position.has_value());
        const core::Vec3 at = grid.apply({0, 0, static_cast<double>(acq.duplicate_slices[0])});
        EXPECT_NEAR(core::norm(*w->position - at), 0.0, 1e-3);
    }

    // Geometry: in-plane axes and spacing as declared; every slice where the plan put it
    const auto& g = main->geometry;
    for (int c = 0; c < 2; ++c) {
        EXPECT_NEAR(g.spacing[c], scene.geometry.spacing[c], 1e-6);
        EXPECT_NEAR(core::norm(g.direction.column(c) - scene.geometry.direction.column(c)), 0.0,
                    1e-6);
    }
    if (acq.missing_slices.empty() && acq.slice_offsets_mm.empty()) {
        EXPECT_NEAR(core::norm(g.origin - scene.geometry.origin), 0.0, 1e-3);
        EXPECT_NEAR(g.spacing.z, scene.geometry.spacing.z, 1e-4);
        EXPECT_NEAR(core::norm(g.direction.column(2) - scene.geometry.direction.column(2)), 0.0,
                    1e-6);
        EXPECT_EQ(g.extent[2], scene.geometry.extent[2]);
    }

    // Voxels: the analytic phantom at each slice's own position, quantised as the writer stores
    const auto im = import_series(*main);
    if (acq.noise_sd_hu > 0.0 || acq.partial_volume_points > 0) return;  // not analytic
    const auto& st = scene.storage;
    std::int64_t bad = 0, padded = 0;
    for (std::int64_t k = 0; k < g.extent[2]; ++k) {
        const core::Vec3 p0 = main->slices[static_cast<std::size_t>(k)].position;
        for (std::int64_t j = 0; j < g.extent[1]; ++j)
            for (std::int64_t i = 0; i < g.extent[0]; ++i) {
                const core::Vec3 p = p0 + g.direction.column(0) * (i * g.spacing.x) +
                                     g.direction.column(1) * (j * g.spacing.y);
                const double hu = phantom::hu_at(scene.anatomy, p);
                const double expect = st.slope * stored_value(st, hu) + st.intercept;
                const double ours = im.volume.at(i, j, k);
                if (acq.padding_fov_mm > 0.0 && ours == -1024.0 && expect != ours) {
                    ++padded;
                    continue;
                }
                if (std::abs(ours - expect) > 1e-4) {
                    if (bad < 3)
                        ADD_FAILURE() << "voxel (" << i << "," << j << "," << k << "): phantom "
                                      << expect << ", imported " << ours;
                    ++bad;
                }
            }
    }
    EXPECT_EQ(bad, 0);
    if (acq.padding_fov_mm > 0.0) {
        EXPECT_GT(padded, 0) << "padding mapped to -1024 HU";
    }
}

INSTANTIATE_TEST_SUITE_P(Scenes, PhantomRoundTrip, ::testing::ValuesIn(small_scenes()),
                         [](const ::testing::TestParamInfo<std::string>& p) {
                             std::string n = p.param;
                             std::replace(n.begin(), n.end(), '-', '_');
                             return n;
                         });

}  // namespace
