// SPDX-License-Identifier: Apache-2.0 — libs/render/src/sampler_plane.hpp: the plane sampler's
// three step modes over one PlaneLine: regular steps (PlaneCursor), one sample per crossing
// (CrossingCursor) and the knots themselves (KnotCursor).
#pragma once

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "plane_line.hpp"
#include "sampler_trilinear.hpp"

namespace planecast::render::detail {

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
