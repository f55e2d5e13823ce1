// SPDX-License-Identifier: Apache-2.0 — libs/volume/test/source_test.cpp: the one volume source's
// series rule and gridding step (planecast/volume/source.hpp, issue 13 point 1).
#include <gtest/gtest.h>

#include <planecast/volume/source.hpp>

namespace {

namespace pv = planecast::volume;
namespace dicom = planecast::dicom;
using planecast::core::Vec3;

dicom::SeriesInfo series(const char* modality, int slices,
                         dicom::SeriesKind kind = dicom::SeriesKind::ImageStack,
                         const char* unsupported = "") {
    dicom::SeriesInfo s;
    s.meta.modality = modality;
    s.kind = kind;
    s.unsupported = unsupported;
    s.slices.resize(static_cast<std::size_t>(slices));
    return s;
}

TEST(VolumeSource, ChoosesTheCtStackWithTheMostSlices) {
    // CT beats a larger MR; the larger CT wins; ties go to the first in scan order
    EXPECT_EQ(pv::choose_series({series("MR", 90), series("CT", 20), series("CT", 30)}), 2u);
    EXPECT_EQ(pv::choose_series({series("CT", 30), series("CT", 30)}), 0u);
    // Without CT: the importable stack with the most slices, of any modality
    EXPECT_EQ(pv::choose_series({series("MR", 10), series("PT", 40), series("MR", 40)}), 1u);
}

TEST(VolumeSource, NeverChoosesColourDocumentsOrRefusedStacks) {
    const auto colour = series("OT", 0, dicom::SeriesKind::ColourImages, "colour");
    const auto pdf = series("DOC", 0, dicom::SeriesKind::Documents, "document");
    const auto mosaic = series("CT", 99, dicom::SeriesKind::ImageStack, "Siemens mosaic");
    EXPECT_EQ(pv::choose_series({colour, mosaic, series("MR", 5), pdf}), 2u);
    EXPECT_FALSE(pv::choose_series({colour, mosaic, pdf}).has_value());
    EXPECT_FALSE(pv::choose_series({}).has_value());
}

planecast::core::Volume stack(int nz) {
    planecast::core::Geometry g;
    g.extent = {4, 3, nz};
    g.spacing = {1.0, 1.0, 2.0};
    auto v = planecast::core::Volume::make_int16(g);
    for (std::int64_t k = 0; k < nz; ++k)
        for (std::int64_t j = 0; j < 3; ++j)
            for (std::int64_t i = 0; i < 4; ++i) v.set(i, j, k, double(10 * k + j + i));
    return v;
}

TEST(VolumeSource, GridKeepsARegularStackAsAcquiredOnlyWhenAsked) {
    const std::vector<Vec3> even{{0, 0, 0}, {0, 0, 2}, {0, 0, 4}, {0, 0, 6}};
    const std::vector<Vec3> gap{{0, 0, 0}, {0, 0, 2}, {0, 0, 6}, {0, 0, 8}};
    EXPECT_FALSE(pv::positions_irregular(stack(4).geometry(), even));
    EXPECT_TRUE(pv::positions_irregular(stack(4).geometry(), gap));
    pv::SourceOptions o;
    o.threads = 1;
    o.grid = pv::SourceGrid::AcquiredUnlessIrregularOrSheared;
    bool resampled = true;
    const auto kept = pv::grid_stack(stack(4), even, o, resampled);
    EXPECT_FALSE(resampled);
    EXPECT_EQ(kept.volume.geometry().extent, stack(4).geometry().extent);
    EXPECT_TRUE(kept.transform.engine.empty());
    // An irregular stack is gridded at its true positions: 0..8 mm at the smallest gap (2 mm)
    const auto fixed = pv::grid_stack(stack(4), gap, o, resampled);
    EXPECT_TRUE(resampled);
    EXPECT_TRUE(fixed.transform.irregular);
    EXPECT_EQ(fixed.volume.geometry().extent[2], 5);
    EXPECT_EQ(fixed.volume.at(1, 1, 2), 17.0);  // 4 mm: halfway between 12 (2 mm) and 22 (6 mm)
    // Acquired keeps even the irregular stack, as stored
    o.grid = pv::SourceGrid::Acquired;
    const auto stored = pv::grid_stack(stack(4), gap, o, resampled);
    EXPECT_FALSE(resampled);
    EXPECT_EQ(stored.volume.geometry().extent, stack(4).geometry().extent);
    EXPECT_EQ(stored.volume.at(1, 1, 2), stack(4).at(1, 1, 2));
    // A sheared (tilted) regular stack is resampled for the LPS views, kept for acquired
    auto tilted = stack(4);
    tilted.geometry().direction =
        planecast::core::Mat3::from_columns({1, 0, 0}, {0, 0.9483237, -0.3173047}, {0, 0, 1});
    pv::grid_stack(tilted, even, o, resampled);
    EXPECT_FALSE(resampled);
    o.grid = pv::SourceGrid::AcquiredUnlessIrregularOrSheared;
    pv::grid_stack(tilted, even, o, resampled);
    EXPECT_TRUE(resampled);
    // Lps grids even a regular stack (here the identity: the same voxels)
    o.grid = pv::SourceGrid::Lps;
    const auto lps = pv::grid_stack(stack(4), even, o, resampled);
    EXPECT_TRUE(resampled);
    EXPECT_FALSE(lps.transform.engine.empty());
    EXPECT_EQ(lps.volume.at(3, 2, 3), stack(4).at(3, 2, 3));
}

}  // namespace
