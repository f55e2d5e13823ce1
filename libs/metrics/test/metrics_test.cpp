// SPDX-License-Identifier: Apache-2.0 — metrics against values computed by hand.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include <planecast/core/error.hpp>
#include <planecast/metrics/metrics.hpp>

namespace planecast::metrics {
namespace {

ImageView view(const std::vector<float>& px, int w, int h, int c = 3) { return {px, w, h, c}; }

TEST(Metrics, IdenticalImagesHaveZeroErrorAndInfinitePsnr) {
    std::vector<float> a(16 * 16 * 3);
    for (std::size_t i = 0; i < a.size(); ++i) a[i] = static_cast<float>(i % 7) / 7.0f;
    const ErrorStats s = compare(view(a, 16, 16), view(a, 16, 16));
    EXPECT_EQ(s.rmse, 0.0);
    EXPECT_TRUE(std::isinf(s.psnr_db) && s.psnr_db > 0);
    EXPECT_EQ(s.max_abs, 0.0);
    EXPECT_EQ(s.p99_abs, 0.0);
    EXPECT_DOUBLE_EQ(s.ssim_luma, 1.0);
}

TEST(Metrics, OnePixelChangeGivesHandComputedValues) {
    // 10×10 RGB, all 0.5; one pixel's red channel becomes 0.9: 300 samples, one differs by 0.4.
    std::vector<float> a(10 * 10 * 3, 0.5f), b = a;
    b[(3 * 10 + 4) * 3 + 0] = 0.9f;
    const ErrorStats s = compare(view(a, 10, 10), view(b, 10, 10));
    const double d = static_cast<double>(0.9f) - 0.5;
    EXPECT_NEAR(s.rmse, std::sqrt(d * d / 300.0), 1e-12);
    EXPECT_NEAR(s.psnr_db, 10.0 * std::log10(300.0 / (d * d)), 1e-9);
    EXPECT_NEAR(s.max_abs, d, 1e-12);
    EXPECT_EQ(s.p99_abs, 0.0);  // rank ceil(297) of 300: still an unchanged sample
    EXPECT_LT(s.ssim_luma, 1.0);
}

TEST(Metrics, AlphaChannelIsIgnored) {
    std::vector<float> a(4 * 4 * 4, 0.25f), b = a;
    for (std::size_t i = 3; i < b.size(); i += 4) b[i] = 1.0f;
    EXPECT_EQ(compare(view(a, 4, 4, 4), view(b, 4, 4, 4)).rmse, 0.0);
}

TEST(Metrics, SsimOfConstantShiftMatchesFormula) {
    // Two constant 8×8 images (one window): SSIM = (2ab + C1) / (a² + b² + C1), variances 0.
    std::vector<float> a(8 * 8 * 3, 0.2f), b(8 * 8 * 3, 0.6f);
    const double la = 0.2f * (0.2126 + 0.7152 + 0.0722), lb = 0.6f * (0.2126 + 0.7152 + 0.0722);
    const double c1 = 1e-4;
    EXPECT_NEAR(ssim_luma(view(a, 8, 8), view(b, 8, 8)),
                (2 * la * lb + c1) / (la * la + lb * lb + c1), 1e-6);
}

TEST(Metrics, MismatchedSizesAreAUsageError) {
    std::vector<float> a(4 * 4 * 3), b(4 * 5 * 3);
    EXPECT_THROW(compare(view(a, 4, 4), view(b, 4, 5)), Error);
}

}  // namespace
}  // namespace planecast::metrics
