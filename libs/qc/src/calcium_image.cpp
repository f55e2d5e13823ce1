// SPDX-License-Identifier: Apache-2.0 — libs/qc/src/calcium_image.cpp: the calcium figure of the
// report: an axial MIP of the acquired slices with the heart region and the lesions drawn.
#include <algorithm>
#include <cmath>

#include <planecast/qc/calcium.hpp>

namespace planecast::qc {
namespace {

struct Canvas {
    int w = 0, h = 0;
    std::vector<std::uint8_t>& rgb;
    void put(std::int64_t x, std::int64_t y, std::array<std::uint8_t, 3> c) {
        if (x < 0 || y < 0 || x >= w || y >= h) return;
        const auto o = static_cast<std::size_t>(3 * (y * w + x));
        rgb[o] = c[0], rgb[o + 1] = c[1], rgb[o + 2] = c[2];
    }
    void ring(double cx, double cy, double r, std::array<std::uint8_t, 3> c) {
        const int n = std::max(16, static_cast<int>(8 * r));
        for (int a = 0; a < n; ++a)
            for (double dr : {0.0, 1.0}) {
                const double t = 2.0 * 3.14159265358979 * a / n;
                put(std::llround(cx + (r + dr) * std::cos(t)),
                    std::llround(cy + (r + dr) * std::sin(t)), c);
            }
    }
};

}  // namespace

CalciumImage draw_calcium(const core::Volume& v, const CalciumScore& s, const CalciumOptions& o) {
    const auto& e = v.geometry().extent;
    CalciumImage im;
    im.width = static_cast<int>(e[0]);
    im.height = static_cast<int>(e[1]);
    im.rgb.assign(static_cast<std::size_t>(3 * e[0] * e[1]), 0);
    for (std::int64_t j = 0; j < e[1]; ++j)
        for (std::int64_t i = 0; i < e[0]; ++i) {
            double m = -1024.0;
            for (std::int64_t k = 0; k < e[2]; ++k) m = std::max(m, v.at(i, j, k));
            const double g = std::clamp((m + 200.0) / 1000.0, 0.0, 1.0);
            const auto c = static_cast<std::uint8_t>(std::lround(255.0 * g));
            const auto p = static_cast<std::size_t>(3 * (j * e[0] + i));
            im.rgb[p] = im.rgb[p + 1] = im.rgb[p + 2] = c;
        }
    Canvas cv{im.width, im.height, im.rgb};
    if (o.heart_box) {
        const auto& b = *o.heart_box;
        for (std::int64_t i = b[0]; i < b[1]; ++i)
            cv.put(i, b[2], {0, 220, 255}), cv.put(i, b[3] - 1, {0, 220, 255});
        for (std::int64_t j = b[2]; j < b[3]; ++j)
            cv.put(b[0], j, {0, 220, 255}), cv.put(b[1] - 1, j, {0, 220, 255});
    }
    const double px = std::max(1e-6, v.geometry().spacing.x);
    for (const auto& l : s.lesions) {
        const double ci = l.centroid_index[0], cj = l.centroid_index[1];
        if (!l.excluded.empty()) {  // a small yellow cross: bone and lesions outside the heart
            for (int d = -3; d <= 3; ++d)
                cv.put(std::llround(ci) + d, std::llround(cj), {255, 220, 0}),
                    cv.put(std::llround(ci), std::llround(cj) + d, {255, 220, 0});
            continue;
        }
        // A red ring 3 mm outside the lesion's equivalent-sphere radius
        const double r_mm = std::cbrt(3.0 * l.volume_mm3 / (4.0 * 3.14159265358979)) + 3.0;
        cv.ring(ci, cj, r_mm / px, {255, 40, 40});
    }
    return im;
}

}  // namespace planecast::qc
