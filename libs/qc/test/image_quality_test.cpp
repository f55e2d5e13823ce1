// SPDX-License-Identifier: Apache-2.0 — libs/qc/test/image_quality_test.cpp: regions placed in
// air and tissue measure the noise that was put there, HU checks flag a shifted value, metal is
// found, and the NPS of correlated noise peaks lower than that of white noise.
#include <random>

#include <gtest/gtest.h>

#include <planecast/qc/image_quality.hpp>

namespace {

using namespace planecast;

core::Volume noisy_head(double tissue_hu, bool metal) {
    core::Geometry g;
    g.extent = {128, 128, 6};
    g.spacing = {0.5, 0.5, 2.5};
    g.direction = core::Mat3::from_columns({1, 0, 0}, {0, 1, 0}, {0, 0, 1});
    core::Volume v = core::Volume::make_float(g, 0.0f);
    std::mt19937 rng(7);
    std::normal_distribution<double> air(0.0, 5.0), tis(0.0, 10.0);
    for (std::int64_t k = 0; k < 6; ++k)
        for (std::int64_t j = 0; j < 128; ++j)
            for (std::int64_t i = 0; i < 128; ++i) {
                const bool body = std::hypot(i - 64.0, j - 64.0) < 34.0;
                v.set(i, j, k, body ? tissue_hu + tis(rng) : -1000.0 + air(rng));
                if (metal && body && std::abs(i - 64) < 6 && std::abs(j - 88) < 6)
                    v.set(i, j, k, 4000.0);
            }
    return v;
}

TEST(ImageQuality, NoiseInAirAndBrainAndChecks) {
    const core::Volume v = noisy_head(32.0, false);
    const auto q = qc::measure_quality(v, qc::body_mask(v));
    for (const auto& n : q.notes) EXPECT_EQ(n.rfind("table:", 0), 0u) << n;
    ASSERT_EQ(q.rois.size(), 2u);
    EXPECT_EQ(q.rois[0].name, "air");
    EXPECT_NEAR(q.rois[0].sd, 5.0, 0.75);
    EXPECT_EQ(q.rois[1].name, "brain");
    EXPECT_NEAR(q.rois[1].sd, 10.0, 1.5);
    ASSERT_EQ(q.checks.size(), 2u);
    EXPECT_TRUE(q.checks[0].ok);
    EXPECT_TRUE(q.checks[1].ok);
    EXPECT_FALSE(q.metal);
    EXPECT_FALSE(q.truncated);
    ASSERT_TRUE(q.nps_peak_per_mm);
    EXPECT_GT(q.thumb_width, 0);
    EXPECT_EQ(q.thumb_rgb.size(), static_cast<std::size_t>(q.thumb_width * q.thumb_height * 3));
}

TEST(ImageQuality, ShiftedTissueIsFlaggedAndMetalFound) {
    const core::Volume v = noisy_head(55.0, true);  // placed (-10..90 HU), flagged (> 45)
    const auto q = qc::measure_quality(v, qc::body_mask(v));
    ASSERT_EQ(q.checks.size(), 2u);
    EXPECT_FALSE(q.checks[1].ok) << q.checks[1].measured;
    EXPECT_TRUE(q.metal);
    EXPECT_NEAR(q.metal_mm3, 11 * 11 * 0.25 * 6 * 2.5, 1.0);
}

TEST(ImageQuality, CorrelatedNoisePeaksLowerThanWhite) {
    std::mt19937 rng(3);
    std::normal_distribution<double> n(0.0, 10.0);
    std::vector<std::vector<double>> white, smooth;
    for (int p = 0; p < 8; ++p) {
        std::vector<double> w(34 * 34), a(32 * 32), b(32 * 32);
        for (double& x : w) x = n(rng);
        for (int j = 0; j < 32; ++j)
            for (int i = 0; i < 32; ++i) {
                a[j * 32 + i] = w[(j + 1) * 34 + i + 1];
                double s = 0;
                for (int dj = 0; dj < 3; ++dj)
                    for (int di = 0; di < 3; ++di) s += w[(j + dj) * 34 + i + di];
                b[j * 32 + i] = s / 9.0;
            }
        white.push_back(a), smooth.push_back(b);
    }
    const auto mean_f = [](const std::vector<std::pair<double, double>>& nps) {
        double num = 0, den = 0;
        for (const auto& [f, v] : nps) num += f * v, den += v;
        return num / den;
    };
    const auto w = qc::radial_nps(white, 32, 0.5), s = qc::radial_nps(smooth, 32, 0.5);
    ASSERT_EQ(w.size(), 16u);
    EXPECT_NEAR(w.back().first, 1.0, 1e-12);  // Nyquist of 0.5 mm pixels
    EXPECT_LT(mean_f(s), 0.8 * mean_f(w));
}

}  // namespace

// A coarse, tiny volume (regions of 8 voxels): no NPS patch fits, nothing is read outside
TEST(ImageQuality, TinyCoarseVolumeHasNoNps) {
    core::Geometry g;
    g.extent = {16, 12, 3};
    g.spacing = {6.0, 7.0, 5.0};
    g.direction = core::Mat3::from_columns({1, 0, 0}, {0, 1, 0}, {0, 0, 1});
    core::Volume v = core::Volume::make_int16(g, -1000);
    for (std::int64_t k = 0; k < 3; ++k)
        for (std::int64_t j = 2; j < 10; ++j)
            for (std::int64_t i = 3; i < 13; ++i) v.set(i, j, k, 30.0);
    const auto q = qc::measure_quality(v, qc::body_mask(v));
    EXPECT_FALSE(q.nps_peak_per_mm);
    EXPECT_GT(q.thumb_width, 0);
}
