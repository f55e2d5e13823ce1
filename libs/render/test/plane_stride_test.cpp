// SPDX-License-Identifier: Apache-2.0 — libs/render/test/plane_stride_test.cpp: plane stride N
// (issue 12, SPEC §6): knots on every N-th plane of the family are exact values of the field, the
// reconstruction between two knots is the straight line between them, so a field linear along
// the family axis is reproduced at every sample and a quadratic one is off by exactly the
// linear interpolant's error (k − k0)(k0 + N − k).
#include <cmath>

#include "test_util.hpp"
#include <gtest/gtest.h>

#include <planecast/core/error.hpp>

namespace planecast::render::test {
namespace {

// Linear in the z planes (so bilinear in-plane interpolation is exact), free along z.
core::Volume field(const std::function<double(double)>& along_z) {
    return make_field({12, 11, 17}, {1.0, 1.0, 1.5},
                      [&](double i, double j, double k) { return 5.0 * i - 3.0 * j + along_z(k); });
}

std::vector<TracedSample> trace_z(const Renderer& r, int stride, double step,
                                  PlaneInterp interp = PlaneInterp::Bilinear) {
    RenderSettings s;
    s.sampler = SamplerKind::Plane;
    s.plane_family = PlaneFamily::Z;
    s.plane_interp = interp;
    s.plane_stride = stride;
    s.step_mm = step;
    return r.trace({{-10.0, 16.0, -40.0}, core::normalized({3.0, -2.0, 10.0})}, s);
}

TEST(PlaneStride, ReproducesAFieldLinearAlongTheFamilyAxis) {
    const core::Volume vol = field([](double k) { return 7.0 * k; });
    Renderer r(vol);
    for (int n : {1, 2, 4, 8}) {
        for (PlaneInterp interp : {PlaneInterp::Bilinear, PlaneInterp::Paper}) {
            const auto ss = trace_z(r, n, 0.11, interp);
            ASSERT_GT(ss.size(), 100u);
            for (const auto& t : ss) {
                const double truth = 5.0 * t.index[0] - 3.0 * t.index[1] + 7.0 * t.index[2];
                ASSERT_NEAR(t.value, truth, 2e-3) << "stride " << n << " t " << t.t;
            }
        }
    }
}

TEST(PlaneStride, BetweenKnotsIsTheStraightLineBetweenThem) {
    // Along z the field is k²: the line through knots k0 and k0 + N exceeds it by
    // (k − k0)(k0 + N − k). E_z − 1 = 16 is a multiple of every stride, and the ray enters and
    // leaves through the z faces, so the knots are at k = 0, N, 2N, ..., 16.
    const core::Volume vol = field([](double k) { return k * k; });
    Renderer r(vol);
    for (int n : {1, 2, 4, 8}) {
        const auto ss = trace_z(r, n, 0.07);
        ASSERT_GT(ss.size(), 100u);
        double worst = 0;
        for (const auto& t : ss) {
            const double k = t.index[2];
            const double k0 = std::min(n * std::floor(k / n), 16.0 - n);
            const double truth = 5.0 * t.index[0] - 3.0 * t.index[1] + k * k;
            const double expect = truth + (k - k0) * (k0 + n - k);
            ASSERT_NEAR(t.value, expect, 5e-3) << "stride " << n << " k " << k;
            worst = std::max(worst, t.value - truth);
        }
        // ... and the error is the interpolant's: up to (N/2)² at a midpoint
        EXPECT_NEAR(worst, n * n / 4.0, 0.05 * n * n) << "stride " << n;
    }
}

TEST(PlaneStride, StrideOneIsTheDefaultAndBadStridesAreRefused) {
    const core::Volume vol = field([](double k) { return std::sin(k); });
    Renderer r(vol);
    const auto a = trace_z(r, 1, 0.13);
    RenderSettings s;
    s.sampler = SamplerKind::Plane;
    s.plane_family = PlaneFamily::Z;
    s.step_mm = 0.13;
    const auto b = r.trace({{-10.0, 16.0, -40.0}, core::normalized({3.0, -2.0, 10.0})}, s);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i].value, b[i].value);
    for (int bad : {0, -1, kMaxPlaneStride + 1}) {
        s.plane_stride = bad;
        EXPECT_THROW(validate(s), Error) << bad;
    }
}

}  // namespace
}  // namespace planecast::render::test
