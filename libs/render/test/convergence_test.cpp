// SPDX-License-Identifier: Apache-2.0 — libs/render/test/convergence_test.cpp: each sampler
// converges to the limit of its own reconstruction as the step halves (SPEC §6); the plane
// sampler's residual against the trilinear reference levels off, and its level is reported.
#include <cmath>
#include <cstdio>

#include "test_util.hpp"
#include <gtest/gtest.h>

#include <planecast/phantom/phantom.hpp>
#include <planecast/testing/phantom_volume.hpp>

namespace planecast::render::test {
namespace {

using planecast::testing::small_phantom;

struct Case {
    const char* name;
    phantom::Anatomy anatomy;
    std::array<std::int64_t, 3> ext;
    core::Vec3 spacing;
    window::TransferFunction tf;
};

window::TransferFunction soft_tf() {
    window::TransferFunction tf;
    tf.opacity = {{-150, 0.0}, {20, 0.02}, {60, 0.04}, {150, 0.1}, {300, 0.35}, {1000, 0.8}};
    tf.color = {{-150, 0.55, 0.25, 0.15},
                {20, 0.85, 0.55, 0.45},
                {300, 0.9, 0.25, 0.2},
                {1000, 1, 1, 0.95}};
    return tf;
}

class Convergence : public ::testing::TestWithParam<int> {};

TEST_P(Convergence, EachSamplerConvergesToItsOwnLimitAndPlaneResidualLevelsOff) {
    const Case cases[] = {
        {"head", phantom::Anatomy::Head, {40, 44, 40}, {5.0, 5.0, 5.5}, soft_tf()},
        {"heart", phantom::Anatomy::Heart, {40, 40, 16}, {4.0, 4.0, 8.0}, soft_tf()}};
    const Case& c = cases[GetParam()];
    const core::Volume vol = small_phantom(c.anatomy, c.ext, c.spacing);
    double lo = 1e30, hi = -1e30;
    for (float v : vol.float32()) lo = std::min<double>(lo, v), hi = std::max<double>(hi, v);
    // A blank phantom would make every comparison below pass trivially: that is a failure.
    ASSERT_GT(hi - lo, 1.0) << c.name << " phantom is blank: nothing to converge";
    Renderer r(vol);
    const Camera cam = patient_view_camera(vol.geometry(), PatientView::Anterior, 30, 20,
                                           Projection::Orthographic);
    auto render_at = [&](const SamplerConfig& cfg, double step) {
        RenderSettings s = cfg.settings(step);
        s.width = s.height = 16;
        return r.render(cam, c.tf, s);
    };
    const double steps[] = {1.0, 0.5, 0.25, 0.125, 0.0625};
    const double limit_step = 0.0625 / 4;
    const SamplerConfig tri{"trilinear", SamplerKind::Trilinear};
    const RenderResult tri_ref = render_at(tri, limit_step);
    for (const SamplerConfig& cfg : all_configs()) {
        if (cfg.crossings || cfg.name == "plane_x" || cfg.name == "plane_z") continue;  // fixed
        // families x and z behave like y; crossings have no step to refine
        const RenderResult limit = render_at(cfg, limit_step);
        double prev = 1e30;
        std::printf("[%s %s] step: rmse vs own limit | vs trilinear reference\n", c.name,
                    cfg.name.c_str());
        std::vector<double> vs_ref;
        for (double st : steps) {
            const RenderResult img = render_at(cfg, st);
            ASSERT_TRUE(all_finite(img));
            const double e = rmse(img, limit);
            vs_ref.push_back(rmse(img, tri_ref));
            std::printf("  %.4f: %.3e | %.3e\n", st, e, vs_ref.back());
            // Halving the step reduces the error until it is at the float-rounding floor (1e-4)
            EXPECT_TRUE(e < prev * 1.05 || e < 1e-4) << cfg.name << " step " << st << ": " << e;
            prev = e;
        }
        EXPECT_LT(prev, 1e-3) << cfg.name;
        const double level = rmse(limit, tri_ref);
        std::printf("  level (limit vs trilinear reference): %.3e\n", level);
        ::testing::Test::RecordProperty(std::string(c.name) + "_" + cfg.name + "_level",
                                        std::to_string(level));
        if (cfg.sampler == SamplerKind::Plane) {
            // Levels off: the residual at the finest steps is the limit's, not shrinking to 0
            EXPECT_NEAR(vs_ref.back(), level, 0.25 * level + 1e-5) << cfg.name;
            EXPECT_GT(level, 1e-5) << cfg.name << ": plane limit should differ from trilinear";
        } else {
            EXPECT_LT(vs_ref.back(), vs_ref.front());
        }
    }
}

INSTANTIATE_TEST_SUITE_P(HeadAndHeart, Convergence, ::testing::Values(0, 1),
                         [](const auto& p) { return p.param == 0 ? "head" : "heart"; });

}  // namespace
}  // namespace planecast::render::test
