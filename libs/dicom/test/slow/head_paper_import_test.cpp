// SPDX-License-Identifier: Apache-2.0 — libs/dicom/test/slow/head_paper_import_test.cpp: the
// paper's 512 × 512 × 295 head study round-trips (uncompressed and JPEG-LS): geometry as declared
// and the analytic phantom on every 7th voxel. Slow label: writes and reads ~150 MB per variant.
#include <cmath>

#include "../synthetic_fixture.hpp"
#include <gtest/gtest.h>

#include <planecast/dicom/series.hpp>
#include <planecast/dicom/write.hpp>
#include <planecast/phantom/phantom.hpp>
#include <planecast/phantom/scene.hpp>

namespace {

namespace fs = std::filesystem;
using namespace planecast;
using namespace planecast::dicom;

void round_trip(phantom::TransferSyntax syntax) {
    auto scene = phantom::read_scene(fs::path(PLANECAST_SOURCE_DIR) / "data-synthetic" / "scenes" /
                                     "head-paper.json");
    scene.storage.syntax = syntax;
    test::TempDir dir;
    write_study(scene, dir.path());
    ScanReport report;
    const auto all = scan(dir.path(), report);
    ASSERT_EQ(all.size(), 1u);
    EXPECT_TRUE(all[0].warnings.empty());
    const auto im = import_series(all[0]);
    const auto& g = im.volume.geometry();
    EXPECT_EQ(g.extent, scene.geometry.extent);
    EXPECT_NEAR(core::norm(g.origin - scene.geometry.origin), 0.0, 1e-3);
    EXPECT_NEAR(g.spacing.z, scene.geometry.spacing.z, 1e-4);
    const auto& st = scene.storage;
    const core::Affine to_lps = g.index_to_patient();
    std::int64_t bad = 0;
    for (std::int64_t k = 0; k < g.extent[2]; k += 7)
        for (std::int64_t j = 0; j < g.extent[1]; j += 7)
            for (std::int64_t i = 0; i < g.extent[0]; i += 7) {
                const core::Vec3 p = to_lps.apply(
                    {static_cast<double>(i), static_cast<double>(j), static_cast<double>(k)});
                const double expect =
                    st.slope * stored_value(st, phantom::hu_at(scene.anatomy, p)) + st.intercept;
                bad += std::abs(im.volume.at(i, j, k) - expect) > 1e-4;
            }
    EXPECT_EQ(bad, 0);
}

TEST(HeadPaperImport, UncompressedMatchesThePhantom) {
    round_trip(phantom::TransferSyntax::ExplicitLittle);
}

TEST(HeadPaperImport, JpegLsMatchesThePhantom) {
    round_trip(phantom::TransferSyntax::JpegLsLossless);
}

}  // namespace
