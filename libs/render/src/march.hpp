// SPDX-License-Identifier: Apache-2.0 — libs/render/src/march.hpp: the ray loop. Fields, the
// trilinear, plane and crossings cursors, per-ray clipping and the compositors, all inline
// templates so that each image gets one fully specialised loop (STYLE §3.6).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#include "simd.hpp"

#include <planecast/core/geometry.hpp>
#include <planecast/render/camera.hpp>
#include <planecast/render/render.hpp>

namespace planecast::render::detail {

/// False only in the benchmark's "effects do not exist" build (PLANECAST_RENDER_NO_EFFECTS):
/// there the ray loop has no code for clipping, jitter, empty-space skipping, shading,
/// gradient opacity or early termination at all, the baseline that shows an undeclared effect
/// costs nothing in the normal build (docs/render.md).
#ifdef PLANECAST_RENDER_NO_EFFECTS
inline constexpr bool kEffectsBuilt = false;
#else
inline constexpr bool kEffectsBuilt = true;
#endif

// ---- values -------------------------------------------------------------------------------

/// Opacity-weighted RGBA of the pre-classified field (raw 0..255 units until the compositor).
struct Vec4 {
    float r, g, b, a;
};
inline Vec4 operator+(Vec4 x, Vec4 y) noexcept {
    return {x.r + y.r, x.g + y.g, x.b + y.b, x.a + y.a};
}
inline Vec4 operator-(Vec4 x, Vec4 y) noexcept {
    return {x.r - y.r, x.g - y.g, x.b - y.b, x.a - y.a};
}
inline Vec4 operator*(float w, Vec4 x) noexcept { return {w * x.r, w * x.g, w * x.b, w * x.a}; }
inline float lerp(float a, float b, float w) noexcept { return a + w * (b - a); }
inline Vec4 lerp(Vec4 a, Vec4 b, float w) noexcept { return a + w * (b - a); }

/// Index-space layout: x fastest. `off` is the neighbour offset along an axis (0 when the
/// extent is 1, so every tap reads a valid voxel); `cmax` the largest cell index.
struct Grid {
    int ext[3];
    std::int64_t stride[3];
    std::int64_t off[3];
    int cmax[3];
    float lo[3], hi[3];  ///< domain [0, E-1], or [-0.5, 0.5] for an extent of 1
    /// The AVX2 int16 kernels may be used: CPU support, x extent >= 2 (the x neighbour is the
    /// next voxel of the row), fewer than 2^31 voxels (int32 indices), not disabled.
    bool simd = false;
    /// Plane sampler: knots on every N-th plane of the family (j = 0, N, 2N, ...), set per render.
    int plane_stride = 1;
};

template <class F>
inline constexpr bool kIsInt16Field = false;

template <class T>
struct ScalarField {
    using Value = float;
    const T* p;
    float load(std::int64_t i) const noexcept { return static_cast<float>(p[i]); }
    void prefetch(std::int64_t i) const noexcept { __builtin_prefetch(p + i); }
};
template <>
inline constexpr bool kIsInt16Field<ScalarField<std::int16_t>> = true;

struct RgbaField {
    using Value = Vec4;
    const std::array<std::uint8_t, 4>* p;
    Vec4 load(std::int64_t i) const noexcept {
        const auto& q = p[i];
        return {static_cast<float>(q[0]), static_cast<float>(q[1]), static_cast<float>(q[2]),
                static_cast<float>(q[3])};
    }
    void prefetch(std::int64_t i) const noexcept { __builtin_prefetch(p + i); }
};

inline int cell_of(float x, int cmax) noexcept {
    return std::clamp(static_cast<int>(x), 0, cmax);  // x >= -0.5 here: truncation = floor
}

/// 8-tap trilinear interpolation at a continuous index (clamped to the grid's cells).
template <class F>
inline typename F::Value trilinear(const F& f, const Grid& g, float x, float y, float z) noexcept {
    const int i = cell_of(x, g.cmax[0]), j = cell_of(y, g.cmax[1]), k = cell_of(z, g.cmax[2]);
    const float fx = x - static_cast<float>(i), fy = y - static_cast<float>(j),
                fz = z - static_cast<float>(k);
    const std::int64_t b = i + j * g.stride[1] + k * g.stride[2];
    const std::int64_t ox = g.off[0], oy = g.off[1], oz = g.off[2];
    const auto c00 = lerp(f.load(b), f.load(b + ox), fx);
    const auto c10 = lerp(f.load(b + oy), f.load(b + oy + ox), fx);
    const auto c01 = lerp(f.load(b + oz), f.load(b + oz + ox), fx);
    const auto c11 = lerp(f.load(b + oz + oy), f.load(b + oz + oy + ox), fx);
    return lerp(lerp(c00, c10, fy), lerp(c01, c11, fy), fz);
}

/// One plane family: `a` the normal axis, (u, v) the in-plane axes in cyclic order.
struct PlaneAxes {
    int a, u, v;
    std::int64_t st_a, st_u, st_v, off_u, off_v;
    int cmax_u, cmax_v;
};
inline PlaneAxes plane_axes(const Grid& g, int a) noexcept {
    const int u = (a + 1) % 3, v = (a + 2) % 3;
    return {a,           u,        v,        g.stride[a], g.stride[u],
            g.stride[v], g.off[u], g.off[v], g.cmax[u],   g.cmax[v]};
}

/// The paper's formula extrapolates (fu + fv can reach 2): HU may do so, but opacity-weighted
/// RGBA is clamped to a valid premultiplied colour (0 <= alpha <= 255, 0 <= rgb <= alpha).
inline float valid(float v) noexcept { return v; }
inline Vec4 valid(Vec4 v) noexcept {
    const float a = std::clamp(v.a, 0.0f, 255.0f);
    return {std::clamp(v.r, 0.0f, a), std::clamp(v.g, 0.0f, a), std::clamp(v.b, 0.0f, a), a};
}

/// Value at in-plane position (u, v) on plane `j` of the family: bilinear (4 taps) or the
/// paper's eq. 10, I0 + (I1 - I0)·fu + (I3 - I0)·fv (3 taps, exact on linear fields only).
template <bool kPaper, class F>
inline typename F::Value in_plane(const F& f, const PlaneAxes& pa, int j, float u,
                                  float v) noexcept {
    const int iu = cell_of(u, pa.cmax_u), iv = cell_of(v, pa.cmax_v);
    const float fu = u - static_cast<float>(iu), fv = v - static_cast<float>(iv);
    const std::int64_t b = j * pa.st_a + iu * pa.st_u + iv * pa.st_v;
    const auto i0 = f.load(b);
    const auto i1 = f.load(b + pa.off_u);
    const auto i3 = f.load(b + pa.off_v);
    if constexpr (kPaper) {
        return valid(i0 + fu * (i1 - i0) + fv * (i3 - i0));
    } else {
        const auto i2 = f.load(b + pa.off_u + pa.off_v);
        return lerp(lerp(i0, i1, fu), lerp(i3, i2, fu), fv);
    }
}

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

// ---- cursors ------------------------------------------------------------------------------
// A cursor reconstructs the samples of one ray. run(ta, tb, c) emits every sample whose tau is
// in [ta, tb] and not yet emitted, in order, calling c(tau, dt, value); it returns false when
// the consumer asked to stop. margin() is how far (mm) a sample's value reaches along the ray.

/// Samples at tau = offset + s·step, computed from s (never accumulated).
class RegularSteps {
public:
    RegularSteps(float step, float offset, float tau_end) noexcept
        : m_step(step), m_inv(1.0f / step), m_off(offset), m_end(tau_end) {}
    int first(float ta) const noexcept {
        const float s = std::ceil((ta - m_off) * m_inv);
        return std::max(m_next, s > 0.0f ? static_cast<int>(s) : 0);
    }
    float tau(int s) const noexcept { return m_off + static_cast<float>(s) * m_step; }
    float end(float tb) const noexcept { return std::min(tb, m_end); }
    float step() const noexcept { return m_step; }
    int m_next = 0;

private:
    float m_step, m_inv, m_off, m_end;
};

template <class F>
class TrilinearCursor {
public:
    using Value = typename F::Value;
    static constexpr bool kVariableStep = false;
    TrilinearCursor(const F& f, const Grid& g, const RaySetup&, const RayFrame& fr, float step,
                    PlaneFamily)
        : m_f(f), m_g(g), m_fr(fr), m_steps(step, fr.offset, fr.tau_end) {}
    float margin() const noexcept { return 0.0f; }

    template <class C>
    bool run(float ta, float tb, C& consume) noexcept {
        const float end = m_steps.end(tb);
        int s = m_steps.first(ta);
        bool go = true;
#if PLANECAST_RENDER_X86
        if constexpr (kIsInt16Field<F>) {
            if (m_g.simd && m_steps.tau(s + 7) <= end && !run_simd(s, end, consume)) return false;
        }
#endif
        for (float tau = m_steps.tau(s); tau <= end; tau = m_steps.tau(++s)) {
            const float x = m_fr.p0[0] + tau * m_fr.d[0];
            const float y = m_fr.p0[1] + tau * m_fr.d[1];
            const float z = m_fr.p0[2] + tau * m_fr.d[2];
            if (!consume(tau, m_steps.step(), trilinear(m_f, m_g, x, y, z))) {
                go = false;
                ++s;
                break;
            }
        }
        m_steps.m_next = s;
        return go;
    }

#if PLANECAST_RENDER_X86
    /// Ray packets (MIP/MinIP, brute force): this ray as lane l of q; returns how many samples
    /// run(0, tau_end) would emit (samples 0 .. count − 1, tau(s) <= the segment's end).
    int packet_lane(simd::TriPacket& q, int l) const noexcept {
        const simd::TriParams p = tri_params();
        q.p0x[l] = p.p0[0], q.p0y[l] = p.p0[1], q.p0z[l] = p.p0[2];
        q.dx[l] = p.d[0], q.dy[l] = p.d[1], q.dz[l] = p.d[2];
        q.off[l] = p.off, q.step = p.step, q.geo = p;
        const float end = m_steps.end(m_fr.tau_end);
        const int s0 = m_steps.first(0.0f);
        if (!(m_steps.tau(s0) <= end)) return s0;
        const float est = (end - m_steps.tau(0)) / m_steps.step();
        int n = std::max(s0, est < 1e9f ? static_cast<int>(est) : 1000000000);
        while (n > s0 && !(m_steps.tau(n) <= end)) --n;
        while (m_steps.tau(n + 1) <= end) ++n;
        return n + 1;
    }
#endif

private:
#if PLANECAST_RENDER_X86
    /// Blocks of 8 samples (AVX2, the consumer inlined) while 8 fit before `end`; advances s.
    template <class C>
    PLANECAST_AVX2 bool run_simd(int& s, float end, C& consume) noexcept {
        const simd::TriParams q = tri_params();
        alignas(32) float buf[8];
        while (m_steps.tau(s + 7) <= end) {
            simd::trilinear8_i16(m_f.p, q, s, buf);
            for (int i = 0; i < 8; ++i) {
                if (!consume(m_steps.tau(s + i), m_steps.step(), buf[i])) {
                    m_steps.m_next = s + i + 1;
                    return false;
                }
            }
            s += 8;
        }
        return true;
    }
#endif
    simd::TriParams tri_params() const noexcept {
        simd::TriParams q;
        for (int a = 0; a < 3; ++a)
            q.p0[a] = m_fr.p0[a], q.d[a] = m_fr.d[a], q.cmax[a] = m_g.cmax[a];
        q.off = m_steps.tau(0);
        q.step = m_steps.step();
        q.st1 = static_cast<int>(m_g.stride[1]), q.st2 = static_cast<int>(m_g.stride[2]);
        q.oy = static_cast<int>(m_g.off[1]), q.oz = static_cast<int>(m_g.off[2]);
        return q;
    }

    F m_f;
    const Grid& m_g;
    RayFrame m_fr;
    RegularSteps m_steps;
};

/// Chooses the plane family for a ray (SPEC §6): `most` = largest |d_index|, `fewest` =
/// smallest non-zero, x/y/z fixed with fallback to `most` when the ray is parallel to it.
inline int choose_family(const Grid& g, const float d[3], PlaneFamily policy) noexcept {
    const float dmax = std::max({std::abs(d[0]), std::abs(d[1]), std::abs(d[2])});
    auto usable = [&](int a) { return g.ext[a] >= 2 && std::abs(d[a]) > 1e-6f * dmax; };
    int most = -1;
    for (int a = 0; a < 3; ++a)
        if (usable(a) && (most < 0 || std::abs(d[a]) > std::abs(d[most]))) most = a;
    if (most < 0) {  // every moving axis has extent 1: the field is constant along the ray
        most = 0;
        for (int a = 1; a < 3; ++a)
            if (std::abs(d[a]) > std::abs(d[most])) most = a;
        return most;
    }
    switch (policy) {
        case PlaneFamily::Most:
            return most;
        case PlaneFamily::Fewest: {
            int few = most;
            for (int a = 0; a < 3; ++a)
                if (usable(a) && std::abs(d[a]) < std::abs(d[few])) few = a;
            return few;
        }
        case PlaneFamily::X:
            return usable(0) ? 0 : most;
        case PlaneFamily::Y:
            return usable(1) ? 1 : most;
        case PlaneFamily::Z:
            return usable(2) ? 2 : most;
    }
    return most;
}

// ---- the plane sampler: one crossing source, one ring, three readers ----------------------
// PlaneLine is the crossing source of one ray (its knots and their values), KnotRing the only
// cache of those values (8 computed at a time, prefetched ahead); the three step modes read
// them: PlaneCursor blends two knots per regular step, CrossingCursor emits each knot standing
// for its spacing (midpoint rule), KnotCursor each knot standing for half its two intervals
// (trapezoid rule; MIP/MinIP fold whole runs of knots, PlaneLine::fold).

/// The crossing source of one ray (SPEC §6): its plane family, stride N and knots. Knot k lies
/// on plane N·k, at t_k computed from k directly (knot coordinates: the a-coordinate over N);
/// the two domain-face knots are interpolated in their face's own plane. Knot values come one
/// at a time (`knot`), 8 at a time from the crossing kernel (`knots8`: AVX2 on int16, else the
/// scalar `in_plane` with the same float operations), prefetched (`prefetch8`) or folded whole
/// (`fold`). `at` is the reconstruction anywhere on the line: the blend of the two knots around
/// the point (the interval of the last point kept), for the few points off the ring's path.
template <class F, bool kPaper>
class PlaneLine {
public:
    using Value = typename F::Value;
    PlaneLine(const F& f, const Grid& g, const RaySetup& rs, const RayFrame& fr,
              PlaneFamily policy) noexcept
        : m_f(f), m_fr(fr) {
        const int a = choose_family(g, fr.d, policy);
        m_pa = plane_axes(g, a);
        m_simd = g.simd;
        m_n = std::max(g.plane_stride, 1);
        m_invn = 1.0f / static_cast<float>(m_n);
        m_inv_da = 1.0f / fr.d[a];
        m_da = fr.d[a] * m_invn;
        // Domain ends of the full line, interpolated in their own face's plane
        const Value v_in = face_value(g, rs, rs.t_dom_in, rs.face_in, true);
        const Value v_out = face_value(g, rs, rs.t_dom_out, rs.face_out, false);
        const float a_in = axis_at(rs, rs.t_dom_in, g, a) * m_invn;
        const float a_out = axis_at(rs, rs.t_dom_out, g, a) * m_invn;
        if (a_in <= a_out)
            m_alo = a_in, m_ahi = a_out, m_vlo = v_in, m_vhi = v_out;
        else
            m_alo = a_out, m_ahi = a_in, m_vlo = v_out, m_vhi = v_in;
        m_dir = m_da > 0 ? 1 : -1;
        m_jlo = static_cast<int>(std::floor(m_alo)) + 1;  // integers strictly inside
        m_jhi = static_cast<int>(std::ceil(m_ahi)) - 1;
    }
    int axis() const noexcept { return m_pa.a; }
    /// Knot coordinate per mm along the ray, and at tau = 0; +1 or −1 as it grows or falls.
    float da() const noexcept { return m_da; }
    float a0() const noexcept { return m_fr.p0[m_pa.a] * m_invn; }
    int dir() const noexcept { return m_dir; }
    /// The knots strictly inside the domain segment, jlo .. jhi, within [alo, ahi].
    int jlo() const noexcept { return m_jlo; }
    int jhi() const noexcept { return m_jhi; }
    float alo() const noexcept { return m_alo; }
    float ahi() const noexcept { return m_ahi; }
    /// Plane index of knot k, its tau, and the knot spacing along the ray (mm).
    int plane_of(int k) const noexcept { return k * m_n; }
    float tau_of(int k) const noexcept {
        return (static_cast<float>(plane_of(k)) - m_fr.p0[m_pa.a]) * m_inv_da;
    }
    float spacing() const noexcept { return std::abs(m_inv_da) * static_cast<float>(m_n); }
    bool simd() const noexcept { return m_simd; }

    /// Reconstructed value at knot coordinate xa (on the ray).
    Value at(float xa) noexcept {
        if (!(xa >= m_cur_lo && xa <= m_cur_hi)) locate(xa);
        return lerp(m_il, m_ir, (xa - m_cur_lo) * m_cur_inv);
    }
    /// Value of knot k: in-plane interpolation on plane N·k.
    Value knot(int k) const noexcept {
        const int j = plane_of(k);
        const float tau = (static_cast<float>(j) - m_fr.p0[m_pa.a]) * m_inv_da;
        return in_plane<kPaper>(m_f, m_pa, j, m_fr.p0[m_pa.u] + tau * m_fr.d[m_pa.u],
                                m_fr.p0[m_pa.v] + tau * m_fr.d[m_pa.v]);
    }
    /// The crossing kernel: the values of knots k0, k0 + dk, ... (cnt <= 8, dk = ±1) into out.
    /// Eight knots on interior planes of an int16 volume are one AVX2 call (two 32-bit pair
    /// loads when x is an in-plane axis).
    void knots8(int k0, int dk, int cnt, Value* out) const noexcept {
#if PLANECAST_RENDER_X86
        if constexpr (kIsInt16Field<F>) {
            const int k7 = k0 + 7 * dk;
            if (m_simd && cnt == 8 && std::min(k0, k7) >= m_jlo && std::max(k0, k7) <= m_jhi) {
                simd::plane8_i16<kPaper>(m_f.p, plane_params(), plane_of(k0), dk * m_n, out);
                return;
            }
        }
#endif
        for (int i = 0; i < cnt; ++i) out[i] = knot(k0 + i * dk);
    }
    /// Starts loading the voxels of knots k0, k0 + dk, ... (cnt <= 8): knots are independent of
    /// each other, so their memory latency need not be paid one at a time.
    void prefetch8(int k0, int dk, int cnt) const noexcept {
        if (cnt <= 0) return;
#if PLANECAST_RENDER_X86
        if constexpr (kIsInt16Field<F>) {
            if (m_simd) {
                simd::plane_prefetch8_i16(m_f.p, plane_params(), plane_of(k0), dk * m_n);
                return;
            }
        }
#endif
        for (int i = 0; i < cnt; ++i) prefetch(k0 + i * dk);
    }
    /// MIP (kKind 0) or MinIP (1) of the knots k0, k0 + dk, ... (cnt of them) folded into m, as
    /// `m = v > m ? v : m` (MinIP: <) would fold them one by one: the crossing kernel with
    /// neither a store nor a consumer per knot, the batch kFoldAhead batches on prefetched.
    template <int kKind>
    float fold(int k0, int dk, int cnt, float m) const noexcept {
#if PLANECAST_RENDER_X86
        if constexpr (kIsInt16Field<F>) {
            if (m_simd && cnt >= 8) return fold_simd<kKind>(k0, dk, cnt, m);
        }
#endif
        for (int i = 0; i < cnt; ++i) {
            if (i % 8 == 0) prefetch8(k0 + (i + kFoldAhead * 8) * dk, dk, 8);
            const float v = knot(k0 + i * dk);
            m = kKind == 0 ? (v > m ? v : m) : (v < m ? v : m);
        }
        return m;
    }
#if PLANECAST_RENDER_X86
    /// This ray as lane l of a packet of its family (the family's shared fields too).
    void lane(simd::PacketParams& q, int l) const noexcept {
        const simd::PlaneParams p = plane_params();
        q.p0a[l] = p.p0a, q.inv_da[l] = p.inv_da, q.p0u[l] = p.p0u, q.du[l] = p.du;
        q.p0v[l] = p.p0v, q.dv[l] = p.dv;
        q.n = m_n, q.st_a = p.st_a, q.st_u = p.st_u, q.st_v = p.st_v, q.off_u = p.off_u;
        q.off_v = p.off_v, q.cmax_u = p.cmax_u, q.cmax_v = p.cmax_v, q.x_role = p.x_role;
    }
#endif

private:
    static constexpr int kFoldAhead = 2;
    void prefetch(int k) const noexcept {
        if (k < m_jlo || k > m_jhi) return;
        const int j = plane_of(k);
        const float tau = (static_cast<float>(j) - m_fr.p0[m_pa.a]) * m_inv_da;
        const int iu = cell_of(m_fr.p0[m_pa.u] + tau * m_fr.d[m_pa.u], m_pa.cmax_u);
        const int iv = cell_of(m_fr.p0[m_pa.v] + tau * m_fr.d[m_pa.v], m_pa.cmax_v);
        const std::int64_t b = j * m_pa.st_a + iu * m_pa.st_u + iv * m_pa.st_v;
        m_f.prefetch(b);
        m_f.prefetch(b + m_pa.off_u + m_pa.off_v);
    }
#if PLANECAST_RENDER_X86
    template <int kKind>
    PLANECAST_AVX2 float fold_simd(int k0, int dk, int cnt, float m) const noexcept {
        const simd::PlaneParams q = plane_params();
        __m256 acc = _mm256_set1_ps(m);
        const int dj = dk * m_n;
        int i = 0;
        for (; i + 8 <= cnt; i += 8) {
            const int k = k0 + i * dk, k7 = k + 7 * dk;
            simd::plane_prefetch8_i16(m_f.p, q, plane_of(k + kFoldAhead * 8 * dk), dj);
            if (std::min(k, k7) >= m_jlo && std::max(k, k7) <= m_jhi) {
                acc = simd::fold8<kKind>(simd::plane8v_i16<kPaper>(m_f.p, q, plane_of(k), dj), acc);
            } else {
                for (int l = 0; l < 8; ++l) {
                    const float v = knot(k + l * dk);
                    m = kKind == 0 ? (v > m ? v : m) : (v < m ? v : m);
                }
            }
        }
        for (; i < cnt; ++i) {
            const float v = knot(k0 + i * dk);
            m = kKind == 0 ? (v > m ? v : m) : (v < m ? v : m);
        }
        return simd::fold_lanes<kKind>(acc, m);
    }
#endif
    simd::PlaneParams plane_params() const noexcept {
        simd::PlaneParams q;
        q.p0a = m_fr.p0[m_pa.a], q.inv_da = m_inv_da;
        q.p0u = m_fr.p0[m_pa.u], q.du = m_fr.d[m_pa.u];
        q.p0v = m_fr.p0[m_pa.v], q.dv = m_fr.d[m_pa.v];
        q.st_a = static_cast<int>(m_pa.st_a), q.st_u = static_cast<int>(m_pa.st_u);
        q.st_v = static_cast<int>(m_pa.st_v);
        q.off_u = static_cast<int>(m_pa.off_u), q.off_v = static_cast<int>(m_pa.off_v);
        q.cmax_u = m_pa.cmax_u, q.cmax_v = m_pa.cmax_v;
        q.x_role = m_pa.a == 0 ? 0 : (m_pa.u == 0 ? 1 : 2);
        return q;
    }
    static float axis_at(const RaySetup& rs, double t, const Grid& g, int a) noexcept {
        return std::clamp(static_cast<float>(rs.o[a] + t * rs.d[a]), g.lo[a], g.hi[a]);
    }
    Value face_value(const Grid& g, const RaySetup& rs, double t, int face, bool entry) noexcept {
        const PlaneAxes fa = plane_axes(g, face);
        const bool low = (rs.d[face] > 0) == entry;
        const int j = low ? 0 : g.ext[face] - 1;
        const core::Vec3 p = rs.o + t * rs.d;
        const float u = std::clamp(static_cast<float>(p[fa.u]), g.lo[fa.u], g.hi[fa.u]);
        const float v = std::clamp(static_cast<float>(p[fa.v]), g.lo[fa.v], g.hi[fa.v]);
        return in_plane<kPaper>(m_f, fa, j, u, v);
    }
    /// The interval around xa: two interior knots, or a face knot and the nearest plane's.
    void locate(float xa) noexcept {
        const float xc = std::clamp(xa, m_alo, m_ahi);
        const int k = static_cast<int>(xc);  // xc >= -0.5: truncation is floor where it matters
        if (k >= m_jlo && k < m_jhi) {       // between two crossings (the common case)
            m_cur_lo = static_cast<float>(k), m_cur_hi = static_cast<float>(k + 1);
            m_il = knot(k), m_ir = knot(k + 1), m_cur_inv = 1.0f;
        } else if (m_jlo > m_jhi) {  // no plane strictly inside the domain segment
            set(m_alo, m_ahi, m_vlo, m_vhi);
        } else if (xc <= static_cast<float>(m_jlo)) {
            set(m_alo, static_cast<float>(m_jlo), m_vlo, knot(m_jlo));
        } else {
            set(static_cast<float>(m_jhi), m_ahi, knot(m_jhi), m_vhi);
        }
    }
    void set(float lo, float hi, Value il, Value ir) noexcept {
        m_cur_lo = lo, m_cur_hi = hi, m_il = il, m_ir = ir;
        m_cur_inv = hi > lo ? 1.0f / (hi - lo) : 0.0f;
    }

    F m_f;
    RayFrame m_fr;
    PlaneAxes m_pa{};
    float m_da = 1, m_inv_da = 1;  ///< knot coordinate per mm; mm per plane
    int m_n = 1;                   ///< plane stride
    float m_invn = 1;
    float m_alo = 0, m_ahi = 0;
    Value m_vlo{}, m_vhi{};
    int m_jlo = 0, m_jhi = -1, m_dir = 1;
    bool m_simd = false;
    float m_cur_lo = 1.0f, m_cur_hi = 0.0f, m_cur_inv = 0;  ///< empty: the first at() locates
    Value m_il{}, m_ir{};
};

/// The knots of one ray in its direction, knot first + dir·n for n in [0, count), each computed
/// once by the crossing kernel, 8 at a time, into a 32-entry ring kept one batch ahead of its
/// reader; the batch after that is prefetched, so that its memory latency overlaps this
/// batch's work (1 to 3 batches measured the same on the head MIP, 2026-12-12). A reader that
/// jumps (a stretch skipped) restarts the ring there.
template <class Line>
class KnotRing {
public:
    using Value = typename Line::Value;
    static constexpr int kBatch = 8, kSize = 32, kMask = kSize - 1;
    KnotRing(int first, int dir, int count) noexcept : m_first(first), m_dir(dir), m_count(count) {}
    /// Makes knots n and n + 1 readable, and those up to a batch beyond (or to the last).
    [[gnu::always_inline]] void need(const Line& line, int n) noexcept {
        if (n < m_lo || n >= m_refill_at) [[unlikely]]
            fill(line, n);
    }
    Value operator[](int n) const noexcept { return m_v[n & kMask]; }
    /// Knots n .. n + 7 side by side (the first 8 entries are mirrored past the end).
    const Value* window(int n) const noexcept { return m_v + (n & kMask); }
    int hi() const noexcept { return m_hi; }  ///< knots [n, hi) are readable after need(n)
    /// Copies knots n .. n + min(8, max) − 1 to out, returns how many. A consumer that reads
    /// them from its own local array keeps its running state in registers.
    [[gnu::always_inline]] int batch(const Line& line, int n, int max, Value* out) noexcept {
        need(line, n);
        const int cnt = std::min(kBatch, max);
        for (int i = 0; i < cnt; ++i) out[i] = m_v[(n + i) & kMask];
        return cnt;
    }

private:
    [[gnu::noinline]] void fill(const Line& line, int n) noexcept {
        if (!(n >= m_lo && n < m_hi)) m_lo = m_hi = n;  // a jump: restart at n
        while (m_hi < m_count && m_hi <= n + 1 + kBatch) {
            const int cnt = std::min(kBatch, m_count - m_hi);
            alignas(32) Value buf[kBatch];
            line.knots8(m_first + m_dir * m_hi, m_dir, cnt, buf);
            for (int i = 0; i < cnt; ++i) {
                const int p = (m_hi + i) & kMask;
                m_v[p] = buf[i];
                if (p < kBatch) m_v[p + kSize] = buf[i];
            }
            m_hi += cnt;
        }
        m_lo = std::max(m_lo, m_hi - kSize);
        m_refill_at = m_hi < m_count ? m_hi - kBatch - 1 : std::numeric_limits<int>::max();
        line.prefetch8(m_first + m_dir * m_hi, m_dir, std::min(kBatch, m_count - m_hi));
    }
    int m_first, m_dir, m_count;
    int m_lo = 0, m_hi = 0, m_refill_at = std::numeric_limits<int>::min();
    alignas(32) Value m_v[kSize + kBatch];
};

/// Plane sampler at the regular step: every sample is the blend of its two knots, read from
/// the ring of the line's interior knots (8 samples per AVX2 call where they fit); the
/// intervals at the domain ends (face knot to the first or last plane) go through `at`.
template <class F, bool kPaper>
class PlaneCursor {
public:
    using Value = typename F::Value;
    static constexpr bool kVariableStep = false;
    PlaneCursor(const F& f, const Grid& g, const RaySetup& rs, const RayFrame& fr, float step,
                PlaneFamily policy)
        : m_line(f, g, rs, fr, policy),
          m_ring(m_line.dir() > 0 ? m_line.jlo() : m_line.jhi(), m_line.dir(),
                 std::max(0, m_line.jhi() - m_line.jlo() + 1)),
          m_pa0(m_line.a0()),
          m_da(m_line.da()),
          m_steps(step, fr.offset, fr.tau_end) {}
    float margin() const noexcept { return m_line.spacing(); }

    template <class C>
    bool run(float ta, float tb, C& consume) noexcept {
        const float end = m_steps.end(tb);
        const int s = m_steps.first(ta);
#if PLANECAST_RENDER_X86
        if constexpr (std::is_same_v<Value, float>) {
            if (m_line.simd()) return run_simd(s, end, consume);
        }
#endif
        return steps<false>(s, end, consume);
    }

private:
    /// The hot loop: samples s, s + 1, ... up to `end`, 8 per call of samples8 (kSimd) where
    /// they fit between two interior planes, else one at a time.
    template <bool kSimd, class C>
    [[gnu::always_inline]] bool steps(int s, float end, C& consume) noexcept {
        for (float tau = m_steps.tau(s); tau <= end; tau = m_steps.tau(s)) {
            if constexpr (kSimd) {
                alignas(32) float buf[8];
                if (m_steps.tau(s + 7) <= end && samples8(s, buf)) {
                    for (int i = 0; i < 8; ++i) {
                        if (!consume(m_steps.tau(s + i), m_steps.step(), buf[i])) {
                            m_steps.m_next = s + i + 1;
                            return false;
                        }
                    }
                    s += 8;
                    continue;
                }
            }
            if (!consume(tau, m_steps.step(), sample(m_pa0 + tau * m_da))) {
                m_steps.m_next = s + 1;
                return false;
            }
            ++s;
        }
        m_steps.m_next = s;
        return true;
    }
#if PLANECAST_RENDER_X86
    /// MIP/MinIP (a consumer that only folds, fold_kind) fold the blocks into a vector.
    template <class C>
    PLANECAST_AVX2 bool run_simd(int s, float end, C& consume) noexcept {
        constexpr int kFold = fold_kind<C>();
        if constexpr (kFold < 0) {
            return steps<true>(s, end, consume);
        } else {
            __m256 acc = _mm256_set1_ps(consume.m), v;
            for (float tau = m_steps.tau(s); tau <= end; tau = m_steps.tau(s)) {
                if (m_steps.tau(s + 7) <= end && samples8(s, v)) {
                    acc = simd::fold8<kFold>(v, acc);
                    consume.count += 8, s += 8;
                } else {
                    consume(tau, m_steps.step(), sample(m_pa0 + tau * m_da)), ++s;
                }
            }
            consume.m = simd::fold_lanes<kFold>(acc, consume.m);
            m_steps.m_next = s;
            return true;
        }
    }
#endif
    /// Ring position of the nearer of knots k and k + 1 (the other is the next position).
    int near(int k) const noexcept {
        return m_line.dir() > 0 ? k - m_line.jlo() : m_line.jhi() - (k + 1);
    }
    /// The reconstruction at knot coordinate xa, for samples that advance along the ray.
    [[gnu::always_inline]] Value sample(float xa) noexcept {
        const float xc = std::clamp(xa, m_line.alo(), m_line.ahi());
        const int k = static_cast<int>(xc);  // xc >= -0.5: truncation is floor where it matters
        if (k >= m_line.jlo() && k < m_line.jhi()) [[likely]] {
            const int n = near(k), fwd = m_line.dir() > 0;
            m_ring.need(m_line, n);
            return lerp(m_ring[n + 1 - fwd], m_ring[n + fwd], xa - static_cast<float>(k));
        }
        return m_line.at(xa);
    }
#if PLANECAST_RENDER_X86
    /// Samples s .. s + 7 in one AVX2 call (simd::plane_samples8), when all of them lie between
    /// interior planes and their knots are 8 consecutive ring entries; else false (the caller
    /// goes one by one).
    PLANECAST_AVX2 bool samples8(int s,
                                 __m256& out) noexcept requires std::is_same_v<Value, float> {
        auto k_of = [&](int si) {
            const float xa = m_pa0 + m_steps.tau(si) * m_da;
            return static_cast<int>(std::clamp(xa, m_line.alo(), m_line.ahi()));
        };
        const int k0 = k_of(s), k7 = k_of(s + 7), lo = m_line.jlo(), hi = m_line.jhi();
        if (!(k0 >= lo && k0 < hi && k7 >= lo && k7 < hi)) return false;
        const int n0 = near(k0);
        m_ring.need(m_line, n0);
        const int n7 = near(k7) + 1;
        if (n7 >= m_ring.hi() || n7 - n0 >= 8) return false;
        const int base = (m_line.dir() > 0 ? -m_line.jlo() : m_line.jhi()) - n0;
        const simd::RingParams q{m_steps.tau(0), m_steps.step(), m_pa0,        m_da,
                                 m_line.alo(),   m_line.ahi(),   m_line.dir(), base};
        out = simd::plane_samples8(_mm256_loadu_ps(m_ring.window(n0)), q, s);
        return true;
    }
    PLANECAST_AVX2 bool samples8(int s, float* out) noexcept requires std::is_same_v<Value, float> {
        __m256 v;
        if (!samples8(s, v)) return false;
        _mm256_store_ps(out, v);
        return true;
    }
#endif

    PlaneLine<F, kPaper> m_line;
    KnotRing<PlaneLine<F, kPaper>> m_ring;
    float m_pa0, m_da;
    RegularSteps m_steps;
};

/// What the `crossings` and `knots` cursors share: the line, the knots of the sampled segment
/// in the ray's direction (knot first() + dir()·n, n = 0 .. count − 1: those within 1e-4 of the
/// segment for crossings, those strictly inside it for knots) and their ring.
template <class F, bool kPaper>
class KnotSpan {
public:
    using Value = typename F::Value;
    static constexpr bool kVariableStep = true;
    float margin() const noexcept { return m_line.spacing(); }
    int first() const noexcept { return m_first; }
    int dir() const noexcept { return m_dir; }
    const PlaneLine<F, kPaper>& line() const noexcept { return m_line; }

protected:
    KnotSpan(const F& f, const Grid& g, const RaySetup& rs, const RayFrame& fr, PlaneFamily policy,
             bool inside)
        : m_line(f, g, rs, fr, policy), m_end(fr.tau_end), m_p0a(m_line.a0()) {
        const float x0 = m_p0a, x1 = m_p0a + fr.tau_end * m_line.da();
        const float lo = std::min(x0, x1), hi = std::max(x0, x1);
        int jlo =
            inside ? static_cast<int>(std::floor(lo)) + 1 : static_cast<int>(std::ceil(lo - 1e-4f));
        int jhi =
            inside ? static_cast<int>(std::ceil(hi)) - 1 : static_cast<int>(std::floor(hi + 1e-4f));
        jlo = std::max(jlo, 0);
        jhi = std::min(jhi, (g.ext[m_line.axis()] - 1) / std::max(g.plane_stride, 1));
        m_count = std::max(0, jhi - jlo + 1);
        m_dir = m_line.dir();
        m_first = m_dir > 0 ? jlo : jhi;
        m_ring = KnotRing<PlaneLine<F, kPaper>>(m_first, m_dir, m_count);
    }
    /// Knots n in [a, b) folded into a running max/min consumer (fold_kind<C>() >= 0).
    template <class C>
    void fold(C& consume, int a, int b) noexcept {
        if (b <= a) return;
        consume.m =
            m_line.template fold<fold_kind<C>()>(m_first + m_dir * a, m_dir, b - a, consume.m);
        consume.count += b - a;
    }
    PlaneLine<F, kPaper> m_line;
    float m_end, m_p0a;
    int m_count = 0, m_dir = 1, m_first = 0, m_next = 0;
    KnotRing<PlaneLine<F, kPaper>> m_ring{0, 1, 0};
};

/// `crossings` step mode: one sample exactly at each plane crossing (4 taps, or 3 for the
/// paper's formula), standing for the crossing spacing (midpoint rule, clipped to the segment).
template <class F, bool kPaper>
class CrossingCursor : public KnotSpan<F, kPaper> {
    using Base = KnotSpan<F, kPaper>;
    using Base::m_count, Base::m_dir, Base::m_end, Base::m_first, Base::m_line, Base::m_next;

public:
    using Value = typename F::Value;
    CrossingCursor(const F& f, const Grid& g, const RaySetup& rs, const RayFrame& fr, float,
                   PlaneFamily policy)
        : Base(f, g, rs, fr, policy, false), m_h(m_line.spacing()) {}

    template <class C>
    bool run(float ta, float tb, C& consume) noexcept {
        if (m_count == 0) {  // a segment between two planes: one blended sample in its middle
            if (m_next > 0 || !(0.5f * m_end >= ta && 0.5f * m_end <= tb)) return true;
            m_next = 1;
            const float tau = 0.5f * m_end;
            return m_end > 0.0f ? consume(tau, m_end, m_line.at(this->m_p0a + tau * m_line.da()))
                                : true;
        }
        auto tau = [&](int n) {
            return std::clamp(m_line.tau_of(m_first + m_dir * n), 0.0f, m_end);
        };
        if constexpr (fold_kind<C>() >= 0) {
            // Every crossing stands for a length > 0 here (dt > 0 below), so the crossings
            // with tau in [ta, tb] (monotone in n) are folded whole
            if (m_end > 0.0f && 0.5f * m_h > 1e-6f * m_end) {
                const int a = first_true(m_next, m_count, [&](int i) { return tau(i) >= ta; });
                const int b = first_true(a, m_count, [&](int i) { return tau(i) > tb; });
                this->fold(consume, a, b);
                m_next = b;
                return true;
            }
        }
        for (int n = m_next; n < m_count;) {
            Value v8[8];
            const int cnt = this->m_ring.batch(m_line, n, m_count - n, v8);
            for (int i = 0; i < cnt; ++i, ++n) {
                const float t = tau(n);
                if (t < ta) continue;
                if (t > tb) {
                    m_next = n;
                    return true;
                }
                const float dt = std::min(t + 0.5f * m_h, m_end) - std::max(t - 0.5f * m_h, 0.0f);
                m_next = n + 1;
                if (dt > 0.0f && !consume(t, dt, v8[i])) return false;
            }
        }
        m_next = m_count;
        return true;
    }

    /// Ray packets, as KnotCursor::packet_begin; -1 when the crossings must go through run()
    /// (a crossing that may stand for no length).
    template <class C>
    int packet_begin(C& consume) noexcept {
        if (m_count == 0) {
            run(0.0f, m_end, consume);
            return 0;
        }
        if (!(m_end > 0.0f && 0.5f * m_h > 1e-6f * m_end)) return -1;
        m_next = m_count;
        return m_count;
    }

private:
    float m_h;
};

/// `knots` step mode (SPEC §6, MIP/MinIP/average): the plane reconstruction is piecewise linear
/// between knots, so its step → 0 limit needs no step. The points are the sampled segment's two
/// ends (on a domain face: the face knot, interpolated in the face's plane) and every knot
/// strictly between them; each stands for half the distance to its neighbours (trapezoid rule,
/// exact for the average of a piecewise-linear function; MIP/MinIP take the max/min over knots,
/// also exact). Point n is the segment's start for n = 0, knot n − 1 for 1 <= n <= count, the
/// segment's end for n = count + 1.
template <class F, bool kPaper>
class KnotCursor : public KnotSpan<F, kPaper> {
    using Base = KnotSpan<F, kPaper>;
    using Base::m_count, Base::m_dir, Base::m_end, Base::m_first, Base::m_line, Base::m_next;
    using Base::m_p0a;

public:
    using Value = typename F::Value;
    KnotCursor(const F& f, const Grid& g, const RaySetup& rs, const RayFrame& fr, float,
               PlaneFamily policy)
        : Base(f, g, rs, fr, policy, true) {}

    template <class C>
    bool run(float ta, float tb, C& consume) noexcept {
        const int last = m_count + 1;
        if (!(m_end > 0.0f)) {  // a grazing ray: one point standing for itself
            if (m_next > 0 || !(ta <= 0.0f && tb >= 0.0f)) return true;
            m_next = last + 1;
            return consume(0.0f, 1.0f, m_line.at(m_p0a));
        }
        for (int n = m_next; n <= last;) {
            if (n == 0 || n == last) {  // a segment end: the face knot or the blend at the clip
                const float tau = tau_at(n);
                if (tau < ta) {
                    ++n;
                    continue;
                }
                if (tau > tb) {
                    m_next = n;
                    return true;
                }
                const float dt =
                    0.5f * (tau_at(std::min(n + 1, last)) - tau_at(std::max(n - 1, 0)));
                m_next = n + 1;
                if (!consume(tau, dt, n == 0 ? m_line.at(m_p0a) : end_value())) return false;
                ++n;
                continue;
            }
            if constexpr (fold_kind<C>() >= 0) {
                // The interior points with tau in [ta, tb] (tau_at is monotone), folded whole
                const int a = first_true(n, last, [&](int i) { return tau_at(i) >= ta; });
                const int b = first_true(a, last, [&](int i) { return tau_at(i) > tb; });
                this->fold(consume, a - 1, b - 1);
                if (b > a || b < last) m_next = b;
                if (b < last) return true;
                n = last;
                continue;
            }
            // Interior knots n .. n + cnt − 1, from one batch of the ring
            Value v8[8];
            const int cnt = this->m_ring.batch(m_line, n - 1, last - n, v8);
            for (int i = 0; i < cnt; ++i, ++n) {
                const float tau = tau_at(n);
                if (tau < ta) continue;
                if (tau > tb) {
                    m_next = n;
                    return true;
                }
                const float dt = 0.5f * (tau_at(n + 1) - tau_at(n - 1));
                m_next = n + 1;
                if (!consume(tau, dt, v8[i])) return false;
            }
        }
        m_next = last + 1;
        return true;
    }

    /// Ray packets (MIP/MinIP, brute force, cast_packets): consumes the points other than the
    /// interior knots (the segment's ends), returns how many interior knots are left to fold:
    /// knots first() + dir()·n, n = 0 .. count − 1, all of them (the whole segment is sampled).
    template <class C>
    int packet_begin(C& consume) noexcept {
        m_next = m_count + 2;
        if (!(m_end > 0.0f)) {  // a grazing ray: one point standing for itself
            consume(0.0f, 1.0f, m_line.at(m_p0a));
            return 0;
        }
        consume(0.0f, 0.0f, m_line.at(m_p0a));
        consume(m_end, 0.0f, end_value());
        return m_count;
    }

private:
    Value end_value() noexcept { return m_line.at(m_p0a + m_end * m_line.da()); }
    float tau_at(int n) const noexcept {
        if (n <= 0) return 0.0f;
        if (n > m_count) return m_end;
        return std::clamp(m_line.tau_of(m_first + m_dir * (n - 1)), 0.0f, m_end);
    }
};

}  // namespace planecast::render::detail
