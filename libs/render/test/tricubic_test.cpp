// SPDX-License-Identifier: Apache-2.0 — libs/render/test/tricubic_test.cpp: the tricubic
// (Catmull–Rom) sampler's own contracts: exact on quadratic fields away from the faces, linear
// up to the faces, closer to a smooth field than trilinear; SIMD ≡ scalar and 1 ≡ 2 threads for
// every mode and classification; empty-space skipping leaves its image unchanged (it samples
// everything). The shared contract and SPEC §9 hard-case suites run it too (Tricubic/*).
#include <cmath>

#include "test_util.hpp"
#include <gtest/gtest.h>

#include <planecast/core/error.hpp>
#include <planecast/render/camera.hpp>

namespace planecast::render::test {
namespace {

const SamplerConfig kTricubic{"tricubic", SamplerKind::Tricubic};

TEST(Tricubic, ExactOnQuadraticFieldsAwayFromTheFaces) {
    auto f = [](double i, double j, double k) {
        return 5.0 + 0.3 * i * i - 0.2 * i * j + 0.45 * k * k + 1.5 * j - 0.1 * j * k;
    };
    const core::Volume vol = make_field({14, 13, 12}, {0.6, 0.9, 1.2}, f);
    Renderer r(vol);
    int checked = 0;
    for (const core::Vec3 d :
         {core::Vec3{0.47, -0.81, 0.34}, core::Vec3{1, 0.2, 0.05}, core::Vec3{-0.3, 0.9, -0.4}}) {
        for (const auto& s :
             r.trace(ray_through(vol.geometry(), {6.3, 6.1, 5.4}, d), kTricubic.settings(0.17))) {
            bool interior = true;
            for (int a = 0; a < 3; ++a)
                interior =
                    interior && s.index[a] >= 1.0 && s.index[a] <= vol.geometry().extent[a] - 2.0;
            if (!interior) continue;
            ASSERT_NEAR(s.value, f(s.index[0], s.index[1], s.index[2]), 2e-3) << "t=" << s.t;
            ++checked;
        }
    }
    EXPECT_GT(checked, 60);
}

TEST(Tricubic, CloserToASmoothFieldThanTrilinear) {
    auto f = [](double i, double j, double k) {
        return 100.0 * std::sin(0.5 * i) * std::cos(0.4 * j) + 30.0 * std::sin(0.3 * k);
    };
    const core::Volume vol = make_field({20, 18, 16}, {1, 1, 1}, f);
    Renderer r(vol);
    const SamplerConfig tri{"trilinear", SamplerKind::Trilinear};
    double e_cubic = 0, e_tri = 0;
    const core::Ray ray = ray_through(vol.geometry(), {9.3, 8.2, 7.7}, {0.6, -0.5, 0.62});
    for (const auto& s : r.trace(ray, kTricubic.settings(0.1)))
        e_cubic = std::max(e_cubic, std::abs(s.value - f(s.index[0], s.index[1], s.index[2])));
    for (const auto& s : r.trace(ray, tri.settings(0.1)))
        e_tri = std::max(e_tri, std::abs(s.value - f(s.index[0], s.index[1], s.index[2])));
    EXPECT_LT(e_cubic, 0.5 * e_tri) << "tricubic " << e_cubic << " trilinear " << e_tri;
}

TEST(Tricubic, SimdScalarThreadsAndSkippingGiveTheSameImage) {
    const core::Volume vol = int16_blob({24, 22, 20});
    Renderer r(vol);
    const Camera cam = patient_view_camera(vol.geometry(), PatientView::Anterior, 30.0, 20.0,
                                           Projection::Perspective);
    for (const Classification cl :
         {Classification::Post, Classification::Pre, Classification::Preintegrated})
        for (const Mode m : {Mode::Composite, Mode::Mip, Mode::Minip, Mode::Average}) {
            if (m != Mode::Composite && cl != Classification::Post) continue;
            RenderSettings s = kTricubic.settings(0.4);
            s.width = 20, s.height = 18;
            s.classification = cl;
            s.mode = m;
            s.threads = 2;
            const RenderResult a = r.render(cam, ramp_tf(-500, 800), s);
            s.simd = false;
            s.threads = 1;
            const RenderResult b = r.render(cam, ramp_tf(-500, 800), s);
            s.effects.empty_space_skipping = true;
            const RenderResult c = r.render(cam, ramp_tf(-500, 800), s);
            const std::string what = std::string(to_string(cl)) + " " + to_string(m);
            EXPECT_TRUE(same_bits(a, b)) << what;
            EXPECT_TRUE(same_bits(a, c)) << what;
            EXPECT_EQ(a.samples, b.samples) << what;
            EXPECT_GT(a.samples, 1000) << what;
            EXPECT_TRUE(all_finite(a)) << what;
        }
}

TEST(Tricubic, NamedAndRefusedWithPlaneStepModes) {
    EXPECT_EQ(parse_sampler("tricubic"), SamplerKind::Tricubic);
    EXPECT_STREQ(to_string(SamplerKind::Tricubic), "tricubic");
    RenderSettings s = kTricubic.settings(0.5);
    s.mode = Mode::Mip;
    EXPECT_NO_THROW(validate(s));
    s.step_mode = StepMode::Knots;
    EXPECT_THROW(validate(s), Error);
    s.step_mode = StepMode::Crossings;
    EXPECT_THROW(validate(s), Error);
}

}  // namespace
}  // namespace planecast::render::test
