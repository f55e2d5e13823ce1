// SPDX-License-Identifier: Apache-2.0 — libs/render/src/plane_line.hpp: the plane sampler's
// crossing source: the plane family of a ray (choose_family), its knots and their values
// (PlaneLine) and the one cache of those values (KnotRing).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "ray.hpp"

namespace planecast::render::detail {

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

}  // namespace planecast::render::detail
