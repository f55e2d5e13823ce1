// SPDX-License-Identifier: Apache-2.0 — libs/render/test/sampler_contract_test.cpp: exactness
// contracts every sampler keeps (constant and linear fields) and the plane sampler's own
// (bilinear-in-plane fields; the paper's 3-vertex formula is exact on linear fields only).
#include <algorithm>
#include <cmath>

#include "test_util.hpp"
#include <gtest/gtest.h>

namespace planecast::render::test {
namespace {

const std::vector<core::Vec3> kDirections = {{0.47, -0.81, 0.34}, {1, 0.2, 0.05},
                                             {-0.3, 0.9, -0.4},   {0.1, -0.2, -1},
                                             {-1, -1, -1},        {0.577, 0.577, 0.577}};

class SamplerContract : public ::testing::TestWithParam<SamplerConfig> {};

TEST_P(SamplerContract, ConstantFieldGivesConstantSamples) {
    const core::Volume vol =
        make_field({9, 7, 6}, {0.7, 1.1, 1.9}, [](double, double, double) { return 123.25; });
    Renderer r(vol);
    int n = 0;
    for (const auto& d : kDirections) {
        const auto ss =
            r.trace(ray_through(vol.geometry(), {4.1, 3.3, 2.6}, d), GetParam().settings(0.13));
        expect_inside(vol.geometry(), ss);
        for (const auto& s : ss) EXPECT_FLOAT_EQ(s.value, 123.25);
        n += static_cast<int>(ss.size());
    }
    EXPECT_GT(n, GetParam().crossings ? 20 : 50);
}

TEST_P(SamplerContract, LinearFieldReproducedAtEverySample) {
    auto f = [](double i, double j, double k) { return 3.0 + 0.7 * i - 1.3 * j + 2.1 * k; };
    const core::Volume vol = make_field({11, 9, 8}, {0.5, 0.8, 1.6}, f);
    Renderer r(vol);
    int n = 0;
    for (const auto& d : kDirections) {
        const auto ss =
            r.trace(ray_through(vol.geometry(), {5.2, 4.1, 3.7}, d), GetParam().settings(0.11));
        expect_inside(vol.geometry(), ss);
        for (const auto& s : ss) {
            ASSERT_NEAR(s.value, f(s.index[0], s.index[1], s.index[2]), 2e-4)
                << GetParam().name << " at t=" << s.t;
        }
        n += static_cast<int>(ss.size());
    }
    EXPECT_GT(n, GetParam().crossings ? 20 : 50);
}

TEST_P(SamplerContract, SamplesAreOrderedAndCoverTheSegment) {
    const core::Volume vol =
        make_field({10, 10, 10}, {1, 1, 1}, [](double i, double, double) { return i; });
    Renderer r(vol);
    const double step = 0.25;
    const core::Ray ray = ray_through(vol.geometry(), {4.5, 4.5, 4.5}, {0.3, 0.5, 0.8});
    const auto ss = r.trace(ray, GetParam().settings(step));
    ASSERT_GT(ss.size(), 4u);
    double total = 0;
    for (std::size_t i = 0; i < ss.size(); ++i) {
        if (i > 0) {
            EXPECT_GT(ss[i].t, ss[i - 1].t);
        }
        EXPECT_GT(ss[i].dt, 0.0);
        total += ss[i].dt;
    }
    // The ray's segment inside the 9 mm cube [0, 9]³ (unit spacing, origin 0), by slabs.
    double t_in = -1e30, t_out = 1e30;
    const double o[3] = {ray.origin.x, ray.origin.y, ray.origin.z};
    const double d[3] = {ray.direction.x, ray.direction.y, ray.direction.z};
    for (int a = 0; a < 3; ++a) {
        const double t0 = (0.0 - o[a]) / d[a], t1 = (9.0 - o[a]) / d[a];
        t_in = std::max(t_in, std::min(t0, t1));
        t_out = std::min(t_out, std::max(t0, t1));
    }
    const double length = t_out - t_in;
    ASSERT_GT(length, 9.0);
    // Every sample lies on the segment, and the lengths the samples stand for add up to it: in
    // crossings mode exactly (each crossing its spacing), with a fixed step to within one step
    // (n samples at spacing `step` cover n·step).
    EXPECT_GE(ss.front().t, t_in - 1e-4);
    EXPECT_LE(ss.back().t, t_out + 1e-4);
    if (GetParam().crossings) {
        EXPECT_NEAR(total, length, 1e-3) << GetParam().name;
    } else {
        EXPECT_NEAR(total, length, step + 1e-6) << GetParam().name;
        for (const auto& s : ss) EXPECT_NEAR(s.dt, step, 1e-6) << GetParam().name << " t=" << s.t;
    }
}

INSTANTIATE_TEST_SUITE_P(Tricubic, SamplerContract, ::testing::ValuesIn(tricubic_configs()),
                         [](const auto& p) { return p.param.name; });
INSTANTIATE_TEST_SUITE_P(AllSamplers, SamplerContract, ::testing::ValuesIn(all_configs()),
                         [](const auto& p) { return p.param.name; });

// A field bilinear within z planes (and linear across them) is reproduced at every crossing by
// plane/bilinear, but not by the paper's 3-vertex formula.
double bilinear_in_z(double i, double j, double k) { return 2.0 + i * j - 0.5 * i + 3.0 * k; }

TEST(PlaneSampler, BilinearInPlaneFieldReproducedAtCrossings) {
    const core::Volume vol = make_field({8, 8, 8}, {1, 1, 1}, bilinear_in_z);
    Renderer r(vol);
    SamplerConfig c{"z", SamplerKind::Plane, PlaneInterp::Bilinear, PlaneFamily::Z, true};
    const auto ss =
        r.trace(ray_through(vol.geometry(), {3.3, 3.6, 3.5}, {0.31, -0.22, 0.9}), c.settings(0.1));
    ASSERT_GT(ss.size(), 5u);
    for (const auto& s : ss)
        ASSERT_NEAR(s.value, bilinear_in_z(s.index[0], s.index[1], s.index[2]), 2e-4);
}

TEST(PlaneSampler, PaperFormulaIsNotExactOnBilinearField) {
    const core::Volume vol = make_field({8, 8, 8}, {1, 1, 1}, bilinear_in_z);
    Renderer r(vol);
    SamplerConfig c{"z", SamplerKind::Plane, PlaneInterp::Paper, PlaneFamily::Z, true};
    const auto ss =
        r.trace(ray_through(vol.geometry(), {3.3, 3.6, 3.5}, {0.31, -0.22, 0.9}), c.settings(0.1));
    ASSERT_GT(ss.size(), 5u);
    double worst = 0;
    for (const auto& s : ss)
        worst =
            std::max(worst, std::abs(s.value - bilinear_in_z(s.index[0], s.index[1], s.index[2])));
    EXPECT_GT(worst, 0.05);  // fu·fv·(I0 - I1 - I3 + I2) is dropped: up to 0.25 here
}

TEST(PlaneSampler, RaysAlongPlaneNormalMatchTrilinear) {
    const core::Volume vol =
        make_field({9, 8, 10}, {0.5, 0.6, 0.9}, [](double i, double j, double k) {
            return std::sin(i) * std::cos(1.3 * j) + 0.3 * k * k + i * j * k;
        });
    Renderer r(vol);
    const std::pair<core::Vec3, PlaneFamily> cases[] = {{{0, 0, 1}, PlaneFamily::Z},
                                                        {{0, -1, 0}, PlaneFamily::Y},
                                                        {{1, 0, 0}, PlaneFamily::X},
                                                        {{0, 0, -1}, PlaneFamily::Most}};
    for (const auto& [dir, fam] : cases) {
        SamplerConfig tri{"t", SamplerKind::Trilinear};
        SamplerConfig pl{"p", SamplerKind::Plane, PlaneInterp::Bilinear, fam};
        const core::Ray ray = ray_through(vol.geometry(), {3.37, 4.71, 5.13}, dir);
        const auto a = r.trace(ray, tri.settings(0.07));
        const auto b = r.trace(ray, pl.settings(0.07));
        ASSERT_EQ(a.size(), b.size());
        ASSERT_GT(a.size(), 10u);
        for (std::size_t i = 0; i < a.size(); ++i) {
            EXPECT_DOUBLE_EQ(a[i].t, b[i].t);
            EXPECT_NEAR(a[i].value, b[i].value, 1e-4 * (1.0 + std::abs(a[i].value)));
        }
    }
}

TEST(PlaneSampler, ObliqueRaysDifferFromTrilinearOnCurvedField) {
    // The plane reconstruction is piecewise linear between crossings: not the trilinear cubic
    const core::Volume vol =
        make_field({9, 9, 9}, {1, 1, 1}, [](double i, double j, double k) { return i * j * k; });
    Renderer r(vol);
    SamplerConfig tri{"t", SamplerKind::Trilinear};
    SamplerConfig pl{"p", SamplerKind::Plane};
    const core::Ray ray = ray_through(vol.geometry(), {4.2, 4.4, 4.3}, {0.5, 0.6, 0.62});
    const auto a = r.trace(ray, tri.settings(0.05));
    const auto b = r.trace(ray, pl.settings(0.05));
    ASSERT_EQ(a.size(), b.size());
    double worst = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
        worst = std::max(worst, std::abs(a[i].value - b[i].value));
    EXPECT_GT(worst, 1e-3);
}

}  // namespace
}  // namespace planecast::render::test
