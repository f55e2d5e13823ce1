// SPDX-License-Identifier: Apache-2.0 — libs/volume/test/slow/phantom_scenes_test.cpp: issue 4
// acceptance 1 in-process: resampled tilted / irregular / gapped / oblique stacks equal the
// analytic head phantom away from its sharp edges (slow: ~1 s in Release, a minute under ASan).
#include <cstdio>
#include <string>

#include "../resample_scenes.hpp"
#include <gtest/gtest.h>

using namespace planecast::volume;
using namespace planecast::volume::testing;

namespace {
class ResampleScenes : public ::testing::TestWithParam<Scene> {};
}  // namespace

TEST_P(ResampleScenes, MatchesThePhantomAwayFromEdges) {
    const Scene& s = GetParam();
    const Stack in = make_stack(s.acq, head);
    const ResampleResult r = resample(in, s.options);
    expect_grid_covers_slices(in, r.volume.geometry());
    EXPECT_EQ(r.volume.type(), planecast::core::VoxelType::Int16);
    double max_gap = 0.0;
    for (std::size_t k = 1; k < s.acq.heights_mm.size(); ++k)
        max_gap = std::max(max_gap, s.acq.heights_mm[k] - s.acq.heights_mm[k - 1]);
    const Errors e = compare(in, r, head, std::max(max_gap, s.acq.pixel_mm) + 0.25);
    std::printf("[ scene    ] %s: rms %.3f HU, max %.3f HU over %lld voxels (%lld edge-masked)\n",
                s.name, e.rms, e.max, static_cast<long long>(e.count),
                static_cast<long long>(e.edge_masked));
    EXPECT_GT(e.count, 2000) << "masked " << e.edge_masked;
    EXPECT_LE(e.rms, 2.0);
    EXPECT_LE(e.max, 15.0);
}

INSTANTIATE_TEST_SUITE_P(Scenes, ResampleScenes, ::testing::ValuesIn(scenes()),
                         [](const auto& param_info) { return std::string(param_info.param.name); });
