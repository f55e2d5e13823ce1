// SPDX-License-Identifier: Apache-2.0 — libs/render/src/sampler_trilinear.hpp: the trilinear
// sampler at the regular step (TrilinearCursor: one sample, 8 samples per AVX2 call, a packet lane)
// and RegularSteps.
#pragma once

#include <algorithm>
#include <cmath>

#include "ray.hpp"

namespace planecast::render::detail {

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

/// What the regular-step samplers share: the field, the grid, the ray's frame, its steps, and
/// the one-at-a-time loop (the value at each position from interp(x, y, z)).
template <class F>
class RegularSampler {
public:
    using Value = typename F::Value;
    static constexpr bool kVariableStep = false;
    RegularSampler(const F& f, const Grid& g, const RayFrame& fr, float step)
        : m_f(f), m_g(g), m_fr(fr), m_steps(step, fr.offset, fr.tau_end) {}
    float margin() const noexcept { return 0.0f; }

protected:
    /// Samples s, s + 1, ... while tau <= end; records where it stopped.
    template <class C, class Interp>
    [[gnu::always_inline]] bool samples(int s, float end, C& consume, Interp&& interp) noexcept {
        bool go = true;
        for (float tau = m_steps.tau(s); tau <= end; tau = m_steps.tau(++s)) {
            const float x = m_fr.p0[0] + tau * m_fr.d[0];
            const float y = m_fr.p0[1] + tau * m_fr.d[1];
            const float z = m_fr.p0[2] + tau * m_fr.d[2];
            if (!consume(tau, m_steps.step(), interp(x, y, z))) {
                go = false;
                ++s;
                break;
            }
        }
        m_steps.m_next = s;
        return go;
    }
    F m_f;
    const Grid& m_g;
    RayFrame m_fr;
    RegularSteps m_steps;
};

template <class F>
class TrilinearCursor : public RegularSampler<F> {
    using Base = RegularSampler<F>;
    using Base::m_f, Base::m_g, Base::m_fr, Base::m_steps;

public:
    TrilinearCursor(const F& f, const Grid& g, const RaySetup&, const RayFrame& fr, float step,
                    PlaneFamily)
        : Base(f, g, fr, step) {}

    template <class C>
    bool run(float ta, float tb, C& consume) noexcept {
        const float end = m_steps.end(tb);
        int s = m_steps.first(ta);
#if PLANECAST_RENDER_X86
        if constexpr (kIsInt16Field<F>) {
            if (m_g.simd && m_steps.tau(s + 7) <= end && !run_simd(s, end, consume)) return false;
        }
#endif
        return this->samples(s, end, consume, [this](float x, float y, float z) {
            return trilinear(m_f, m_g, x, y, z);
        });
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
};

}  // namespace planecast::render::detail
