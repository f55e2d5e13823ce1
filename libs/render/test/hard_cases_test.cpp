// SPDX-License-Identifier: Apache-2.0 — libs/render/test/hard_cases_test.cpp: every hard case
// of SPEC §9 as a named test, over every sampler configuration.
#include <cmath>
#include <limits>

#include "test_util.hpp"
#include <gtest/gtest.h>

namespace planecast::render::test {
namespace {

double lin(double i, double j, double k) { return 10.0 + 3.0 * i - 2.0 * j + 5.0 * k; }

/// Orthographic camera looking along `dir` at the volume centre, framing it.
Camera ortho_at(const core::Geometry& g, core::Vec3 dir, core::Vec3 up, double half_h) {
    const core::Vec3 c = g.index_to_patient().apply(
        {0.5 * (g.extent[0] - 1), 0.5 * (g.extent[1] - 1), 0.5 * (g.extent[2] - 1)});
    Camera cam;
    cam.projection = Projection::Orthographic;
    cam.target = c;
    cam.eye = c - 1000.0 * core::normalized(dir);
    cam.up = up;
    cam.half_height_mm = half_h;
    return cam;
}

class HardCases : public ::testing::TestWithParam<SamplerConfig> {
protected:
    // Traces the ray, checks finiteness, containment and the linear field; returns #samples
    std::size_t check_ray(const core::Volume& vol, const core::Ray& ray, double step = 0.1) {
        Renderer r(vol);
        const auto ss = r.trace(ray, GetParam().settings(step));
        expect_inside(vol.geometry(), ss);
        for (const auto& s : ss)
            EXPECT_NEAR(s.value, lin(s.index[0], s.index[1], s.index[2]),
                        1e-3 * (1 + std::abs(s.value)))
                << GetParam().name;
        return ss.size();
    }
    void check_image(const core::Volume& vol, const Camera& cam, int size = 24) {
        Renderer r(vol);
        RenderSettings s = GetParam().settings(0.2);
        s.width = s.height = size;
        s.threads = 1;
        for (Mode m : {Mode::Composite, Mode::Mip, Mode::Minip, Mode::Average}) {
            s.mode = m;
            const RenderResult res = r.render(cam, ramp_tf(0, 100), s);
            EXPECT_TRUE(all_finite(res)) << GetParam().name << " " << to_string(m);
        }
    }
};

TEST_P(HardCases, AxisAlignedRaysIncludingNegativeZeroComponents) {
    const core::Volume vol = make_field({7, 6, 5}, {1, 1, 1}, lin);
    const double nz = -0.0;
    for (core::Vec3 d :
         {core::Vec3{nz, nz, 1}, core::Vec3{1, nz, 0}, core::Vec3{nz, -1, nz}, core::Vec3{0, 0, -1},
          core::Vec3{nz, 0.6, 0.8}, core::Vec3{-0.6, nz, 0.8}}) {
        const core::Ray ray{vol.geometry().index_to_patient().apply({3.3, 2.7, 2.2}) - 50.0 * d, d};
        EXPECT_GT(check_ray(vol, ray), (GetParam().crossings || GetParam().knots) ? 3u : 5u);
    }
    check_image(vol, ortho_at(vol.geometry(), {nz, nz, 1}, {0, 1, nz}, 4.0));
}

TEST_P(HardCases, RaysThroughVoxelCornersAndAlongEdges) {
    const core::Volume vol = make_field({6, 6, 6}, {1, 1, 1}, lin);
    // Through the corners (i, i, i): the main diagonal, from corner to corner
    EXPECT_GT(check_ray(vol, ray_through(vol.geometry(), {0, 0, 0}, {1, 1, 1}, 10.0)),
              (GetParam().crossings || GetParam().knots) ? 4u : 10u);
    // Along interior voxel edges and along the domain's own edges
    EXPECT_GT(check_ray(vol, ray_through(vol.geometry(), {2, 3, 0}, {0, 0, 1}, 10.0)),
              (GetParam().crossings || GetParam().knots) ? 4u : 10u);
    EXPECT_GT(check_ray(vol, ray_through(vol.geometry(), {0, 0, 2}, {0, 0, 1}, 10.0)),
              (GetParam().crossings || GetParam().knots) ? 4u : 10u);
    EXPECT_GT(check_ray(vol, ray_through(vol.geometry(), {5, 5, 2}, {0, 1, 0}, 10.0)),
              (GetParam().crossings || GetParam().knots) ? 4u : 10u);
    // Through a corner in a face diagonal
    EXPECT_GT(check_ray(vol, ray_through(vol.geometry(), {1, 1, 3}, {1, 1, 0}, 10.0)), 5u);
}

TEST_P(HardCases, GrazingRaysOnFacesEdgesAndCorners) {
    const core::Volume vol = make_field({6, 5, 4}, {1, 1, 1}, lin);
    // In the face x = 0, oblique within it
    check_ray(vol, ray_through(vol.geometry(), {0, 2, 1.5}, {0, 0.6, 0.8}, 10.0));
    // In the face z = 3 (upper face)
    check_ray(vol, ray_through(vol.geometry(), {2.5, 2, 3}, {0.8, -0.6, 0}, 10.0));
    // Touching only the corner (5, 4, 3)
    const std::size_t n =
        check_ray(vol, ray_through(vol.geometry(), {5, 4, 3}, {1, -1, 0.3}, 10.0));
    EXPECT_LE(n, 1u);
    // Just outside a face: a miss
    Renderer r(vol);
    EXPECT_TRUE(r.trace(ray_through(vol.geometry(), {-1e-9, 2, 1.5}, {0, 0.6, 0.8}, 10.0),
                        GetParam().settings(0.1))
                    .empty());
}

TEST_P(HardCases, RaysThatMissGiveTheBackground) {
    const core::Volume vol = make_field({6, 6, 6}, {1, 1, 1}, lin);
    Renderer r(vol);
    EXPECT_TRUE(
        r.trace({{-10, -10, -10}, core::normalized({-1, 0.2, 0.1})}, GetParam().settings(0.1))
            .empty());
    Camera cam;
    cam.eye = {100, 100, 100};
    cam.target = {200, 100, 100};  // looking away
    RenderSettings s = GetParam().settings(0.1);
    s.width = s.height = 8;
    s.background = {0.25, 0.5, 0.75, 1.0};
    const RenderResult res = r.render(cam, ramp_tf(0, 100), s);
    EXPECT_EQ(res.rays_hit, 0);
    for (int p = 0; p < 64; ++p) {
        EXPECT_EQ(res.rgba[4 * p], 0.25f);
        EXPECT_EQ(res.rgba[4 * p + 2], 0.75f);
        EXPECT_EQ(res.rgba[4 * p + 3], 1.0f);
    }
}

TEST_P(HardCases, CameraInsideTheVolume) {
    const core::Volume vol = make_field({10, 10, 10}, {1, 1, 1}, lin);
    const core::Vec3 inside = vol.geometry().index_to_patient().apply({4.5, 4.2, 5.1});
    Renderer r(vol);
    const auto ss = r.trace({inside, core::normalized({0.3, 0.4, -0.5})}, GetParam().settings(0.1));
    expect_inside(vol.geometry(), ss);
    ASSERT_FALSE(ss.empty());
    EXPECT_GE(ss.front().t, 0.0);
    for (const auto& s : ss) EXPECT_NEAR(s.value, lin(s.index[0], s.index[1], s.index[2]), 1e-3);
    Camera cam;
    cam.eye = inside;
    cam.target = inside + core::Vec3{1, 0.2, 0.1};
    cam.fov_y_deg = 90;
    check_image(vol, cam);
}

TEST_P(HardCases, ExtentsOfOneAndTwoAlongEachAxis) {
    for (int axis = 0; axis < 3; ++axis) {
        for (std::int64_t e : {1, 2}) {
            std::array<std::int64_t, 3> ext{5, 6, 7};
            ext[axis] = e;
            const core::Volume vol = make_field(ext, {1, 1, 1}, lin);
            const core::Geometry& g = vol.geometry();
            core::Vec3 c{0.5 * (ext[0] - 1) + 0.1, 0.5 * (ext[1] - 1) + 0.2,
                         0.5 * (ext[2] - 1) - 0.1};
            if (e == 1) c[axis] = 0.0;
            for (core::Vec3 d : {core::Vec3{0.3, 0.5, 0.8}, core::Vec3{0, 0, 1},
                                 core::Vec3{1, 0, 0}, core::Vec3{0, 1, 0}}) {
                Renderer r(vol);
                const auto ss = r.trace(ray_through(g, c, d, 20.0), GetParam().settings(0.1));
                expect_inside(g, ss);
                for (const auto& s : ss) {
                    // Along an extent-1 axis the field is constant (the single plane's values)
                    core::Vec3 q{s.index[0], s.index[1], s.index[2]};
                    if (e == 1) q[axis] = 0.0;
                    EXPECT_NEAR(s.value, lin(q.x, q.y, q.z), 1e-3) << "axis " << axis << " e " << e;
                }
            }
            check_image(vol, ortho_at(g, {0.3, 0.5, 0.8}, {0, 0, 1}, 6.0));
            core::Vec3 along{}, up{};
            along[axis] = 1.0;
            up[(axis + 1) % 3] = 1.0;
            check_image(vol, ortho_at(g, along, up, 6.0));
        }
    }
}

TEST_P(HardCases, AnisotropicSpacing03x03x5) {
    const core::Volume vol = make_field({20, 20, 6}, {0.3, 0.3, 5.0}, lin);
    for (core::Vec3 d :
         {core::Vec3{0.47, -0.81, 0.34}, core::Vec3{0.05, 0.02, 1}, core::Vec3{1, 0.01, 0.001}})
        EXPECT_GT(check_ray(vol, ray_through(vol.geometry(), {9.5, 9.7, 2.5}, d), 0.05),
                  GetParam().knots ? 1u : 5u);  // knots: at least the two ends
    check_image(vol, ortho_at(vol.geometry(), {0.47, -0.81, 0.34}, {0, 0, 1}, 15.0));
}

TEST_P(HardCases, RaysOverTenThousandSteps) {
    const core::Volume vol = make_field({40, 40, 40}, {1, 1, 1}, lin);
    const std::size_t n =
        check_ray(vol, ray_through(vol.geometry(), {0, 0, 0}, {1, 1, 1}, 5.0), 0.005);
    if (!GetParam().crossings && !GetParam().knots) {
        EXPECT_GT(n, 10000u);
    }
}

TEST_P(HardCases, OpacityExactlyZeroAndExactlyOne) {
    const core::Volume vol = make_field({8, 8, 8}, {1, 1, 1}, lin);
    Renderer r(vol);
    const Camera cam = ortho_at(vol.geometry(), {0.3, 0.5, 0.8}, {0, 0, 1}, 3.0);
    RenderSettings s = GetParam().settings(0.2);
    s.width = s.height = 8;
    s.background = {0.2, 0.3, 0.4, 1.0};
    window::TransferFunction zero = ramp_tf(0, 100);
    zero.opacity = {{-1000, 0.0}, {1000, 0.0}};
    RenderResult res = r.render(cam, zero, s);
    for (int p = 0; p < 64; ++p) {
        EXPECT_EQ(res.rgba[4 * p], 0.2f);
        EXPECT_EQ(res.rgba[4 * p + 3], 1.0f);
    }
    window::TransferFunction one = zero;
    one.opacity = {{-1000, 1.0}, {1000, 1.0}};
    one.color = {{-1000, 0.5, 0.25, 1.0}, {1000, 0.5, 0.25, 1.0}};
    s.background = {1, 1, 1, 0};
    res = r.render(cam, one, s);
    for (int p = 0; p < 64; ++p) {
        EXPECT_EQ(res.rgba[4 * p + 3], 1.0f);  // the first sample is opaque
        EXPECT_EQ(res.rgba[4 * p + 0], 0.5f);  // and hides everything behind it
        EXPECT_EQ(res.rgba[4 * p + 1], 0.25f);
    }
}

TEST_P(HardCases, HuBeyondTheTransferFunctionRange) {
    const core::Volume vol = make_field({8, 8, 8}, {1, 1, 1}, [](double i, double j, double k) {
        return (static_cast<int>(i + j + k) % 2 == 0) ? 30000.0 : -30000.0;
    });
    Renderer r(vol);
    RenderSettings s = GetParam().settings(0.2);
    s.width = s.height = 12;
    for (Mode m : {Mode::Composite, Mode::Mip, Mode::Minip, Mode::Average}) {
        s.mode = m;
        const RenderResult res =
            r.render(ortho_at(vol.geometry(), {0.3, 0.5, 0.8}, {0, 0, 1}, 5.0), ramp_tf(0, 100), s);
        EXPECT_TRUE(all_finite(res));
        for (float v : res.rgba) EXPECT_LE(v, 1.0f + 1e-6f);
    }
}

TEST_P(HardCases, NanAndInfInAFloatVolumeAreContained) {
    core::Volume vol = make_field({8, 8, 8}, {1, 1, 1}, lin);
    vol.set(3, 3, 3, std::numeric_limits<double>::quiet_NaN());
    vol.set(4, 4, 4, std::numeric_limits<double>::infinity());
    vol.set(2, 5, 4, -std::numeric_limits<double>::infinity());
    Renderer r(vol);
    EXPECT_EQ(r.nonfinite_replaced(), 3);
    RenderSettings s = GetParam().settings(0.2);
    s.width = s.height = 16;
    s.effects.shading = true;
    s.effects.empty_space_skipping = true;
    for (Mode m : {Mode::Composite, Mode::Mip, Mode::Minip, Mode::Average}) {
        s.mode = m;
        EXPECT_TRUE(all_finite(r.render(ortho_at(vol.geometry(), {0.3, 0.5, 0.8}, {0, 0, 1}, 5.0),
                                        ramp_tf(0, 100), s)));
    }
    const auto ss =
        r.trace(ray_through(vol.geometry(), {3, 3, 3}, {0.2, 0.3, 1}), GetParam().settings(0.1));
    for (const auto& t : ss) EXPECT_TRUE(std::isfinite(t.value));
}

TEST_P(HardCases, OrthographicMipOfASphereMatchesTheAnalyticDisc) {
    // A sphere of radius 10 voxels, 1000 HU inside, 0 outside; MIP along z with a step TF at
    // 500 HU: a pixel is white iff its ray passes through the sphere (1 voxel band excepted).
    const double c = 15.0, rad = 10.0;
    const core::Volume vol = make_field({31, 31, 31}, {1, 1, 1}, [&](double i, double j, double k) {
        return std::hypot(i - c, j - c, k - c) <= rad ? 1000.0 : 0.0;
    });
    Renderer r(vol);
    window::TransferFunction tf;
    tf.opacity = {{0, 1.0}, {1000, 1.0}};
    tf.color = {{499, 0, 0, 0}, {501, 1, 1, 1}};
    RenderSettings s = GetParam().settings(0.1);
    s.mode = Mode::Mip;
    s.width = s.height = 64;
    const Camera cam = ortho_at(vol.geometry(), {0, 0, 1}, {0, -1, 0}, 16.0);
    const RenderResult res = r.render(cam, tf, s);
    const RayGenerator rays(cam, 64, 64);
    int checked = 0;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            const core::Ray ray = rays.ray(x, y);
            const double d = std::hypot(ray.origin.x - c, ray.origin.y - c);
            const float v = res.rgba[4 * (y * 64 + x)];
            if (d < rad - 1.0) {
                EXPECT_EQ(v, 1.0f) << x << "," << y;
                ++checked;
            }
            if (d > rad + 1.0) {
                EXPECT_EQ(v, 0.0f) << x << "," << y;
                ++checked;
            }
        }
    EXPECT_GT(checked, 3000);
}

INSTANTIATE_TEST_SUITE_P(AllSamplers, HardCases, ::testing::ValuesIn(all_configs()),
                         [](const auto& p) { return p.param.name; });
INSTANTIATE_TEST_SUITE_P(Tricubic, HardCases, ::testing::ValuesIn(tricubic_configs()),
                         [](const auto& p) { return p.param.name; });
INSTANTIATE_TEST_SUITE_P(Preintegrated, HardCases, ::testing::ValuesIn(preintegrated_configs()),
                         [](const auto& p) { return p.param.name; });

}  // namespace
}  // namespace planecast::render::test
