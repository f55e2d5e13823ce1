// SPDX-License-Identifier: Apache-2.0 — libs/qc/test/calcium_test.cpp: Agatston, volume and mass
// scores lesion by lesion on synthetic arrays (area threshold, the weight steps at
// 199/200/299/300/399/400 HU, a lesion spanning slices, bone excluded), against totals computed
// here independently from the lesions' definitions; analytic spherical plaques against the truth.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include <planecast/qc/calcium.hpp>

namespace {

using namespace planecast;
using planecast::qc::CalciumOptions;

core::Volume make(std::int64_t nx, std::int64_t ny, std::int64_t nz, double px, double dz,
                  std::int16_t fill = 40) {
    core::Geometry g;
    g.extent = {nx, ny, nz};
    g.spacing = {px, px, dz};
    g.direction = core::Mat3::from_columns({1, 0, 0}, {0, 1, 0}, {0, 0, 1});
    return core::Volume::make_int16(g, fill);
}

void box(core::Volume& v, std::int64_t i0, std::int64_t j0, std::int64_t k, std::int64_t w,
         std::int64_t h, double hu) {
    for (std::int64_t j = j0; j < j0 + h; ++j)
        for (std::int64_t i = i0; i < i0 + w; ++i) v.set(i, j, k, hu);
}

TEST(Calcium, WeightSteps) {
    EXPECT_EQ(qc::agatston_weight(129.9), 0);
    EXPECT_EQ(qc::agatston_weight(130), 1);
    EXPECT_EQ(qc::agatston_weight(199), 1);
    EXPECT_EQ(qc::agatston_weight(200), 2);
    EXPECT_EQ(qc::agatston_weight(299), 2);
    EXPECT_EQ(qc::agatston_weight(300), 3);
    EXPECT_EQ(qc::agatston_weight(399), 3);
    EXPECT_EQ(qc::agatston_weight(400), 4);
    EXPECT_EQ(qc::agatston_weight(1200), 4);
}

TEST(Calcium, LesionByLesion) {
    // 0.5 mm pixels (0.25 mm²), 3 mm slices: scale 1
    core::Volume v = make(96, 96, 12, 0.5, 3.0);
    struct Truth {
        double area, weight;
    };
    std::vector<Truth> counted;
    // The weight steps: 4 x 4 pixels (4 mm²) each, uniform HU, one per slice
    const double steps[] = {199, 200, 299, 300, 399, 400};
    const double weights[] = {1, 2, 2, 3, 3, 4};
    for (int n = 0; n < 6; ++n) {
        box(v, 10 + 10 * n, 10, n, 4, 4, steps[n]);
        counted.push_back({4.0, weights[n]});
    }
    // Area threshold: 2 x 2 pixels = 1.0 mm² counts; 1 x 3 pixels = 0.75 mm² does not
    box(v, 10, 30, 0, 2, 2, 250);
    counted.push_back({1.0, 2});
    box(v, 30, 30, 0, 1, 3, 900);
    // 129 HU is below the threshold whatever its area
    box(v, 50, 30, 0, 8, 8, 129);
    // One lesion over three slices: per-slice weights from each slice's own peak
    box(v, 40, 50, 6, 3, 3, 150);
    box(v, 40, 50, 7, 3, 3, 450);
    box(v, 40, 50, 8, 3, 3, 250);
    for (double w : {1.0, 4.0, 2.0}) counted.push_back({2.25, w});
    // Bone: a 40 x 10 pixel bar through every slice (1200 mm³ ... here 3600 mm³ > 1500)
    for (std::int64_t k = 0; k < 12; ++k) box(v, 50, 80, k, 40, 12, 700);

    qc::CalciumScore s = qc::score_calcium(v);
    // Independent total: Σ area · weight over the defined lesions
    double agatston = 0.0, volume = 0.0;
    for (const auto& t : counted) agatston += t.area * t.weight, volume += t.area * 3.0;
    EXPECT_DOUBLE_EQ(s.agatston, agatston);
    EXPECT_DOUBLE_EQ(s.volume_mm3, volume);
    int excluded = 0, spanning = 0;
    for (const auto& l : s.lesions) {
        if (!l.excluded.empty()) {
            ++excluded;
            EXPECT_NE(l.excluded.find("bone"), std::string::npos);
        }
        if (l.slices == 3) {
            ++spanning;
            EXPECT_DOUBLE_EQ(l.agatston, 2.25 * (1 + 4 + 2));
            EXPECT_EQ(l.peak_hu, 450);
        }
    }
    EXPECT_EQ(excluded, 1);
    EXPECT_EQ(spanning, 1);
    EXPECT_EQ(s.lesions.size(), 6u + 1u + 1u + 1u);  // 6 steps, 1 mm², spanning, bone
}

TEST(Calcium, OutsideTheHeartRegionExcluded) {
    core::Volume v = make(64, 64, 4, 0.5, 3.0);
    box(v, 10, 10, 1, 4, 4, 500);  // inside the box
    box(v, 50, 50, 1, 4, 4, 500);  // outside
    CalciumOptions o;
    o.heart_box = std::array<std::int64_t, 6>{0, 32, 0, 32, 0, 4};
    const auto s = qc::score_calcium(v, o);
    ASSERT_EQ(s.lesions.size(), 2u);
    EXPECT_DOUBLE_EQ(s.agatston, 4.0 * 4);
    EXPECT_EQ(s.lesions[1].excluded, "outside the heart region");
}

// The report's figure: counted lesions ringed red, excluded ones crossed yellow, the heart
// region cyan, on the MIP (500 HU -> grey 179)
TEST(Calcium, LesionsDrawn) {
    core::Volume v = make(64, 64, 4, 0.5, 3.0);
    box(v, 10, 10, 1, 4, 4, 500);  // counted, centroid (11.5, 11.5)
    box(v, 50, 50, 1, 4, 4, 500);  // outside the heart region, centroid (51.5, 51.5)
    CalciumOptions o;
    o.heart_box = std::array<std::int64_t, 6>{0, 32, 0, 32, 0, 4};
    const auto s = qc::score_calcium(v, o);
    const qc::CalciumImage im = qc::draw_calcium(v, s, o);
    ASSERT_EQ(im.width, 64);
    ASSERT_EQ(im.height, 64);
    auto px = [&](int x, int y) {
        const auto p = static_cast<std::size_t>(3 * (y * 64 + x));
        return std::array<int, 3>{im.rgb[p], im.rgb[p + 1], im.rgb[p + 2]};
    };
    EXPECT_EQ(px(11, 11), (std::array<int, 3>{179, 179, 179}));
    // Ring radius: (3·12 mm³ / 4π)^(1/3) + 3 mm = 4.42 mm = 8.84 px; right of the centroid
    EXPECT_EQ(px(20, 12), (std::array<int, 3>{255, 40, 40}));
    EXPECT_EQ(px(52, 52), (std::array<int, 3>{255, 220, 0}));
    EXPECT_EQ(px(54, 52), (std::array<int, 3>{255, 220, 0}));
    EXPECT_EQ(px(31, 5), (std::array<int, 3>{0, 220, 255}));
    EXPECT_EQ(px(40, 40), (std::array<int, 3>{61, 61, 61}));  // 40 HU background
}

TEST(Calcium, ThicknessOtherThan3mmScalesByIncrementOver3) {
    core::Volume v = make(32, 32, 3, 0.5, 1.5);
    box(v, 10, 10, 1, 4, 4, 450);
    const auto s = qc::score_calcium(v);
    EXPECT_DOUBLE_EQ(s.scale, 0.5);
    EXPECT_DOUBLE_EQ(s.agatston, 4.0 * 4 * 0.5);
    EXPECT_DOUBLE_EQ(s.volume_mm3, 4.0 * 1.5);
}

// Analytic plaques (the anatomical phantom's plaques were not available on this branch): balls
// of known radius and HU, sampled at voxel centres; truth V = 4/3 π r³, mass = c · HU · V,
// Agatston = w · V / 3 mm (the slice areas integrated over z, scaled by increment / 3 mm)
TEST(Calcium, AnalyticPlaquesWithinTolerance) {
    const double px = 0.4, dz = 1.0;
    core::Volume v = make(120, 120, 40, px, dz);
    struct Ball {
        double ci, cj, ck, r, hu;
    };
    const Ball balls[] = {{30, 30, 12, 2.5, 420}, {80, 40, 20, 1.8, 260}, {50, 90, 28, 3.0, 350}};
    double truth_v = 0.0, truth_mass = 0.0, truth_ag = 0.0;
    for (const Ball& b : balls) {
        for (std::int64_t k = 0; k < 40; ++k)
            for (std::int64_t j = 0; j < 120; ++j)
                for (std::int64_t i = 0; i < 120; ++i) {
                    const double x = (i - b.ci) * px, y = (j - b.cj) * px, z = (k - b.ck) * dz;
                    if (x * x + y * y + z * z <= b.r * b.r) v.set(i, j, k, b.hu);
                }
        const double vol = 4.0 / 3.0 * std::numbers::pi * b.r * b.r * b.r;
        truth_v += vol;
        truth_mass += 0.8 * b.hu * vol / 1000.0;
        truth_ag += qc::agatston_weight(b.hu) * vol / 3.0;
    }
    const auto s = qc::score_calcium(v);
    EXPECT_NEAR(s.volume_mm3, truth_v, 0.08 * truth_v);
    EXPECT_NEAR(s.mass_mg, truth_mass, 0.08 * truth_mass);
    EXPECT_NEAR(s.agatston, truth_ag, 0.10 * truth_ag);
}

TEST(Calcium, Decision) {
    qc::CalciumInputs in{"CT", "HEART", "Calcium score", "", 3.0, 40.0};
    EXPECT_TRUE(qc::decide_calcium(in).score);
    in.contrast_agent = "Iomeprol";
    EXPECT_FALSE(qc::decide_calcium(in).score);
    in.contrast_agent.clear();
    in.blood_pool_hu = 320.0;
    EXPECT_NE(qc::decide_calcium(in).reason.find("contrast"), std::string::npos);
    EXPECT_FALSE(qc::decide_calcium({"CT", "BRAIN", "Head", "", 2.5, 30.0}).score);
}

}  // namespace
