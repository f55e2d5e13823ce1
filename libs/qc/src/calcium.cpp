// SPDX-License-Identifier: Apache-2.0 — libs/qc/src/calcium.cpp: Agatston, volume and mass
// scores: slice lesions (8-connected, ≥ 130 HU, ≥ 1 mm²) grouped into 3-D lesions.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include <planecast/qc/calcium.hpp>

namespace planecast::qc {
namespace {

std::string lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

struct SliceLesion {
    std::int64_t k = 0;
    double area_mm2 = 0.0, peak = 0.0, sum_hu = 0.0;
    std::vector<std::size_t> voxels;
};

// 8-connected components of ≥ threshold pixels in slice k
std::vector<SliceLesion> slice_lesions(const core::Volume& v, std::int64_t k, double thr,
                                       std::vector<int>& label) {
    const auto& e = v.geometry().extent;
    const double px = v.geometry().spacing.x * v.geometry().spacing.y;
    std::vector<SliceLesion> out;
    std::vector<std::int64_t> stack;
    for (std::int64_t j = 0; j < e[1]; ++j)
        for (std::int64_t i = 0; i < e[0]; ++i) {
            const std::size_t idx = v.linear_index(i, j, k);
            if (label[idx] != 0 || v.at(i, j, k) < thr) continue;
            SliceLesion l;
            l.k = k;
            label[idx] = -1;
            stack.assign(1, j * e[0] + i);
            while (!stack.empty()) {
                const std::int64_t p = stack.back();
                stack.pop_back();
                const std::int64_t pi = p % e[0], pj = p / e[0];
                const double hu = v.at(pi, pj, k);
                l.voxels.push_back(v.linear_index(pi, pj, k));
                l.peak = std::max(l.peak, hu);
                l.sum_hu += hu;
                for (std::int64_t dj = -1; dj <= 1; ++dj)
                    for (std::int64_t di = -1; di <= 1; ++di) {
                        const std::int64_t ni = pi + di, nj = pj + dj;
                        if (ni < 0 || nj < 0 || ni >= e[0] || nj >= e[1]) continue;
                        const std::size_t n = v.linear_index(ni, nj, k);
                        if (label[n] != 0 || v.at(ni, nj, k) < thr) continue;
                        label[n] = -1;
                        stack.push_back(nj * e[0] + ni);
                    }
            }
            l.area_mm2 = static_cast<double>(l.voxels.size()) * px;
            out.push_back(std::move(l));
        }
    return out;
}

// Union-find over slice lesions: two touch when 8-neighbours in adjacent slices overlap
struct Groups {
    std::vector<std::size_t> parent;
    std::size_t find(std::size_t a) {
        while (parent[a] != a) a = parent[a] = parent[parent[a]];
        return a;
    }
};

bool inside(const std::array<double, 3>& c, const std::optional<std::array<std::int64_t, 6>>& b) {
    if (!b) return true;
    const auto& x = *b;
    return c[0] >= x[0] && c[0] < x[1] && c[1] >= x[2] && c[1] < x[3] && c[2] >= x[4] &&
           c[2] < x[5];
}

}  // namespace

int agatston_weight(double peak) noexcept {
    if (peak >= 400.0) return 4;
    if (peak >= 300.0) return 3;
    if (peak >= 200.0) return 2;
    if (peak >= 130.0) return 1;
    return 0;
}

// docs/report.md "Coronary calcium": ribs lateral, sternum anterior, spine posterior of the box
std::array<std::int64_t, 6> heart_region(const core::Volume& v, const BodyMask& m) {
    const auto& e = v.geometry().extent;
    std::int64_t i0 = e[0], i1 = -1, j0 = e[1], j1 = -1;
    for (std::int64_t k = 0; k < e[2]; ++k)
        for (std::int64_t j = 0; j < e[1]; ++j)
            for (std::int64_t i = 0; i < e[0]; ++i)
                if (m.inside[v.linear_index(i, j, k)])
                    i0 = std::min(i0, i), i1 = std::max(i1, i), j0 = std::min(j0, j),
                    j1 = std::max(j1, j);
    if (i1 < 0) return {0, e[0], 0, e[1], 0, e[2]};
    const double w = static_cast<double>(i1 - i0), h = static_cast<double>(j1 - j0);
    return {i0 + std::llround(0.2 * w),
            i0 + std::llround(0.8 * w),
            j0 + std::llround(0.2 * h),
            j0 + std::llround(0.75 * h),
            0,
            e[2]};
}

// The 90th percentile HU of the heart region's voxels in [-30, 600] HU: the brightest tenth is
// the contrast-filled chambers and aorta of an enhanced scan, blood and myocardium without one
// (a median is held near 100 HU by myocardium and chest-wall muscle in an enhanced scan whose
// box, as when the body is cut by the field of view, holds much muscle)
std::optional<double> blood_pool_hu(const core::Volume& v, const std::array<std::int64_t, 6>& b) {
    std::vector<double> x;
    for (std::int64_t k = b[4]; k < b[5]; k += 2)
        for (std::int64_t j = b[2]; j < b[3]; j += 2)
            for (std::int64_t i = b[0]; i < b[1]; i += 2) {
                const double hu = v.at(i, j, k);
                if (hu >= -30.0 && hu <= 600.0) x.push_back(hu);
            }
    if (x.size() < 100) return std::nullopt;
    const std::size_t q = x.size() * 9 / 10;
    std::nth_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(q), x.end());
    return x[q];
}

CalciumScore score_calcium(const core::Volume& v, const CalciumOptions& o) {
    const auto& g = v.geometry();
    CalciumScore s;
    s.increment_mm = g.spacing.z;
    s.scale = g.spacing.z / o.reference_mm;
    std::vector<int> label(v.size(), 0);
    std::vector<SliceLesion> all;
    for (std::int64_t k = 0; k < g.extent[2]; ++k)
        for (auto& l : slice_lesions(v, k, o.threshold_hu, label))
            if (l.area_mm2 >= o.min_area_mm2) all.push_back(std::move(l));
    // Label each kept slice lesion's voxels with its number + 1, then join across slices
    std::fill(label.begin(), label.end(), 0);
    for (std::size_t n = 0; n < all.size(); ++n)
        for (const std::size_t idx : all[n].voxels) label[idx] = static_cast<int>(n + 1);
    Groups u{std::vector<std::size_t>(all.size())};
    for (std::size_t n = 0; n < all.size(); ++n) u.parent[n] = n;
    const std::int64_t plane = g.extent[0] * g.extent[1];
    for (std::size_t n = 0; n < all.size(); ++n) {
        if (all[n].k + 1 >= g.extent[2]) continue;
        for (const std::size_t idx : all[n].voxels) {
            const std::int64_t p = static_cast<std::int64_t>(idx) % plane;
            const std::int64_t i = p % g.extent[0], j = p / g.extent[0];
            for (std::int64_t dj = -1; dj <= 1; ++dj)
                for (std::int64_t di = -1; di <= 1; ++di) {
                    const std::int64_t ni = i + di, nj = j + dj;
                    if (ni < 0 || nj < 0 || ni >= g.extent[0] || nj >= g.extent[1]) continue;
                    const int m = label[v.linear_index(ni, nj, all[n].k + 1)];
                    if (m > 0) u.parent[u.find(n)] = u.find(static_cast<std::size_t>(m - 1));
                }
        }
    }
    // Per 3-D lesion: Agatston = Σ slices area · weight(slice peak) · scale
    std::vector<CalciumLesion> lesions(all.size());
    std::vector<std::array<double, 4>> centroid(all.size(), {0, 0, 0, 0});
    const double vox_mm3 = g.spacing.x * g.spacing.y * g.spacing.z;
    for (std::size_t n = 0; n < all.size(); ++n) {
        const std::size_t r = u.find(n);
        CalciumLesion& L = lesions[r];
        const SliceLesion& l = all[n];
        L.agatston += l.area_mm2 * agatston_weight(l.peak) * s.scale;
        L.volume_mm3 += static_cast<double>(l.voxels.size()) * vox_mm3;
        L.mass_mg += o.mass_calibration * l.sum_hu * vox_mm3 / 1000.0;
        L.peak_hu = std::max(L.peak_hu, l.peak);
        ++L.slices;
        for (const std::size_t idx : l.voxels) {
            const std::int64_t p = static_cast<std::int64_t>(idx) % plane;
            centroid[r][0] += static_cast<double>(p % g.extent[0]);
            centroid[r][1] += static_cast<double>(p / g.extent[0]);
            centroid[r][2] += static_cast<double>(l.k);
            centroid[r][3] += 1.0;
        }
    }
    for (std::size_t r = 0; r < all.size(); ++r) {
        if (u.find(r) != r) continue;
        CalciumLesion L = lesions[r];
        for (int a = 0; a < 3; ++a) L.centroid_index[a] = centroid[r][a] / centroid[r][3];
        if (L.volume_mm3 > o.max_lesion_mm3) {
            std::ostringstream why;
            why << "bone: a connected " << L.volume_mm3 << " mm³ structure (> " << o.max_lesion_mm3
                << " mm³)";
            L.excluded = why.str();
        } else if (!inside(L.centroid_index, o.heart_box)) {
            L.excluded = "outside the heart region";
        }
        if (L.excluded.empty()) {
            s.agatston += L.agatston;
            s.volume_mm3 += L.volume_mm3;
            s.mass_mg += L.mass_mg;
        }
        s.lesions.push_back(L);
    }
    std::sort(
        s.lesions.begin(), s.lesions.end(),
        [](const CalciumLesion& a, const CalciumLesion& b) { return a.agatston > b.agatston; });
    return s;
}

CalciumDecision decide_calcium(const CalciumInputs& in) {
    const std::string text = lower(in.body_part + " " + in.description);
    const bool cardiac =
        text.find("heart") != std::string::npos || text.find("card") != std::string::npos ||
        text.find("coronar") != std::string::npos || text.find("calc") != std::string::npos ||
        text.find("casc") != std::string::npos;
    if (in.modality != "CT") return {false, "not scored: not CT (Modality " + in.modality + ")"};
    if (!cardiac)
        return {false,
                "not scored: BodyPartExamined / SeriesDescription name no cardiac, coronary or "
                "calcium scan"};
    if (!in.contrast_agent.empty())
        return {false, "not scored: ContrastBolusAgent \"" + in.contrast_agent +
                           "\" (calcium scoring needs a non-contrast scan)"};
    if (in.blood_pool_hu && *in.blood_pool_hu > 120.0) {
        std::ostringstream o;
        o << "not scored: the heart region's blood pool is " << *in.blood_pool_hu
          << " HU (> 120 HU: contrast-enhanced)";
        return {false, o.str()};
    }
    std::ostringstream o;
    o << "scored: a cardiac CT without ContrastBolusAgent";
    if (in.blood_pool_hu) o << ", blood pool " << *in.blood_pool_hu << " HU (≤ 120 HU)";
    if (in.slice_thickness_mm && std::abs(*in.slice_thickness_mm - 3.0) > 0.05)
        o << "; slices " << *in.slice_thickness_mm
          << " mm, not 3 mm: the scores are scaled by increment / 3 mm";
    return {true, o.str()};
}

}  // namespace planecast::qc
