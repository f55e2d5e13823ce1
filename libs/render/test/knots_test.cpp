// SPDX-License-Identifier: Apache-2.0 — libs/render/test/knots_test.cpp: the `knots` step mode
// (issue 12, SPEC §6): MIP/MinIP/average of the plane reconstruction over its knots, domain-face
// knots included. Knot MIP bounds the plane sampler's MIP at any step from above (MinIP from
// below), the plane sampler converges to it as the step → 0, and the SPEC §9 hard cases stay
// finite, deterministic, and identical on the SIMD and scalar paths.
#include <cmath>
#include <cstdio>
#include <cstring>

#include "test_util.hpp"
#include <gtest/gtest.h>

#include <planecast/core/error.hpp>
#include <planecast/phantom/phantom.hpp>
#include <planecast/testing/phantom_volume.hpp>

namespace planecast::render::test {
namespace {

using planecast::testing::small_phantom;

core::Volume blob() {
    return make_field({24, 22, 20}, {1.0, 1.1, 1.3}, [](double i, double j, double k) {
        const double r = std::hypot(i - 11.5, j - 10.0, k - 9.0);
        return 1600.0 * std::exp(-r * r / 60.0) - 1000.0 + 40.0 * std::sin(0.9 * i + 0.4 * k);
    });
}

// Grey ramp over the volume's range: every channel is monotone in the value
window::TransferFunction monotone(const core::Volume& v) {
    float lo = 1e30f, hi = -1e30f;
    for (float x : v.float32()) lo = std::min(lo, x), hi = std::max(hi, x);
    return ramp_tf(lo - 1.0, hi + 1.0, 1.0);
}

double rmse(const RenderResult& a, const RenderResult& b) {
    double s = 0;
    for (std::size_t i = 0; i < a.rgba.size(); ++i) {
        const double d = static_cast<double>(a.rgba[i]) - b.rgba[i];
        s += d * d;
    }
    return std::sqrt(s / static_cast<double>(a.rgba.size()));
}

std::vector<SamplerConfig> plane_configs() {
    std::vector<SamplerConfig> out;
    for (const SamplerConfig& c : all_configs())
        if (c.sampler == SamplerKind::Plane && !c.crossings) out.push_back(c);
    return out;
}

RenderSettings knots(const SamplerConfig& c, Mode m) {
    RenderSettings s = c.settings(1.0);
    s.step_mode = StepMode::Knots;
    s.mode = m;
    return s;
}

TEST(Knots, MipIsAtLeastThePlaneSamplersAtAnyStepAndMinipAtMost) {
    const core::Volume head = small_phantom(phantom::Anatomy::Head, {40, 44, 40}, {5.0, 5.0, 5.5});
    const core::Volume b = blob();
    for (const core::Volume* vol : {&head, &b}) {
        Renderer r(*vol);
        const window::TransferFunction tf = monotone(*vol);
        for (const SamplerConfig& cfg : plane_configs()) {
            for (Mode m : {Mode::Mip, Mode::Minip}) {
                // Perspective from outside (rays leave through every face) and from inside
                for (double dist : {0.0, 1.0}) {
                    const Camera cam =
                        patient_view_camera(vol->geometry(), PatientView::Inferior, 30.0, 20.0,
                                            Projection::Perspective, 40.0, dist);
                    RenderSettings ks = knots(cfg, m);
                    ks.width = 24, ks.height = 20;
                    const RenderResult k = r.render(cam, tf, ks);
                    for (double step : {2.0, 0.7, 0.3, 0.05}) {
                        RenderSettings s = cfg.settings(step);
                        s.width = ks.width, s.height = ks.height;
                        s.mode = m;
                        const RenderResult p = r.render(cam, tf, s);
                        int bad = 0;
                        for (std::size_t i = 0; i < k.rgba.size(); ++i) {
                            const float d = k.rgba[i] - p.rgba[i];
                            bad += (m == Mode::Mip ? d < -1e-5f : d > 1e-5f) ? 1 : 0;
                        }
                        EXPECT_EQ(bad, 0) << cfg.name << " " << to_string(m) << " step " << step
                                          << " dist " << dist;
                    }
                }
            }
        }
    }
}

TEST(Knots, EqualThePlaneSamplersStepToZeroLimitOnTheSmallPhantoms) {
    struct Case {
        const char* name;
        phantom::Anatomy anatomy;
        std::array<std::int64_t, 3> ext;
        core::Vec3 spacing;
    };
    for (const Case& c : {Case{"head", phantom::Anatomy::Head, {40, 44, 40}, {5.0, 5.0, 5.5}},
                          Case{"heart", phantom::Anatomy::Heart, {40, 40, 16}, {4.0, 4.0, 8.0}}}) {
        const core::Volume vol = small_phantom(c.anatomy, c.ext, c.spacing);
        Renderer r(vol);
        const window::TransferFunction tf = monotone(vol);
        const Camera cam = patient_view_camera(vol.geometry(), PatientView::Anterior, 30, 20,
                                               Projection::Orthographic);
        for (const SamplerConfig& cfg : plane_configs()) {
            for (Mode m : {Mode::Mip, Mode::Minip, Mode::Average}) {
                RenderSettings ks = knots(cfg, m);
                ks.width = ks.height = 16;
                const RenderResult k = r.render(cam, tf, ks);
                double prev = 1e30;
                std::printf("[%s %s %s] step: rmse vs knots\n", c.name, cfg.name.c_str(),
                            to_string(m));
                for (double step : {1.0, 0.25, 0.0625, 0.015625}) {
                    RenderSettings s = cfg.settings(step);
                    s.width = s.height = 16;
                    s.mode = m;
                    const double e = rmse(r.render(cam, tf, s), k);
                    std::printf("  %.6f: %.3e\n", step, e);
                    EXPECT_TRUE(e < prev || e < 2e-5) << cfg.name << " " << step << ": " << e;
                    prev = e;
                }
                EXPECT_LT(prev, 5e-4) << c.name << " " << cfg.name << " " << to_string(m);
            }
        }
    }
}

TEST(Knots, HardCasesAreFiniteDeterministicAndSimdMatchesScalar) {
    std::vector<core::Volume> vols;
    const auto wave = [](double i, double j, double k) {
        return 300.0 * std::sin(0.8 * i + 0.5 * j - 0.3 * k) + 50.0 * k;
    };
    for (std::array<std::int64_t, 3> e :
         {std::array<std::int64_t, 3>{1, 5, 6}, {2, 2, 2}, {7, 1, 1}, {1, 1, 1}, {9, 8, 3}})
        vols.push_back(make_field(e, {0.3, 0.3, 5.0}, wave));
    vols.push_back(blob());
    for (const core::Volume& vol : vols) {
        Renderer r(vol);
        const window::TransferFunction tf = ramp_tf(-400, 600, 1.0);
        for (const SamplerConfig& cfg : plane_configs()) {
            for (Mode m : {Mode::Mip, Mode::Minip, Mode::Average}) {
                for (PatientView view :
                     {PatientView::Superior, PatientView::Anterior, PatientView::Left}) {
                    for (Projection proj : {Projection::Orthographic, Projection::Perspective}) {
                        const Camera cam = patient_view_camera(vol.geometry(), view, 0.0, 0.0,
                                                               proj);  // axis-aligned rays
                        RenderSettings s = knots(cfg, m);
                        s.width = 12, s.height = 10;
                        s.threads = 1;
                        const RenderResult a = r.render(cam, tf, s);
                        ASSERT_TRUE(all_finite(a)) << cfg.name;
                        s.threads = 2;
                        EXPECT_TRUE(same_bits(a, r.render(cam, tf, s))) << cfg.name;
                        s.simd = false;
                        EXPECT_TRUE(same_bits(a, r.render(cam, tf, s))) << cfg.name;
                        s.simd = true;
                        s.effects.empty_space_skipping = true;
                        EXPECT_TRUE(same_bits(a, r.render(cam, tf, s)))
                            << cfg.name << " skipping " << to_string(m);
                    }
                }
            }
        }
    }
}

TEST(Knots, RefusedWhereTheyDoNotApply) {
    RenderSettings s;
    s.step_mode = StepMode::Knots;
    s.mode = Mode::Mip;
    EXPECT_THROW(validate(s), Error);  // trilinear
    s.sampler = SamplerKind::Plane;
    EXPECT_NO_THROW(validate(s));
    s.mode = Mode::Composite;
    EXPECT_THROW(validate(s), Error);
    s.mode = Mode::Mip;
    s.step_mode = StepMode::Crossings;  // crossings too need the plane sampler
    s.sampler = SamplerKind::Trilinear;
    EXPECT_THROW(validate(s), Error);
    EXPECT_STREQ(to_string(StepMode::Knots), "knots");
    EXPECT_EQ(parse_step_mode("crossings"), StepMode::Crossings);
    EXPECT_EQ(parse_step_mode("0.5"), std::nullopt);
}

}  // namespace
}  // namespace planecast::render::test
