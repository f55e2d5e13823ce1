// SPDX-License-Identifier: Apache-2.0 — libs/render/test/determinism_effects_test.cpp: identical
// pixels on 1 and 2 threads, and what each declared effect does to the image.
#include <cmath>
#include <cstring>

#include "test_util.hpp"
#include <gtest/gtest.h>

#include <planecast/core/error.hpp>

namespace planecast::render::test {
namespace {

core::Volume blob() {
    return make_field({24, 22, 20}, {1.0, 1.1, 1.3}, [](double i, double j, double k) {
        const double r = std::hypot(i - 11.5, j - 10.0, k - 9.0);
        return 1600.0 * std::exp(-r * r / 60.0) - 1000.0 + 40.0 * std::sin(0.9 * i + 0.4 * k);
    });
}

window::TransferFunction bone() {
    window::TransferFunction tf;
    tf.opacity = {{-100, 0.0}, {150, 0.3}, {300, 0.9}};
    tf.color = {{-100, 0.8, 0.4, 0.3}, {300, 1.0, 0.95, 0.9}};
    tf.gradient_opacity = {{0, 0.0}, {500, 1.0}};
    tf.shading = {true, 0.2, 0.7, 0.3, 15.0};
    return tf;
}

RenderSettings base(SamplerKind k) {
    RenderSettings s;
    s.sampler = k;
    s.width = 40;
    s.height = 36;
    s.step_mm = 0.3;
    return s;
}

Camera view(const core::Volume& v) {
    return patient_view_camera(v.geometry(), PatientView::Anterior, 30, 20,
                               Projection::Perspective);
}

float max_diff(const RenderResult& a, const RenderResult& b) {
    float m = 0;
    for (std::size_t i = 0; i < a.rgba.size(); ++i)
        m = std::max(m, std::abs(a.rgba[i] - b.rgba[i]));
    return m;
}

TEST(Determinism, OneAndTwoThreadsGiveIdenticalPixels) {
    const core::Volume vol = blob();
    Renderer r(vol);
    for (SamplerKind k : {SamplerKind::Trilinear, SamplerKind::Plane}) {
        for (Classification c : {Classification::Post, Classification::Pre}) {
            RenderSettings s = base(k);
            s.classification = c;
            s.effects.shading = true;
            s.effects.gradient_opacity = true;
            s.effects.early_termination = 0.95;
            s.effects.empty_space_skipping = true;
            s.effects.jitter_seed = 42;
            s.threads = 1;
            const RenderResult a = r.render(view(vol), bone(), s);
            s.threads = 2;
            const RenderResult b = r.render(view(vol), bone(), s);
            EXPECT_TRUE(same_bits(a, b)) << to_string(k) << " " << to_string(c);
            EXPECT_EQ(a.samples, b.samples);
            s.threads = 2;
            const RenderResult again = r.render(view(vol), bone(), s);
            EXPECT_TRUE(same_bits(b, again));
        }
    }
}

TEST(Effects, EmptySpaceSkippingKeepsTheImageAndSavesSamples) {
    const core::Volume vol = blob();
    Renderer r(vol);
    for (SamplerKind k : {SamplerKind::Trilinear, SamplerKind::Plane}) {
        for (Mode m : {Mode::Composite, Mode::Mip}) {
            RenderSettings s = base(k);
            s.mode = m;
            const RenderResult plain = r.render(view(vol), bone(), s);
            s.effects.empty_space_skipping = true;
            const RenderResult skip = r.render(view(vol), bone(), s);
            EXPECT_LT(max_diff(plain, skip), 2e-4f) << to_string(k) << " " << to_string(m);
            EXPECT_LT(skip.samples, plain.samples);
        }
    }
}

TEST(Effects, EarlyTerminationStopsOpaqueRays) {
    const core::Volume vol = blob();
    Renderer r(vol);
    RenderSettings s = base(SamplerKind::Trilinear);
    const RenderResult plain = r.render(view(vol), bone(), s);
    s.effects.early_termination = 0.99;
    const RenderResult et = r.render(view(vol), bone(), s);
    EXPECT_LT(et.samples, plain.samples);
    EXPECT_LT(max_diff(plain, et), 0.011f);
}

TEST(Effects, ShadingAndGradientOpacityChangeTheImage) {
    const core::Volume vol = blob();
    Renderer r(vol);
    RenderSettings s = base(SamplerKind::Plane);
    const RenderResult plain = r.render(view(vol), bone(), s);
    s.effects.shading = true;
    const RenderResult shaded = r.render(view(vol), bone(), s);
    EXPECT_GT(max_diff(plain, shaded), 0.05f);
    EXPECT_TRUE(all_finite(shaded));
    s.effects.shading = false;
    s.effects.gradient_opacity = true;
    const RenderResult gop = r.render(view(vol), bone(), s);
    EXPECT_GT(max_diff(plain, gop), 0.01f);
    // A constant gradient opacity is the same as none (and computes no gradient)
    window::TransferFunction flat = bone();
    flat.gradient_opacity = {{0, 1.0}, {100, 1.0}};
    EXPECT_TRUE(same_bits(plain, r.render(view(vol), flat, s)));
}

TEST(Effects, JitterIsSeededAndDeterministic) {
    const core::Volume vol = blob();
    Renderer r(vol);
    RenderSettings s = base(SamplerKind::Trilinear);
    s.effects.jitter_seed = 7;
    const RenderResult a = r.render(view(vol), bone(), s);
    const RenderResult b = r.render(view(vol), bone(), s);
    EXPECT_TRUE(same_bits(a, b));
    s.effects.jitter_seed = 8;
    EXPECT_FALSE(same_bits(a, r.render(view(vol), bone(), s)));
}

TEST(Effects, ClipPlaneAndBoxRemoveWhatTheyCut) {
    const core::Volume vol = blob();
    Renderer r(vol);
    RenderSettings s = base(SamplerKind::Plane);
    s.background = {0, 0, 0, 0};
    const core::Vec3 c = vol.geometry().index_to_patient().apply({11.5, 10, 9});
    // Keep only x >= centre: the left half of the anterior view (patient right) goes empty
    s.effects.clip_planes = {{c, {1, 0, 0}}};
    Camera cam =
        patient_view_camera(vol.geometry(), PatientView::Anterior, 0, 0, Projection::Orthographic);
    const RenderResult half = r.render(cam, bone(), s);
    double left = 0, right = 0;
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x)
            (x < s.width / 2 - 2 ? left : right) += half.rgba[4 * (y * s.width + x) + 3];
    EXPECT_EQ(left, 0.0);
    EXPECT_GT(right, 1.0);
    s.effects.clip_planes.clear();
    s.effects.clip_box = ClipBox{{-1e9, -1e9, -1e9}, {-1e8, -1e8, -1e8}};  // keeps nothing
    const RenderResult none = r.render(cam, bone(), s);
    for (float v : none.rgba) EXPECT_EQ(v, 0.0f);
}

TEST(Settings, BadValuesAreRefused) {
    RenderSettings s;
    s.step_mm = 0.0;
    EXPECT_THROW(validate(s), planecast::Error);
    s.step_mm = -1.0;
    EXPECT_THROW(validate(s), planecast::Error);
    s.step_mm = 0.5;
    s.width = 20000;
    try {
        validate(s);
        FAIL();
    } catch (const planecast::Error& e) {
        EXPECT_EQ(e.code(), planecast::Errc::LimitExceeded);
    }
    s.width = 16384;
    s.height = 16384;
    EXPECT_NO_THROW(validate(s));  // exactly 2^28 pixels: the documented limit, allowed
    s.height = 16385;
    EXPECT_THROW(validate(s), planecast::Error);
}

}  // namespace
}  // namespace planecast::render::test
