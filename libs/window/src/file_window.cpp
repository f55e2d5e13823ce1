// SPDX-License-Identifier: Apache-2.0 — libs/window/src/file_window.cpp: per-slice file windows.
#include <algorithm>
#include <cmath>
#include <numbers>

#include <planecast/window/file_window.hpp>

namespace planecast::window {

int acquired_slice(const core::Geometry& volume, const std::vector<core::Vec3>& positions,
                   const Mpr& mpr, double index) {
    const auto& d = volume.direction;
    const core::Vec3 n = core::normalized(core::cross(d.column(0), d.column(1)));
    if (std::abs(core::dot(n, mpr.normal())) < std::cos(0.5 * std::numbers::pi / 180.0)) return -1;
    const double tol = 0.25 * volume.spacing[2], at = mpr.plane_mm(index);
    for (std::size_t k = 0; k < positions.size(); ++k)
        if (std::abs(core::dot(positions[k], mpr.normal()) - at) <= tol) return static_cast<int>(k);
    return -1;
}

FileWindowChoice choose_file_window(const std::vector<std::vector<double>>& centers,
                                    const std::vector<std::vector<double>>& widths,
                                    std::size_t index, int slice, const VoiWindow& fallback) {
    const auto own = [&](std::size_t s) {
        return s < centers.size() && s < widths.size() &&
               index < std::min(centers[s].size(), widths[s].size());
    };
    FileWindowChoice c;
    c.window = fallback;
    for (std::size_t s = 0; s < centers.size(); ++s)
        c.slices_differ =
            c.slices_differ ||
            (own(s) && own(0) &&
             (centers[s][index] != centers[0][index] || widths[s][index] != widths[0][index]));
    c.slice = slice >= 0 && own(static_cast<std::size_t>(slice)) ? std::size_t(slice) : 0;
    if (own(c.slice)) {
        c.window.center = centers[c.slice][index];
        c.window.width = widths[c.slice][index];
    }
    c.note = "file-window=" + std::to_string(index) + "@slice" + std::to_string(c.slice);
    return c;
}

}  // namespace planecast::window
