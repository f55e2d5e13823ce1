// SPDX-License-Identifier: Apache-2.0 — libs/volume/test/resample_scenes.hpp: the acquisition
// scenes of issue 4 (tilt ±15°/±25°, irregular, missing slice, oblique) and the comparison of a
// resampled volume with a field at every output voxel's patient position (test-only header).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "stack_fixture.hpp"
#include <gtest/gtest.h>

#include <planecast/phantom/phantom.hpp>
#include <planecast/volume/resample.hpp>

namespace planecast::volume::testing {

using core::Geometry;
using core::Vec3;

inline double linear_field(Vec3 p) { return 3.0 + 0.8 * p.x - 1.7 * p.y + 2.3 * p.z; }

inline double head(Vec3 p) { return phantom::hu_at(phantom::Anatomy::Head, p); }

// Every acquired slice's four corner voxel centres lie inside the output grid's box.
inline void expect_grid_covers_slices(const Stack& in, const Geometry& out) {
    ASSERT_TRUE(out.is_orthonormal(1e-9));
    const Geometry& g = in.volume.geometry();
    const auto to_index = out.patient_to_index();
    for (std::int64_t k = 0; k < g.extent[2]; ++k)
        for (int c = 0; c < 4; ++c) {
            const double u = (c & 1) ? double(g.extent[0] - 1) : 0.0;
            const double v = (c & 2) ? double(g.extent[1] - 1) : 0.0;
            const double o = in.slice_offsets_mm.empty() ? double(k) * g.spacing[2]
                                                         : in.slice_offsets_mm[std::size_t(k)];
            const Vec3 p = g.origin + (u * g.spacing[0]) * g.direction.column(0) +
                           (v * g.spacing[1]) * g.direction.column(1) + o * g.direction.column(2);
            const Vec3 idx = to_index.apply(p);
            for (int a = 0; a < 3; ++a) {
                EXPECT_GE(idx[a], -1e-6) << "slice " << k << " corner " << c;
                EXPECT_LE(idx[a], double(out.extent[a] - 1) + 1e-6)
                    << "slice " << k << " corner " << c;
            }
        }
}

// True when the interpolation stencil of p lies in the acquired field: its height on the normal
// within the slices and its projection inside the in-plane field of every slice, with margin.
inline bool well_inside(const Stack& in, Vec3 p, double margin_mm) {
    const Geometry& g = in.volume.geometry();
    const Vec3 c0 = g.direction.column(0), c1 = g.direction.column(1), c2 = g.direction.column(2);
    const Vec3 n = core::normalized(core::cross(c0, c1));
    const double h = core::dot(p - g.origin, n);
    const double h_first = 0.0, h_last = in.slice_offsets_mm.back() * core::dot(c2, n);
    if (h < h_first + margin_mm || h > h_last - margin_mm) return false;
    // The slice through p's own height starts at origin + o·c2; p − that start lies in-plane
    const Vec3 q = p - g.origin - (h / core::dot(c2, n)) * c2;
    const double u = core::dot(q, c0), v = core::dot(q, c1);
    return u > margin_mm && v > margin_mm &&
           u < g.spacing[0] * double(g.extent[0] - 1) - margin_mm &&
           v < g.spacing[1] * double(g.extent[1] - 1) - margin_mm;
}

// The edge mask: p counts only if the phantom's range over the linear stencil's box (a cube of
// half-size max(pixel, largest slice gap) + 0.25 mm, sampled on a 5×5×5 lattice finer than the
// phantom's 1.5 mm edges) is at most kFlatHu. A linear blend of values from that box is then
// within kFlatHu of the truth, so the bound is honest; low-contrast edges (grey/white matter,
// 8 HU) stay in the test and expose misplacement, high-contrast ones (bone, air) are masked.
inline constexpr double kFlatHu = 10.0;
inline bool flat_around(Vec3 p, double half_mm) {
    double lo = 1e300, hi = -1e300;
    for (int a = 0; a < 5; ++a)
        for (int b = 0; b < 5; ++b)
            for (int c = 0; c < 5; ++c) {
                const Vec3 q = p + Vec3{(a / 2.0 - 1.0) * half_mm, (b / 2.0 - 1.0) * half_mm,
                                        (c / 2.0 - 1.0) * half_mm};
                const double v = head(q);
                lo = std::min(lo, v);
                hi = std::max(hi, v);
                if (hi - lo > kFlatHu) return false;
            }
    return true;
}

struct Errors {
    double rms = 0.0, max = 0.0;
    std::int64_t count = 0, edge_masked = 0;
};

// Compares every 3rd output voxel (each axis) well inside the field with `truth`.
inline Errors compare(const Stack& in, const ResampleResult& r, double (*truth)(Vec3),
                      double mask_mm) {
    const Geometry& out = r.volume.geometry();
    const auto to_patient = out.index_to_patient();
    Errors e;
    double sum2 = 0.0;
    for (std::int64_t k = 1; k < out.extent[2]; k += 3)
        for (std::int64_t j = 1; j < out.extent[1]; j += 3)
            for (std::int64_t i = 1; i < out.extent[0]; i += 3) {
                const Vec3 p = to_patient.apply({double(i), double(j), double(k)});
                if (!well_inside(in, p, 2.0)) continue;
                if (mask_mm > 0.0 && !flat_around(p, mask_mm)) {
                    ++e.edge_masked;
                    continue;
                }
                const double d = r.volume.at(i, j, k) - truth(p);
                sum2 += d * d;
                e.max = std::max(e.max, std::abs(d));
                ++e.count;
            }
    e.rms = e.count ? std::sqrt(sum2 / double(e.count)) : 0.0;
    return e;
}

struct Scene {
    const char* name;
    Acquisition acq;
    ResampleOptions options;
};

inline std::vector<Scene> scenes() {
    std::vector<Scene> s;
    for (double tilt : {15.0, -15.0, 25.0, -25.0}) {
        Acquisition a;
        a.tilt_deg = tilt;
        a.heights_mm = regular_heights(-12.0, 2.0, 26);
        s.push_back({tilt == 15.0    ? "tilt_p15"
                     : tilt == -15.0 ? "tilt_m15"
                     : tilt == 25.0  ? "tilt_p25"
                                     : "tilt_m25",
                     a,
                     {}});
    }
    Acquisition irregular;
    irregular.heights_mm = {-12.0};
    for (int k = 1; k < 26; ++k)
        irregular.heights_mm.push_back(irregular.heights_mm.back() + (k % 2 ? 1.5 : 2.5));
    s.push_back({"irregular", irregular, {}});
    Acquisition tilted_irregular = irregular;
    tilted_irregular.tilt_deg = 15.0;
    s.push_back({"irregular_tilt_p15", tilted_irregular, {}});
    Acquisition missing;
    missing.heights_mm = regular_heights(-12.0, 2.0, 27);
    missing.heights_mm.erase(missing.heights_mm.begin() + 13);
    s.push_back({"missing_slice", missing, {}});
    Acquisition oblique;
    oblique.rot_z_deg = 30.0;
    oblique.rot_x_deg = 20.0;
    oblique.heights_mm = regular_heights(-12.0, 2.0, 26);
    ResampleOptions lps;
    lps.orientation = Orientation::Lps;
    s.push_back({"oblique_to_lps", oblique, lps});
    ResampleOptions ras_iso;
    ras_iso.orientation = Orientation::Ras;
    ras_iso.spacing.mode = Spacing::Mode::Iso;
    Acquisition oblique_tilt = oblique;
    oblique_tilt.tilt_deg = -25.0;
    s.push_back({"oblique_tilt_m25_to_ras_iso", oblique_tilt, ras_iso});
    return s;
}

inline void PrintTo(const Scene& s, std::ostream* os) { *os << s.name; }

}  // namespace planecast::volume::testing
