// SPDX-License-Identifier: Apache-2.0 — RMSE, PSNR, max, p99 and SSIM for planecast/metrics.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <planecast/core/error.hpp>
#include <planecast/metrics/metrics.hpp>

namespace planecast::metrics {
namespace {

void require_same_shape(const ImageView& a, const ImageView& b) {
    if (a.width != b.width || a.height != b.height || a.channels != b.channels || a.channels < 3 ||
        a.pixels.size() != b.pixels.size() ||
        a.pixels.size() != static_cast<std::size_t>(a.width) * a.height * a.channels)
        throw Error(Errc::Usage, "images differ in size or channels: " + std::to_string(a.width) +
                                     "x" + std::to_string(a.height) + "x" +
                                     std::to_string(a.channels) + " vs " + std::to_string(b.width) +
                                     "x" + std::to_string(b.height) + "x" +
                                     std::to_string(b.channels));
}

struct WindowMoments {
    double mean_a = 0, mean_b = 0, var_a = 0, var_b = 0, cov = 0;
};

WindowMoments window_moments(const ImageView& a, const ImageView& b, int x0, int y0, int w, int h) {
    WindowMoments m;
    const double n = static_cast<double>(w) * h;
    for (int y = y0; y < y0 + h; ++y)
        for (int x = x0; x < x0 + w; ++x) {
            m.mean_a += luma(a, x, y);
            m.mean_b += luma(b, x, y);
        }
    m.mean_a /= n;
    m.mean_b /= n;
    for (int y = y0; y < y0 + h; ++y)
        for (int x = x0; x < x0 + w; ++x) {
            const double da = luma(a, x, y) - m.mean_a, db = luma(b, x, y) - m.mean_b;
            m.var_a += da * da;
            m.var_b += db * db;
            m.cov += da * db;
        }
    // Unbiased estimates, as in the reference implementation.
    const double denom = n > 1 ? n - 1 : 1;
    m.var_a /= denom;
    m.var_b /= denom;
    m.cov /= denom;
    return m;
}

}  // namespace

double luma(const ImageView& image, int x, int y) noexcept {
    const std::size_t i = (static_cast<std::size_t>(y) * image.width + x) * image.channels;
    return 0.2126 * image.pixels[i] + 0.7152 * image.pixels[i + 1] + 0.0722 * image.pixels[i + 2];
}

double ssim_luma(const ImageView& reference, const ImageView& test) {
    require_same_shape(reference, test);
    constexpr double kC1 = (0.01 * 1.0) * (0.01 * 1.0);
    constexpr double kC2 = (0.03 * 1.0) * (0.03 * 1.0);
    const int win_w = std::min(8, reference.width), win_h = std::min(8, reference.height);
    double sum = 0.0;
    int windows = 0;
    for (int y = 0; y + win_h <= reference.height; y += 4)
        for (int x = 0; x + win_w <= reference.width; x += 4) {
            const WindowMoments m = window_moments(reference, test, x, y, win_w, win_h);
            const double num = (2 * m.mean_a * m.mean_b + kC1) * (2 * m.cov + kC2);
            const double den =
                (m.mean_a * m.mean_a + m.mean_b * m.mean_b + kC1) * (m.var_a + m.var_b + kC2);
            sum += num / den;
            ++windows;
        }
    return windows > 0 ? sum / windows : 1.0;
}

ErrorStats compare(const ImageView& reference, const ImageView& test) {
    require_same_shape(reference, test);
    // Absolute differences of the RGB samples
    std::vector<double> diffs;
    diffs.reserve(static_cast<std::size_t>(reference.width) * reference.height * 3);
    double sum_sq = 0.0;
    for (std::size_t p = 0; p < reference.pixels.size(); p += reference.channels)
        for (int c = 0; c < 3; ++c) {
            const double d = std::abs(static_cast<double>(reference.pixels[p + c]) -
                                      static_cast<double>(test.pixels[p + c]));
            diffs.push_back(d);
            sum_sq += d * d;
        }
    ErrorStats s;
    if (diffs.empty()) return s;
    const double mse = sum_sq / static_cast<double>(diffs.size());
    s.rmse = std::sqrt(mse);
    s.psnr_db = mse > 0.0 ? 10.0 * std::log10(1.0 / mse) : std::numeric_limits<double>::infinity();
    // Nearest-rank 99th percentile: the ceil(0.99·n)-th smallest difference
    const std::size_t rank =
        static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(diffs.size())));
    const std::size_t k = std::clamp<std::size_t>(rank, 1, diffs.size()) - 1;
    std::nth_element(diffs.begin(), diffs.begin() + static_cast<std::ptrdiff_t>(k), diffs.end());
    s.p99_abs = diffs[k];
    s.max_abs = *std::max_element(diffs.begin() + static_cast<std::ptrdiff_t>(k), diffs.end());
    s.ssim_luma = ssim_luma(reference, test);
    return s;
}

}  // namespace planecast::metrics
