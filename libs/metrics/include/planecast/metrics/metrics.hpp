// SPDX-License-Identifier: Apache-2.0 — planecast/metrics/metrics.hpp: image error metrics of
// SPEC §7 (RMSE, PSNR, max, 99th percentile, SSIM on luma), in linear RGB in [0, 1].
#pragma once

#include <span>

namespace planecast::metrics {

/// A read-only view of an interleaved float image, row-major, top row first. Only the first
/// three channels (linear RGB) are compared; alpha is ignored.
struct ImageView {
    std::span<const float> pixels;  ///< width·height·channels values
    int width = 0;
    int height = 0;
    int channels = 3;  ///< 3 (RGB) or 4 (RGBA)
};

/// Errors of `test` against `reference`, over all RGB samples.
struct ErrorStats {
    double rmse = 0.0;       ///< root-mean-square error
    double psnr_db = 0.0;    ///< 10·log10(1 / MSE); +infinity when the images are identical
    double max_abs = 0.0;    ///< largest absolute difference
    double p99_abs = 0.0;    ///< 99th percentile of the absolute differences (nearest rank)
    double ssim_luma = 1.0;  ///< mean SSIM of Rec. 709 luma, 8×8 windows, C1/C2 for range 1
};

/// Throws Error{Usage} if the images differ in size or channel count.
ErrorStats compare(const ImageView& reference, const ImageView& test);

/// Rec. 709 luma of pixel (x, y).
double luma(const ImageView& image, int x, int y) noexcept;

/// SSIM (Wang et al. 2004) of two luma planes over non-overlapping-stride 8×8 windows moved by
/// 4 pixels, with K1 = 0.01, K2 = 0.03, dynamic range 1. Images smaller than 8×8 use one window.
double ssim_luma(const ImageView& reference, const ImageView& test);

}  // namespace planecast::metrics
