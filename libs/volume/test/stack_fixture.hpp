// SPDX-License-Identifier: Apache-2.0 — libs/volume/test/stack_fixture.hpp: acquired stacks built
// in-process from a field (tilted, irregular, oblique), as a scanner would write them.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

#include <planecast/core/parallel.hpp>
#include <planecast/core/volume.hpp>
#include <planecast/volume/resample.hpp>

namespace planecast::volume::testing {

/// How the scanner acquired the stack: in-plane axes rotated by `rot_z_deg` then `rot_x_deg`,
/// gantry tilt `tilt_deg` (slice axis leaning towards the column direction), and the slice
/// positions `heights_mm` on the slice normal (irregular or with gaps as given).
struct Acquisition {
    double tilt_deg = 0.0;
    double rot_z_deg = 0.0, rot_x_deg = 0.0;
    double pixel_mm = 1.5;
    std::int64_t columns = 108, rows = 134;
    std::vector<double> heights_mm;
    bool int16 = true;
};

inline std::vector<double> regular_heights(double from, double step, int count) {
    std::vector<double> h;
    for (int k = 0; k < count; ++k) h.push_back(from + step * k);
    return h;
}

inline core::Mat3 rotation(double rot_z_deg, double rot_x_deg) {
    const double a = rot_z_deg * M_PI / 180.0, b = rot_x_deg * M_PI / 180.0;
    const core::Mat3 rz{{std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1}};
    const core::Mat3 rx{{1, 0, 0, 0, std::cos(b), -std::sin(b), 0, std::sin(b), std::cos(b)}};
    return rx * rz;
}

/// The stack: voxel (i, j, k) holds field(p) at its LPS centre p (rounded when int16). The
/// in-plane field of view is centred on the normal through the LPS origin.
inline Stack make_stack(const Acquisition& a, const std::function<double(core::Vec3)>& field) {
    const core::Mat3 r = rotation(a.rot_z_deg, a.rot_x_deg);
    const core::Vec3 c0 = r.column(0), c1 = r.column(1), n = r.column(2);
    const double t = a.tilt_deg * M_PI / 180.0;
    const core::Vec3 c2 = std::cos(t) * n + std::sin(t) * c1;
    core::Geometry g;
    g.extent = {a.columns, a.rows, static_cast<std::int64_t>(a.heights_mm.size())};
    const double nominal = a.heights_mm.size() > 1 ? a.heights_mm[1] - a.heights_mm[0] : 1.0;
    g.spacing = {a.pixel_mm, a.pixel_mm, nominal / std::cos(t)};
    g.direction = core::Mat3::from_columns(c0, c1, c2);
    g.origin = (-0.5 * a.pixel_mm * static_cast<double>(a.columns - 1)) * c0 +
               (-0.5 * a.pixel_mm * static_cast<double>(a.rows - 1)) * c1 +
               (a.heights_mm.front() / std::cos(t)) * c2;
    Stack s;
    for (double h : a.heights_mm)
        s.slice_offsets_mm.push_back((h - a.heights_mm.front()) / std::cos(t));
    s.volume = a.int16 ? core::Volume::make_int16(g) : core::Volume::make_float(g);
    core::Volume& v = s.volume;
    core::parallel_for(g.extent[2], 0, [&](std::int64_t k) {
        const core::Vec3 base = g.origin + s.slice_offsets_mm[static_cast<std::size_t>(k)] * c2;
        for (std::int64_t j = 0; j < g.extent[1]; ++j)
            for (std::int64_t i = 0; i < g.extent[0]; ++i)
                v.set(i, j, k,
                      field(base + (static_cast<double>(i) * a.pixel_mm) * c0 +
                            (static_cast<double>(j) * a.pixel_mm) * c1));
    });
    return s;
}

}  // namespace planecast::volume::testing
