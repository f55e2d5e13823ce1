// SPDX-License-Identifier: Apache-2.0 — libs/render/test/shading_sphere_test.cpp: shading against
// the analytic shaded sphere (issue 13 point 4). An opaque white sphere seen by an orthographic
// camera with the headlight: at a pixel whose ray passes at distance ρ from the centre, the
// surface normal meets the light at n·l = sqrt(1 − ρ²/R²), so the pixel is exactly
// ka + kd·(n·l) + ks·(n·l)^p (Blinn-Phong with the half vector = the light). Every sampler must
// reproduce it: a shading that only "changes the image" (wrong normal, no normalisation, a
// light from elsewhere, the wrong coefficient) fails.
#include <cmath>
#include <cstdio>

#include "test_util.hpp"
#include <gtest/gtest.h>

namespace planecast::render::test {
namespace {

constexpr double kRadius = 14.0;  // mm, the 500 HU iso-surface
constexpr double kShell = 6.0;    // mm over which the field ramps 0 → 1000 HU (smooth normal)
const core::Vec3 kCentre{23.5, 23.5, 23.5};

core::Volume sphere() {
    return make_field({48, 48, 48}, {1, 1, 1}, [](double i, double j, double k) {
        const double r = std::hypot(i - kCentre.x, j - kCentre.y, k - kCentre.z);
        return 1000.0 * std::clamp(0.5 + (kRadius - r) / kShell, 0.0, 1.0);
    });
}

// White everywhere (colour carries no information), opaque from 500 HU on.
window::TransferFunction opaque_white(double ka, double kd, double ks, double power) {
    window::TransferFunction tf;
    tf.opacity = {{0, 0.0}, {499, 0.0}, {501, 1.0}, {1000, 1.0}};
    tf.color = {{0, 1.0, 1.0, 1.0}, {1000, 1.0, 1.0, 1.0}};
    tf.shading = {true, ka, kd, ks, power};
    return tf;
}

struct ShadeCase {
    SamplerConfig sampler;
    double ka, kd, ks, power;
};

void PrintTo(const ShadeCase& c, std::ostream* os) { *os << c.sampler.name << " ks " << c.ks; }

class ShadedSphere : public ::testing::TestWithParam<ShadeCase> {};

TEST_P(ShadedSphere, MatchesAnalyticBlinnPhongWithHeadlight) {
    const ShadeCase& p = GetParam();
    const core::Volume vol = sphere();
    Renderer r(vol);
    // Orthographic, along an oblique direction (the normal is not an axis), 64 × 64 pixels
    // over 48 mm.
    const core::Vec3 dir = core::normalized(core::Vec3{0.3, -1.0, 0.45});
    Camera cam;
    cam.projection = Projection::Orthographic;
    cam.target = kCentre;
    cam.eye = kCentre - 200.0 * dir;
    cam.up = {0, 0, 1};
    cam.half_height_mm = 24.0;
    RenderSettings s = p.sampler.settings(0.05);
    s.width = s.height = 64;
    s.effects.shading = true;
    const RenderResult img = r.render(cam, opaque_white(p.ka, p.kd, p.ks, p.power), s);
    const RayGenerator rays(cam, s.width, s.height);

    double worst = 0, sum = 0;
    int inside = 0, outside_lit = 0;
    for (int y = 0; y < s.height; ++y) {
        for (int x = 0; x < s.width; ++x) {
            const core::Ray ray = rays.ray(x, y);
            const core::Vec3 oc = kCentre - ray.origin;
            const core::Vec3 perp = oc - core::dot(oc, ray.direction) * ray.direction;
            const double rho = core::norm(perp);
            const float* px = &img.rgba[4 * (static_cast<std::size_t>(y) * s.width + x)];
            if (rho > kRadius + 1.0) {
                if (px[0] > 1e-6f) ++outside_lit;  // air over the black background
                continue;
            }
            if (rho > 0.8 * kRadius) continue;  // the silhouette: the sample lattice dominates
            const double ndl = std::sqrt(1.0 - (rho * rho) / (kRadius * kRadius));
            const double want = std::min(p.ka + p.kd * ndl + p.ks * std::pow(ndl, p.power), 1.0);
            EXPECT_NEAR(px[3], 1.0, 1e-3) << "opaque at (" << x << ", " << y << ")";
            for (int c = 0; c < 3; ++c) {
                const double err = std::abs(px[c] - want);
                worst = std::max(worst, err);
                sum += err;
            }
            ++inside;
        }
    }
    ASSERT_GT(inside, 600);  // the disc ρ < 0.8 R: π · (0.8 · 14 / 0.75)² ≈ 700 pixels
    EXPECT_EQ(outside_lit, 0);
    const double mean = sum / (3.0 * inside);
    std::printf(
        "shaded sphere %s (ka %.2f kd %.2f ks %.2f p %.0f): %d pixels, max |error| %.4f, "
        "mean %.5f\n",
        p.sampler.name.c_str(), p.ka, p.kd, p.ks, p.power, inside, worst, mean);
    // The gradient is a central difference of the trilinear/plane reconstruction on a 1 mm grid
    // and the first opaque sample lies within one step (0.05 mm) inside the iso-surface: the
    // normal is off by well under a degree. In crossings mode the first opaque sample is the
    // first plane crossing past the surface, up to ~1 mm inside it, where the sphere's normal
    // leans further toward the silhouette (n·l = sqrt(1 − ρ²/r²) with r < R).
    const bool coarse = p.sampler.crossings;
    EXPECT_LT(worst, coarse ? 0.06 : 0.02);
    EXPECT_LT(mean, coarse ? 0.015 : 0.004);
}

std::vector<ShadeCase> shade_cases() {
    std::vector<ShadeCase> v;
    for (const SamplerConfig& c : all_configs()) {
        if (c.stride > 1) continue;  // knots on every N-th plane: a coarser reconstruction
        v.push_back({c, 0.1, 0.9, 0.0, 1.0});   // diffuse only: the n·l law itself
        v.push_back({c, 0.2, 0.5, 0.3, 12.0});  // with specular
    }
    return v;
}

INSTANTIATE_TEST_SUITE_P(AllSamplers, ShadedSphere, ::testing::ValuesIn(shade_cases()),
                         [](const auto& p) {
                             return p.param.sampler.name +
                                    (p.param.ks > 0 ? "_specular" : "_diffuse");
                         });

}  // namespace
}  // namespace planecast::render::test
