// SPDX-License-Identifier: Apache-2.0 — testing/volume/resample_truth_test.cpp: resampled voxels of
// in-process tilted / irregular / oblique stacks equal the slice truth
// (planecast/testing/slice_truth.hpp).
#include <cmath>
#include <cstdio>

#include "stack_fixture.hpp"
#include <gtest/gtest.h>

#include <planecast/phantom/phantom.hpp>
#include <planecast/testing/slice_truth.hpp>
#include <planecast/volume/resample.hpp>

using planecast::core::Vec3;
using namespace planecast::volume;
using planecast::volume::testing::Acquisition;
using planecast::volume::testing::make_stack;
using planecast::volume::testing::regular_heights;

namespace {

double head(Vec3 p) { return planecast::phantom::hu_at(planecast::phantom::Anatomy::Head, p); }

// The stack as a scanner describes it: IOP, PixelSpacing and one IPP per slice.
planecast::testing::AcquiredSlices describe(const Stack& s) {
    const auto& g = s.volume.geometry();
    std::vector<Vec3> positions;
    for (std::size_t k = 0; k < s.slice_offsets_mm.size(); ++k)
        positions.push_back(g.origin + s.slice_offsets_mm[k] * g.direction.column(2));
    return planecast::testing::slices_of(s.volume, std::move(positions));
}

struct Case {
    const char* name;
    double tilt_deg, rot_z_deg, rot_x_deg;
    std::vector<double> heights;
    Orientation orientation;
};

class ResampleTruth : public ::testing::TestWithParam<Case> {};
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

}  // namespace

TEST_P(ResampleTruth, EqualsBilinearInBracketingSlicesLinearBetween) {
    const Case& c = GetParam();
    Acquisition acq;
    acq.tilt_deg = c.tilt_deg;
    acq.rot_z_deg = c.rot_z_deg;
    acq.rot_x_deg = c.rot_x_deg;
    acq.heights_mm = c.heights;
    acq.columns = 80, acq.rows = 96;
    acq.pixel_mm = 2.0;
    const Stack in = make_stack(acq, head);
    const auto slices = describe(in);
    ResampleOptions o;
    o.orientation = c.orientation;
    o.spacing.mode = Spacing::Mode::Iso;
    const ResampleResult r = resample(in, o);
    const auto& out = r.volume.geometry();
    const auto to_patient = out.index_to_patient();
    double sum2 = 0.0, max = 0.0;
    std::int64_t n = 0, tissue = 0, outside = 0;
    for (std::int64_t k = 0; k < out.extent[2]; k += 2)
        for (std::int64_t j = 0; j < out.extent[1]; j += 2)
            for (std::int64_t i = 0; i < out.extent[0]; i += 2) {
                const Vec3 p = to_patient.apply({double(i), double(j), double(k)});
                const auto t = planecast::testing::truth_at(slices, p);
                if (!t) {
                    ++outside;
                    continue;
                }
                ++n;
                if (*t <= -500.0) continue;  // tissue only (issue 4, acceptance 2)
                const double d = r.volume.at(i, j, k) - *t;
                sum2 += d * d;
                max = std::max(max, std::abs(d));
                ++tissue;
            }
    const double rms = tissue ? std::sqrt(sum2 / double(tissue)) : 0.0;
    std::printf(
        "[ truth    ] %s: rms %.3f HU, max %.3f HU over %lld tissue voxels (%lld in field, %lld "
        "outside)\n",
        c.name, rms, max, (long long)tissue, (long long)n, (long long)outside);
    EXPECT_GT(tissue, 5000);
    EXPECT_LE(rms, 2.0);
    // Only int16 rounding of the output separates the two (edges included)
    EXPECT_LE(max, 0.5 + 1e-6);
}

INSTANTIATE_TEST_SUITE_P(
    Stacks, ResampleTruth,
    ::testing::Values(
        Case{"tilt_p15", 15, 0, 0, regular_heights(-20, 2.5, 20), Orientation::Keep},
        Case{"tilt_m25", -25, 0, 0, regular_heights(-20, 2.5, 20), Orientation::Keep},
        Case{"tilt_m18p5_lps", -18.5, 0, 0, regular_heights(-20, 2.37, 20), Orientation::Lps},
        Case{"irregular_tilt",
             15,
             0,
             0,
             {-20, -18, -15, -13.5, -10, -8, -5, -4, -1, 2, 4, 5.5},
             Orientation::Keep},
        Case{"missing_slice", 0, 0, 0, {-20, -17, -14, -11, -5, -2, 1, 4, 7}, Orientation::Keep},
        Case{"oblique_tilt_ras", -15, 30, 20, regular_heights(-20, 3, 14), Orientation::Ras}),
    [](const auto& param_info) { return std::string(param_info.param.name); });
