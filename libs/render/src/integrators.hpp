// SPDX-License-Identifier: Apache-2.0 — libs/render/src/integrators.hpp: the integrators:
// front-to-back composite (post/pre-classified), pre-integrated segments, MIP/MinIP/average. They
// consume samples (tau, dt, value) from any sampler and never see a sampler's internals.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "job.hpp"
#include "plane_line.hpp"

namespace planecast::render::detail {

/// Central-difference gradient of the trilinear field (one voxel each side, clamped to the
/// domain), in HU/mm along LPS axes.
template <class GF>
inline void gradient(const GF& f, const Job& job, const float p[3], float out[3]) noexcept {
    const Grid& g = job.grid;
    float gi[3];
    for (int a = 0; a < 3; ++a) {
        float q[3] = {p[0], p[1], p[2]};
        const float hi = std::min(p[a] + 1.0f, g.hi[a]), lo = std::max(p[a] - 1.0f, g.lo[a]);
        if (!(hi > lo)) {
            gi[a] = 0.0f;
            continue;
        }
        q[a] = hi;
        const float f1 = trilinear(f, g, q[0], q[1], q[2]);
        q[a] = lo;
        const float f0 = trilinear(f, g, q[0], q[1], q[2]);
        gi[a] = (f1 - f0) / (hi - lo);
    }
    for (int r = 0; r < 3; ++r)
        out[r] = job.grad_m[3 * r] * gi[0] + job.grad_m[3 * r + 1] * gi[1] +
                 job.grad_m[3 * r + 2] * gi[2];
}

/// What the two composite compositors share (one home, issue 12 D1): the ray's frame and
/// headlight, the front-to-back accumulator, the gradient at a point of the ray, Blinn-Phong
/// shading and the result.
template <class GF>
struct CompositeBase {
    const Job& job;
    const GF& gf;
    RayFrame fr;
    float light[3];
    float c[3] = {0, 0, 0};
    float acc = 0;
    std::int64_t count = 0;

    static constexpr bool kExtremum = false;
    bool needs(float, float) const noexcept { return true; }
    /// How far (mm) past a sample the integrator's segment reaches: the interval iterator widens
    /// its stretches by this besides the sampler's margin (0: points).
    float segment_reach() const noexcept { return 0.0f; }

    CompositeBase(const Job& j, const GF& g, const RayFrame& f, const core::Ray& r) noexcept
        : job(j), gf(g), fr(f) {
        light[0] = static_cast<float>(-r.direction.x);
        light[1] = static_cast<float>(-r.direction.y);
        light[2] = static_cast<float>(-r.direction.z);
    }

    /// Front to back: C += (1 − A)·α·c, A += (1 − A)·α.
    [[gnu::always_inline]] void blend(const float rgb[3], float a) noexcept {
        const float w = (1.0f - acc) * a;
        c[0] += w * rgb[0], c[1] += w * rgb[1], c[2] += w * rgb[2];
        acc += w;
    }

    /// The gradient (HU/mm, LPS) at tau along the ray.
    void gradient_at(float tau, float g[3]) const noexcept {
        const float p[3] = {fr.p0[0] + tau * fr.d[0], fr.p0[1] + tau * fr.d[1],
                            fr.p0[2] + tau * fr.d[2]};
        gradient(gf, job, p, g);
    }

    // Blinn-Phong with a headlight (light = view, so the half vector is the light), two-sided
    void shade(float rgb[3], const float g[3]) const noexcept {
        const float n2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
        float ndl = 0.0f;
        if (n2 > 1e-12f)
            ndl = std::abs(g[0] * light[0] + g[1] * light[1] + g[2] * light[2]) / std::sqrt(n2);
        const float diff = job.ka + job.kd * ndl;
        const float spec = ndl > 0.0f ? job.ks * std::pow(ndl, job.power) : 0.0f;
        for (int k = 0; k < 3; ++k) rgb[k] = std::min(rgb[k] * diff + spec, 1.0f);
    }

    void finish(float out[4]) const noexcept {
        out[0] = c[0], out[1] = c[1], out[2] = c[2], out[3] = acc;
    }
};

/// Front-to-back compositing, specialised for the step mode (kVar: opacity corrected per sample
/// for its own length), the classification and the effect code built in (kFlags): a scene that
/// declares no effect gets kFlags = 0, a loop with no effect code at all; one that declares
/// any gets every effect built in (kFlagsAll) and the declared set (job.flags) chosen per
/// sample by branches that always go the same way (measured within noise of a loop specialised
/// for each set, docs/render.md: the 8 effect sets were 16 of the 19 loops per cursor).
template <class V, class GF, int kFlags, bool kVar, bool kPre>
struct CompositeComp : CompositeBase<GF> {
    static constexpr bool kShadeBuilt = (kFlags & kFlagShade) != 0;
    static constexpr bool kGopBuilt = (kFlags & kFlagGop) != 0;
    static constexpr bool kEtBuilt = (kFlags & kFlagEt) != 0;
    static constexpr bool kGradBuilt = kShadeBuilt || kGopBuilt;
    using Base = CompositeBase<GF>;
    using Base::acc;
    using Base::job;

    // The declared effects (a subset of those built in)
    const bool shade_on = kShadeBuilt && (job.flags & kFlagShade) != 0;
    const bool gop_on = kGopBuilt && (job.flags & kFlagGop) != 0;
    const bool et_on = kEtBuilt && (job.flags & kFlagEt) != 0;

    CompositeComp(const Job& j, const GF& g, const RayFrame& f, const core::Ray& r) noexcept
        : Base(j, g, f, r) {}

    [[gnu::always_inline]] bool operator()(float tau, float dt, V v) noexcept {
        ++this->count;
        float rgb[3], a;
        // Classify: per-vertex RGBA was interpolated (pre) or HU is looked up (post)
        if constexpr (kPre) {
            if (!(v.a > 0.0f)) return true;
            const float inv = 1.0f / v.a;
            rgb[0] = v.r * inv, rgb[1] = v.g * inv, rgb[2] = v.b * inv;
            a = std::min(v.a * (1.0f / 255.0f), 1.0f);
        } else {
            float e[4];
            (kVar || (kGopBuilt && gop_on) ? job.lut_raw : job.lut_corr).at(v, e);
            if (!(e[3] > 0.0f)) return true;
            rgb[0] = e[0], rgb[1] = e[1], rgb[2] = e[2], a = e[3];
        }
        [[maybe_unused]] float g[3] = {0, 0, 0};
        if constexpr (kGradBuilt) {
            if (shade_on || gop_on) this->gradient_at(tau, g);
        }
        if constexpr (kGopBuilt) {
            if (gop_on) a *= job.gop.at(std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]));
        }
        // Opacity correction for the sample's length: 1 - (1 - a)^(dt / unit)
        if (kVar || (kGopBuilt && gop_on)) {
            a = 1.0f - std::exp(std::log1p(-std::min(a, 1.0f)) * (dt * job.unit_inv));
        } else if constexpr (kPre) {
            a = job.alpha_corr.at(a);
        }
        if constexpr (kShadeBuilt) {
            if (shade_on) this->shade(rgb, g);
        }
        this->blend(rgb, a);
        if constexpr (kEtBuilt) {
            if (et_on) return acc < job.et;
        }
        return true;
    }
};

/// Pre-integrated compositing (classification "preintegrated", SPEC §6): the reconstruction
/// between two consecutive samples (or knots) is taken as linear, and that segment is
/// composited whole from the pre-integration table (`PreintTable::segment`). The previous value
/// is kept here, so the cursors are the ones of post-classification. A gap longer than
/// `max_gap` between two samples is a stretch that empty-space skipping left out (transparent):
/// no segment spans it. kFull: shading, gradient opacity and early termination as declared in
/// job.flags (tested at run time, per non-transparent segment); otherwise early termination
/// only when kEt, and no gradient at all.
template <class GF, bool kEt, bool kFull, bool kKnots>
struct PreintComp : CompositeBase<GF> {
    using Base = CompositeBase<GF>;
    using Base::acc;
    using Base::job;
    float max_gap = 0;
    bool have = false;
    bool prev_known = false;  // prev_i holds the integrals at prev_v
    float prev_tau = 0, prev_v = 0;
    double prev_i[4] = {0, 0, 0, 0};

    PreintComp(const Job& j, const GF& g, const RayFrame& f, const core::Ray& r) noexcept
        : Base(j, g, f, r) {
        if constexpr (kKnots) {  // consecutive points are at most one knot spacing apart
            const int a = choose_family(j.grid, f.d, j.s->plane_family);
            const float spacing =
                static_cast<float>(std::max(j.grid.plane_stride, 1)) * std::abs(1.0f / f.d[a]);
            max_gap = 1.001f * spacing + 1e-4f;
        } else {  // regular samples are one step apart; a skipped sample makes it two
            max_gap = 1.5f * j.step;
        }
    }

    /// A segment reaches to the next sample: the sample just beyond a needed stretch must be
    /// emitted too (else the segment into the stretch would be lost, and the image would differ
    /// from the unskipped one). Knot to knot: the sampler's margin already reaches the next knot.
    float segment_reach() const noexcept { return kKnots ? 0.0f : job.step; }

    [[gnu::always_inline]] bool operator()(float tau, float, float v) noexcept {
        ++this->count;
        const PreintTable& t = *job.preint;
        const float d = tau - prev_tau;
        const bool segment = have && d > 0.0f && d <= max_gap;
        const float sf = prev_v;
        const float tau_front = prev_tau;
        const bool front_known = prev_known;
        prev_tau = tau, prev_v = v, have = true, prev_known = false;
        // Both ends where the TF is clear: skipped on the two floats, no table read. Nothing
        // behind an opaque front is visible: skipped too (its splitting would cost).
        if (!segment || t.clear(sf, v) || acc >= 1.0f - 1e-7f) return true;
        // The integrals at the two ends; the front one is the previous back one when that was
        // read (consecutive visible segments), else it is read now
        double i_front[4], iv[4];
        if (front_known)
            for (int k = 0; k < 4; ++k) i_front[k] = prev_i[k];
        else
            t.integral(sf, i_front);
        t.integral(v, iv);
        for (int k = 0; k < 4; ++k) prev_i[k] = iv[k];
        prev_known = true;
        // A segment with no extinction is skipped before any division or exponential
        if (t.transparent(sf, i_front, v, iv)) return true;
        bool et_on = kEt, gop_set = false;
        if constexpr (kFull) {
            et_on = (job.flags & kFlagEt) != 0;
            gop_set = (job.flags & kFlagGop) != 0;
        }
        float e[4];
        if (!t.thin(sf, i_front, v, iv, d, e)) {
            // With early termination only the segment's front part up to the ray's stop is
            // seen (not so with gradient opacity, which scales the segment's opacity afterwards)
            const double stop = et_on && !gop_set
                                    ? (job.et - acc) / (1.0 - static_cast<double>(acc))
                                    : PreintTable::kOpaque;
            t.thick(sf, i_front, v, iv, d, PreintTable::kMaxLevels,
                    std::min(stop, PreintTable::kOpaque), e);
        }
        if (!(e[3] > 0.0f)) return true;
        if constexpr (kFull) {
            const bool shade_on = (job.flags & kFlagShade) != 0;
            const bool gop_on = (job.flags & kFlagGop) != 0;
            if (shade_on || gop_on) {
                float g[3];
                this->gradient_at(0.5f * (tau_front + tau), g);  // at the segment's middle
                if (gop_on) e[3] *= job.gop.at(std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]));
                if (shade_on) this->shade(e, g);
            }
        }
        if (et_on) return blend_until(e, job.et);
        this->blend(e, e[3]);
        return true;
    }

    /// Early termination at `et` where the segment crosses it: the ray stops where its opacity
    /// reaches et (the step → 0 limit of early termination, which the reference approximates),
    /// not one whole segment later: the segment's part up to that point is composited (its
    /// colour taken as the segment's). False once the ray stops.
    [[gnu::always_inline]] bool blend_until(const float e[4], float et) noexcept {
        const float room = et - acc;  // > 0: the ray has not stopped
        if ((1.0f - acc) * e[3] < room) {
            this->blend(e, e[3]);
            return acc < et;
        }
        this->blend(e, room / (1.0f - acc));
        return false;
    }
};

/// MIP (0), MinIP (1), average (2) of the HU along the ray; classified once at the end.
template <int kKind>
struct ScalarComp {
    const Job& job;
    float m = kKind == 1 ? std::numeric_limits<float>::infinity()
                         : -std::numeric_limits<float>::infinity();
    double sum = 0, wsum = 0;
    std::int64_t count = 0;
    template <class GF>
    ScalarComp(const Job& j, const GF&, const RayFrame&, const core::Ray&) noexcept : job(j) {}
    [[gnu::always_inline]] bool operator()(float, float dt, float v) noexcept {
        ++count;
        if constexpr (kKind == 0) m = v > m ? v : m;
        if constexpr (kKind == 1) m = v < m ? v : m;
        if constexpr (kKind == 2) sum += static_cast<double>(v) * dt, wsum += dt;
        return true;
    }
    /// MIP/MinIP skipping: can a cell whose values lie in [lo, hi] change the result? (The
    /// running extremum only grows (MIP) or shrinks (MinIP), so a stale one is conservative.)
    static constexpr bool kExtremum = kKind != 2;
    float segment_reach() const noexcept { return 0.0f; }
    /// MIP/MinIP fold whole runs of knots into m (ray.hpp, fold_kind): tau and dt unused.
    static constexpr int kFold = kKind != 2 ? kKind : -1;
    [[gnu::always_inline]] bool needs(float lo, float hi) const noexcept {
        if constexpr (kKind == 0) return hi > m;
        return lo < m;
    }
    void finish(float out[4]) const noexcept {
        out[0] = out[1] = out[2] = out[3] = 0.0f;
        if (count == 0) return;
        const float v = kKind == 2 ? (wsum > 0 ? static_cast<float>(sum / wsum) : 0.0f) : m;
        float e[4];
        job.lut_raw.at(v, e);
        const float a = std::clamp(e[3], 0.0f, 1.0f);
        out[0] = e[0] * a, out[1] = e[1] * a, out[2] = e[2] * a, out[3] = a;
    }
};

}  // namespace planecast::render::detail
