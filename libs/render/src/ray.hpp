// SPDX-License-Identifier: Apache-2.0 — libs/render/src/ray.hpp: one ray in index space: clipped to
// the domain and the scene's clips (RaySetup), its float frame (RayFrame), and the two helpers of
// the sampler-to-integrator contract (fold_kind, first_true).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "field.hpp"

#include <planecast/core/geometry.hpp>
#include <planecast/render/render.hpp>

namespace planecast::render::detail {

// ---- per-ray setup ------------------------------------------------------------------------

/// A ray clipped to the domain (the reconstruction's support) and to near plane and clips (the
/// sampled segment), in index space; t in LPS mm from the ray origin.
struct RaySetup {
    bool hit = false;
    double t_in = 0, t_out = 0;          ///< sampled segment
    double t_dom_in = 0, t_dom_out = 0;  ///< the whole line inside the domain
    int face_in = -1, face_out = -1;     ///< axis of the face at the domain entry/exit
    core::Vec3 o, d;                     ///< index-space origin, direction per mm
};

inline void clip_half_space(const core::Ray& r, core::Vec3 point, core::Vec3 normal, double& t0,
                            double& t1) noexcept {
    const double nd = core::dot(normal, r.direction);
    const double c = core::dot(normal, point - r.origin);
    if (nd == 0.0) {
        if (c > 0.0) t1 = -1.0, t0 = 1.0;  // origin outside, parallel: nothing kept
        return;
    }
    const double t = c / nd;
    if (nd > 0.0)
        t0 = std::max(t0, t);
    else
        t1 = std::min(t1, t);
}

inline RaySetup setup_ray(const Grid& g, const core::Affine& p2i, const core::Ray& r,
                          const Effects& fx) noexcept {
    RaySetup rs;
    rs.o = p2i.apply(r.origin);
    rs.d = p2i.apply_vector(r.direction);
    double t0 = -std::numeric_limits<double>::infinity(), t1 = -t0;
    bool moving = false;
    for (int a = 0; a < 3; ++a) {
        const double lo = g.lo[a], hi = g.hi[a], o = rs.o[a], d = rs.d[a];
        if (std::abs(d) < 1e-12) {  // parallel to this slab (also -0.0): inside or miss
            if (!(o >= lo && o <= hi)) return rs;
            continue;
        }
        moving = true;
        double ta = (lo - o) / d, tb = (hi - o) / d;
        if (ta > tb) std::swap(ta, tb);
        if (ta > t0) t0 = ta, rs.face_in = a;
        if (tb < t1) t1 = tb, rs.face_out = a;
    }
    if (!moving || !(t0 <= t1)) return rs;
    rs.t_dom_in = t0;
    rs.t_dom_out = t1;
    // Near plane (t >= 0) and the scene's clips narrow the sampled segment only
    double s0 = std::max(t0, 0.0), s1 = t1;
    if constexpr (kEffectsBuilt) {
        if (fx.clip_box) {
            for (int a = 0; a < 3; ++a) {
                core::Vec3 n{};
                n[a] = 1.0;
                clip_half_space(r, fx.clip_box->min, n, s0, s1);
                clip_half_space(r, fx.clip_box->max, -n, s0, s1);
            }
        }
        for (const ClipPlane& p : fx.clip_planes) clip_half_space(r, p.point, p.normal, s0, s1);
    }
    if (!(s0 <= s1)) return rs;
    rs.t_in = s0;
    rs.t_out = s1;
    rs.hit = true;
    return rs;
}

/// The float frame of the sampled segment: p(tau) = p0 + tau·d, tau in [0, tau_end].
struct RayFrame {
    float p0[3], d[3];
    float tau_end;
    float offset;  ///< first regular sample at tau = offset (jitter), in [0, step)
};
inline RayFrame make_frame(const Grid& g, const RaySetup& rs, float offset) noexcept {
    RayFrame f;
    const core::Vec3 p = rs.o + rs.t_in * rs.d;
    for (int a = 0; a < 3; ++a) {
        f.p0[a] = std::clamp(static_cast<float>(p[a]), g.lo[a], g.hi[a]);
        f.d[a] = static_cast<float>(rs.d[a]);
    }
    // A segment starting on a domain face starts exactly on it (no crossing is lost)
    if (rs.t_in == rs.t_dom_in && rs.face_in >= 0) {
        const int a = rs.face_in;
        f.p0[a] = rs.d[a] > 0 ? g.lo[a] : g.hi[a];
    }
    f.tau_end = static_cast<float>(rs.t_out - rs.t_in);
    f.offset = offset;
    return f;
}

/// A consumer that only folds the values into a running max (kFold 0) or min (1) and counts
/// them, ignoring tau and dt (ScalarComp MIP/MinIP), exposes `m`, `count` and kFold: the knot
/// cursors then hand it whole runs of knots (PlaneLine::fold), else one value per call.
template <class C>
constexpr int fold_kind() noexcept {
    if constexpr (requires { C::kFold; })
        return C::kFold;
    else
        return -1;
}

/// The smallest i in [lo, hi) with pred(i) (pred monotone: false ... false true ... true), else
/// hi; galloping from lo, as the answer is usually near it.
template <class P>
inline int first_true(int lo, int hi, P&& pred) noexcept {
    int step = 1, a = lo;  // pred is false below a
    int b = lo;
    while (b < hi && !pred(b)) {
        a = b + 1;
        b = std::min(hi, b + step);
        step *= 2;
    }
    // pred(b) or b == hi; pred false on [lo, a)
    while (a < b) {
        const int mid = a + (b - a) / 2;
        if (pred(mid))
            b = mid;
        else
            a = mid + 1;
    }
    return b;
}

}  // namespace planecast::render::detail
