// SPDX-License-Identifier: Apache-2.0 — libs/qc/src/nps.cpp: the radially averaged 2-D noise
// power spectrum (AAPM TG-233 §4) and the quality thumbnail with its regions drawn.
#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include <planecast/qc/image_quality.hpp>

namespace planecast::qc {
namespace {

using C = std::complex<double>;

// In-place 2-D DFT of an n x n array (separable, direct: n ≤ 64)
void dft2(std::vector<C>& a, int n) {
    std::vector<C> w(static_cast<std::size_t>(n)), tmp(static_cast<std::size_t>(n));
    for (int t = 0; t < n; ++t) w[t] = std::polar(1.0, -2.0 * std::numbers::pi * t / n);
    for (int pass = 0; pass < 2; ++pass)
        for (int r = 0; r < n; ++r) {
            const auto at = [&](int c) -> C& { return pass == 0 ? a[r * n + c] : a[c * n + r]; };
            for (int f = 0; f < n; ++f) {
                C s = 0;
                for (int c = 0; c < n; ++c) s += at(c) * w[(f * c) % n];
                tmp[f] = s;
            }
            for (int f = 0; f < n; ++f) at(f) = tmp[f];
        }
}

}  // namespace

std::vector<std::pair<double, double>> radial_nps(const std::vector<std::vector<double>>& patches,
                                                  int n, double px) {
    // NPS(fx, fy) = Δx Δy / (Nx Ny) · |DFT(patch − mean)|², averaged over patches (HU² mm²)
    std::vector<double> nps(static_cast<std::size_t>(n * n), 0.0);
    for (const auto& patch : patches) {
        double mean = 0;
        for (double x : patch) mean += x;
        mean /= static_cast<double>(patch.size());
        std::vector<C> a(patch.size());
        for (std::size_t i = 0; i < patch.size(); ++i) a[i] = patch[i] - mean;
        dft2(a, n);
        for (std::size_t i = 0; i < a.size(); ++i)
            nps[i] += std::norm(a[i]) * px * px / (n * n) / static_cast<double>(patches.size());
    }
    // Radial bins of width 1 / (n Δx) up to the Nyquist frequency, DC excluded
    const double df = 1.0 / (n * px);
    const int bins = n / 2;
    std::vector<double> sum(static_cast<std::size_t>(bins + 1), 0.0), count(sum.size(), 0.0);
    for (int v = 0; v < n; ++v)
        for (int u = 0; u < n; ++u) {
            const int fu = u <= n / 2 ? u : u - n, fv = v <= n / 2 ? v : v - n;
            const int b = static_cast<int>(std::lround(std::hypot(fu, fv)));
            if (b == 0 || b > bins) continue;
            sum[b] += nps[v * n + u], count[b] += 1.0;
        }
    std::vector<std::pair<double, double>> out;
    for (int b = 1; b <= bins; ++b)
        if (count[b] > 0) out.emplace_back(b * df, sum[b] / count[b]);
    return out;
}

void draw_thumbnail(const core::Volume& v, const BodyMask& m, std::int64_t k, bool head,
                    ImageQuality& q) {
    const auto& e = v.geometry().extent;
    const std::int64_t f = std::max<std::int64_t>(1, (std::max(e[0], e[1]) + 255) / 256);
    const int w = static_cast<int>(e[0] / f), h = static_cast<int>(e[1] / f);
    const double level = 40.0, width = head ? 80.0 : 400.0;
    q.thumb_width = w, q.thumb_height = h;
    q.thumb_rgb.assign(static_cast<std::size_t>(w) * h * 3, 0);
    const auto px = [&](int x, int y, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
        if (x < 0 || y < 0 || x >= w || y >= h) return;
        std::uint8_t* p = &q.thumb_rgb[(static_cast<std::size_t>(y) * w + x) * 3];
        p[0] = r, p[1] = g, p[2] = b;
    };
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const double hu = v.at(x * f, y * f, k);
            const double t = std::clamp((hu - (level - width / 2)) / width, 0.0, 1.0);
            const auto g = static_cast<std::uint8_t>(std::lround(255 * t));
            px(x, y, g, g, g);
        }
    // Body outline in red: a body pixel with a 4-neighbour outside
    const auto in = [&](int x, int y) {
        return x >= 0 && y >= 0 && x < w && y < h && m.inside[v.linear_index(x * f, y * f, k)];
    };
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            if (in(x, y) && (!in(x - 1, y) || !in(x + 1, y) || !in(x, y - 1) || !in(x, y + 1)))
                px(x, y, 230, 40, 40);
    for (const Roi& r : q.rois) {
        const bool air = r.name == "air";
        const int x0 = static_cast<int>(r.i0 / f), y0 = static_cast<int>(r.j0 / f);
        const int s = static_cast<int>(std::max<std::int64_t>(1, r.size / f));
        for (int t = 0; t <= s; ++t)
            for (const auto& [x, y] : {std::pair{x0 + t, y0}, std::pair{x0 + t, y0 + s},
                                       std::pair{x0, y0 + t}, std::pair{x0 + s, y0 + t}})
                px(x, y, air ? 255 : 40, 255, air ? 0 : 40);
    }
}

}  // namespace planecast::qc
