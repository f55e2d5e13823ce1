// SPDX-License-Identifier: Apache-2.0 — planecast/testing/slice_truth.hpp (planecast_testing): the
// truth of a resampled voxel from the acquired slices themselves (issue 4): bilinear within each of
// the two bracketing slices, each at its own ImagePositionPatient, linear between them along the
// slice normal. Written from the DICOM geometry (IPP per slice, IOP, PixelSpacing), independently
// of libs/volume's resampler: no shared code, no offsets along a stack axis, no shear model.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numeric>
#include <optional>
#include <utility>
#include <vector>

#include <planecast/core/geometry.hpp>
#include <planecast/core/volume.hpp>

namespace planecast::testing {

struct AcquiredSlices {
    core::Vec3 row, column;          ///< ImageOrientationPatient: unit row and column cosines
    double row_spacing_mm = 1.0;     ///< between columns (along `row`)
    double column_spacing_mm = 1.0;  ///< between rows (along `column`)
    std::int64_t columns = 0, rows = 0;
    std::vector<core::Vec3> positions;  ///< ImagePositionPatient of each slice, any order
    std::function<double(std::size_t slice, std::int64_t col, std::int64_t row)> pixel;
};

/// The slices of a stored stack `v` as a scanner describes them: IOP, PixelSpacing and size from
/// the volume's geometry, slice k at `positions[k]`, its pixels read from `v` (which must
/// outlive the result).
inline AcquiredSlices slices_of(const core::Volume& v, std::vector<core::Vec3> positions) {
    const auto& g = v.geometry();
    AcquiredSlices a;
    a.row = g.direction.column(0);
    a.column = g.direction.column(1);
    a.row_spacing_mm = g.spacing[0];
    a.column_spacing_mm = g.spacing[1];
    a.columns = g.extent[0];
    a.rows = g.extent[1];
    a.positions = std::move(positions);
    const core::Volume* p = &v;
    a.pixel = [p](std::size_t k, std::int64_t i, std::int64_t j) {
        return p->at(i, j, std::int64_t(k));
    };
    return a;
}

/// The truth at LPS point p, or nullopt when p is outside the slices' stack or field of view.
inline std::optional<double> truth_at(const AcquiredSlices& s, const core::Vec3& p) {
    const core::Vec3 n = core::normalized(core::cross(s.row, s.column));
    // Heights of the slices along the normal, in ascending order
    std::vector<std::size_t> order(s.positions.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return core::dot(s.positions[a], n) < core::dot(s.positions[b], n);
    });
    const double h = core::dot(p, n);
    auto height = [&](std::size_t i) { return core::dot(s.positions[order[i]], n); };
    if (order.empty() || h < height(0) || h > height(order.size() - 1)) return std::nullopt;
    std::size_t lo = 0;
    while (lo + 1 < order.size() && height(lo + 1) < h) ++lo;
    const std::size_t hi = std::min(lo + 1, order.size() - 1);
    const double f = hi == lo ? 0.0 : (h - height(lo)) / (height(hi) - height(lo));

    // Bilinear in one slice at the foot of the perpendicular from p
    auto in_slice = [&](std::size_t slice) -> std::optional<double> {
        const core::Vec3 ipp = s.positions[slice];
        const core::Vec3 foot = p - (h - core::dot(ipp, n)) * n;
        const double u = core::dot(foot - ipp, s.row) / s.row_spacing_mm;
        const double v = core::dot(foot - ipp, s.column) / s.column_spacing_mm;
        if (u < 0.0 || v < 0.0 || u > double(s.columns - 1) || v > double(s.rows - 1))
            return std::nullopt;
        const auto i0 =
            std::min<std::int64_t>(std::int64_t(u), s.columns - 2 < 0 ? 0 : s.columns - 2);
        const auto j0 = std::min<std::int64_t>(std::int64_t(v), s.rows - 2 < 0 ? 0 : s.rows - 2);
        const auto i1 = std::min(i0 + 1, s.columns - 1), j1 = std::min(j0 + 1, s.rows - 1);
        const double fu = u - double(i0), fv = v - double(j0);
        return (1 - fv) * ((1 - fu) * s.pixel(slice, i0, j0) + fu * s.pixel(slice, i1, j0)) +
               fv * ((1 - fu) * s.pixel(slice, i0, j1) + fu * s.pixel(slice, i1, j1));
    };
    const auto a = in_slice(order[lo]);
    const auto b = in_slice(order[hi]);
    if (!a || !b) return std::nullopt;
    return (1 - f) * *a + f * *b;
}

/// How a resampled volume compares with the slice truth: every `step`th voxel per axis over
/// tissue (truth > −500 HU).
struct TruthStats {
    double rms = 0.0, max = 0.0;
    std::int64_t count = 0;
};
inline TruthStats against_truth(const AcquiredSlices& s, const core::Volume& v, int step) {
    const auto to_patient = v.geometry().index_to_patient();
    TruthStats st;
    double sum2 = 0.0;
    const auto& e = v.geometry().extent;
    for (std::int64_t k = 0; k < e[2]; k += step)
        for (std::int64_t j = 0; j < e[1]; j += step)
            for (std::int64_t i = 0; i < e[0]; i += step) {
                const auto t = truth_at(s, to_patient.apply({double(i), double(j), double(k)}));
                if (!t || *t <= -500.0) continue;
                const double d = v.at(i, j, k) - *t;
                sum2 += d * d, st.max = std::max(st.max, std::abs(d)), ++st.count;
            }
    st.rms = st.count ? std::sqrt(sum2 / double(st.count)) : 0.0;
    return st;
}

}  // namespace planecast::testing
