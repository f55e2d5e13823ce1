// SPDX-License-Identifier: Apache-2.0 — libs/render/test/plane_ring_test.cpp: the plane sampler's
// readers of its one crossing source (plane_line.hpp: PlaneLine, KnotRing): the regular-step
// samples are the blend of the very knots the `knots` cursor emits, in both ray directions and at
// steps finer and coarser than the knot spacing (8 samples within 8 ring entries, the AVX2 permute,
// or spread wider, one at a time), and the AVX2 and scalar paths give the same pixels there too,
// also with MIP skipping (the ring restarts after a skipped stretch).
#include <algorithm>
#include <cmath>

#include "test_util.hpp"
#include <gtest/gtest.h>

namespace planecast::render::test {
namespace {

struct Dir {
    const char* name;
    core::Vec3 d;
};
// Along +x, -y, +z, -z (the family axis both ways) and obliquely, both ways
const Dir kDirs[] = {{"+x", {1, 0.13, 0.07}},       {"-y", {0.1, -1, 0.2}},
                     {"+z", {0.05, 0.11, 1}},       {"-z", {-0.2, 0.07, -1}},
                     {"oblique", {0.6, 0.5, 0.62}}, {"-oblique", {-0.5, -0.62, -0.6}}};

core::Ray ray_towards(const core::Geometry& g, core::Vec3 d) {
    const core::Vec3 c{0.5 * (g.extent[0] - 1) * g.spacing.x + 0.3,
                       0.5 * (g.extent[1] - 1) * g.spacing.y - 0.2,
                       0.5 * (g.extent[2] - 1) * g.spacing.z + 0.1};
    const core::Vec3 u = core::normalized(d);
    return {c - 200.0 * u, u};
}

TEST(PlaneRing, RegularStepsAreTheBlendOfTheKnotsOfTheKnotCursor) {
    const core::Volume vol = int16_blob({37, 33, 29});
    Renderer r(vol);
    for (const Dir& dir : kDirs) {
        const core::Ray ray = ray_towards(vol.geometry(), dir.d);
        for (PlaneInterp interp : {PlaneInterp::Bilinear, PlaneInterp::Paper}) {
            for (int stride : {1, 2, 4}) {
                for (bool simd : {true, false}) {
                    RenderSettings ks;
                    ks.sampler = SamplerKind::Plane;
                    ks.plane_interp = interp;
                    ks.plane_stride = stride;
                    ks.step_mode = StepMode::Knots;
                    ks.simd = simd;
                    const auto knots = r.trace(ray, ks);
                    ASSERT_GE(knots.size(), 3u) << dir.name;
                    // steps from a fifth of the knot spacing to several knots per step
                    for (double step : {0.13, 0.37, 1.1, 4.3}) {
                        RenderSettings s = ks;
                        s.step_mode = StepMode::Millimetres;
                        s.step_mm = step;
                        const auto ss = r.trace(ray, s);
                        ASSERT_FALSE(ss.empty());
                        std::size_t b = 1;
                        for (const TracedSample& x : ss) {
                            while (b + 1 < knots.size() && knots[b].t < x.t) ++b;
                            const TracedSample& p = knots[b - 1];
                            const TracedSample& q = knots[b];
                            ASSERT_LE(p.t, x.t + 1e-4) << dir.name;
                            ASSERT_GE(q.t, x.t - 1e-4) << dir.name;
                            const double w = q.t > p.t ? (x.t - p.t) / (q.t - p.t) : 0.0;
                            const double want = p.value + w * (q.value - p.value);
                            EXPECT_NEAR(x.value, want, 1e-2 + 1e-4 * std::abs(q.value - p.value))
                                << dir.name << " stride " << stride << " step " << step << " simd "
                                << simd << " paper " << (interp == PlaneInterp::Paper) << " t "
                                << x.t;
                        }
                    }
                }
            }
        }
    }
}

TEST(PlaneRing, SimdAndScalarGiveTheSamePixelsAtStepsFinerAndCoarserThanTheKnots) {
    const core::Volume vol = int16_blob({37, 33, 29});
    Renderer r(vol);
    const window::TransferFunction tf = ramp_tf(-400, 600, 0.3);
    for (PatientView view : {PatientView::Anterior, PatientView::Posterior, PatientView::Left}) {
        const Camera cam =
            patient_view_camera(vol.geometry(), view, 25, 15, Projection::Perspective);
        for (Mode mode : {Mode::Mip, Mode::Minip, Mode::Average, Mode::Composite}) {
            for (bool skip : {false, true}) {
                for (double step : {0.2, 0.9, 2.5}) {
                    for (int stride : {1, 2, 4}) {
                        RenderSettings s;
                        s.sampler = SamplerKind::Plane;
                        s.plane_stride = stride;
                        s.step_mm = step;
                        s.mode = mode;
                        s.width = 31, s.height = 27;
                        s.effects.empty_space_skipping = skip;
                        const RenderResult a = r.render(cam, tf, s);
                        s.simd = false;
                        const RenderResult b = r.render(cam, tf, s);
                        if (cpu_has_avx2()) {
                            EXPECT_TRUE(ran_simd_and_scalar(a, b));
                        }
                        EXPECT_TRUE(same_bits(a, b))
                            << "view " << static_cast<int>(view) << " mode "
                            << static_cast<int>(mode) << " skip " << skip << " step " << step
                            << " stride " << stride;
                    }
                }
            }
        }
    }
}

}  // namespace
}  // namespace planecast::render::test
