// SPDX-License-Identifier: Apache-2.0 — libs/render/src/intervals.hpp: the interval iterator: walks
// the macro cells along a ray and yields the stretches [t0, t1] an integrator needs (empty-space
// skipping in composite, MIP/MinIP skipping, the pre-integration margin).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "job.hpp"

namespace planecast::render::detail {

/// Walks the macro cells along the sampled segment (3-D DDA) and calls run(ta, tb) for each
/// stretch of cells that need(cell index) says must be sampled, widened by `margin` mm (how far
/// a sample's value reaches) plus a little for float rounding. Returns false when run()
/// stopped the ray. kEager samples each needed cell as soon as it is found (MIP/MinIP, whose
/// need() depends on what was sampled before) instead of merging runs of cells first.
template <bool kEager = false, class Need, class Run>
inline bool occupied_runs(const Job& job, const RaySetup& rs, const RayFrame& fr, float margin,
                          Need&& need, Run&& run) noexcept {
    // Per-axis state in named scalars (not arrays indexed by a run-time axis), so that the
    // walk through empty cells stays in registers: this loop is the cost of skipping air.
    const double b = job.cell;
    const core::Vec3 p0 = rs.o + rs.t_in * rs.d;
    const std::int64_t cstride[3] = {1, job.nc[0],
                                     static_cast<std::int64_t>(job.nc[0]) * job.nc[1]};
    double tm[3], td[3];
    std::int64_t step[3], ci = 0;
    int left[3];
    for (int a = 0; a < 3; ++a) {
        const double x = std::clamp(p0[a], 0.0, static_cast<double>(job.grid.hi[a]));
        const int c = std::clamp(static_cast<int>(std::floor(x / b)), 0, job.nc[a] - 1);
        ci += c * cstride[a];
        const double d = rs.d[a];
        if (d > 1e-12) {
            step[a] = cstride[a], left[a] = job.nc[a] - 1 - c;
            tm[a] = ((c + 1) * b - p0[a]) / d, td[a] = b / d;
        } else if (d < -1e-12) {
            step[a] = -cstride[a], left[a] = c;
            tm[a] = (c * b - p0[a]) / d, td[a] = -b / d;
        } else {
            step[a] = 0, left[a] = 0;
            tm[a] = td[a] = std::numeric_limits<double>::infinity();
        }
        // The last cell along an axis reaches to the domain's end: an extent of 1 is the slab
        // [-0.5, 0.5], whose half below index 0 lies beyond cell 0's lower boundary (a ray
        // going down would otherwise stop at 0 and lose half the slab)
        if (left[a] == 0) tm[a] = std::numeric_limits<double>::infinity();
    }
    double tx = tm[0], ty = tm[1], tz = tm[2];
    const double dx = td[0], dy = td[1], dz = td[2];
    int lx = left[0], ly = left[1], lz = left[2];
    const std::int64_t sx = step[0], sy = step[1], sz = step[2];

    const double end = fr.tau_end, pad = margin + 1e-3;
    double t = 0.0, run_lo = 0.0, run_hi = -1.0;  // the pending run (none while run_hi < 0)
    auto flush = [&] {
        return run(static_cast<float>(std::max(run_lo - pad, 0.0)),
                   static_cast<float>(std::min(run_hi + pad, end)));
    };
    while (t <= end) {
        const int a = tx < ty ? (tx < tz ? 0 : 2) : (ty < tz ? 1 : 2);
        const double t_next = a == 0 ? tx : (a == 1 ? ty : tz);
        if (need(ci)) {
            if (run_hi < 0.0) {
                run_lo = t;
            } else if (t - run_hi > 2.0 * pad) {  // a real gap: emit the pending run
                if (!flush()) return false;
                run_lo = t;
            }
            run_hi = std::min(t_next, end);
            if constexpr (kEager) {
                if (!flush()) return false;
                run_hi = -1.0;
            }
        }
        if (a == 0) {
            if (sx == 0 || --lx < 0) break;
            ci += sx, t = tx, tx += dx;
        } else if (a == 1) {
            if (sy == 0 || --ly < 0) break;
            ci += sy, t = ty, ty += dy;
        } else {
            if (sz == 0 || --lz < 0) break;
            ci += sz, t = tz, tz += dz;
        }
    }
    return run_hi >= 0.0 ? flush() : true;
}

}  // namespace planecast::render::detail
