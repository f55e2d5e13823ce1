// SPDX-License-Identifier: Apache-2.0 — libs/render/src/render_impl.hpp: per-image job, the
// compositors, empty-space skipping, the tiled image loop and the one-per-image dispatch.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <type_traits>
#include <vector>

#include "march.hpp"
#include "preintegrate.hpp"

#include <planecast/core/parallel.hpp>

namespace planecast::render::detail {

/// The TF on a regular HU grid, RGBA (opacity possibly corrected for the step), lerped.
struct Lut {
    std::vector<float> rgba;
    float hu_min = 0, inv_step = 1;
    int n = 1;
    [[gnu::always_inline]] void at(float hu, float out[4]) const noexcept {
        const float x = (hu - hu_min) * inv_step;
        const float last = static_cast<float>(n - 1);
        const float xc = x > 0.0f ? (x < last ? x : last) : 0.0f;
        const int i = static_cast<int>(xc);
        const int j = std::min(i + 1, n - 1);
        const float f = xc - static_cast<float>(i);
        const float* a = &rgba[4 * i];
        const float* b = &rgba[4 * j];
        for (int c = 0; c < 4; ++c) out[c] = a[c] + f * (b[c] - a[c]);
    }
};

/// A 1-D table over [0, x_max] (opacity correction of pre-classified alpha, gradient opacity).
struct Table {
    std::vector<float> v;
    float inv_step = 1;
    [[gnu::always_inline]] float at(float x) const noexcept {
        const float xs = x * inv_step;
        const float last = static_cast<float>(v.size() - 1);
        const float xc = xs > 0.0f ? (xs < last ? xs : last) : 0.0f;
        const auto i = static_cast<std::size_t>(xc);
        const std::size_t j = std::min(i + 1, v.size() - 1);
        return v[i] + (xc - static_cast<float>(i)) * (v[j] - v[i]);
    }
};

enum Flag : int { kFlagShade = 1, kFlagGop = 2, kFlagEt = 4 };

/// MIP/MinIP skipping: a cell's bounds are widened by at least this fraction of its value range
/// (render.cpp, Job::blo/bhi).
inline constexpr float kBoundMargin = 1e-3f;

struct Job {
    Grid grid{};
    core::Affine p2i;
    const RayGenerator* rays = nullptr;
    const RenderSettings* s = nullptr;
    core::VoxelType type = core::VoxelType::Int16;
    const void* voxels = nullptr;
    const std::array<std::uint8_t, 4>* rgba = nullptr;  // pre-classified copy
    Lut lut_corr, lut_raw;
    Table alpha_corr, gop;
    float step = 0.5f, unit_inv = 1.0f, et = 1.0f;
    float grad_m[9]{};  // index-space gradient -> LPS (inverse transpose of index_to_patient)
    float ka = 0.1f, kd = 0.9f, ks = 0.2f, power = 10.0f;
    int flags = 0;
    // Empty-space skipping: occupancy of B³ macro cells
    bool ess = false;
    const std::vector<std::uint8_t>* occ = nullptr;
    // MIP/MinIP skipping: bounds of every value a sample in a macro cell can take, the cell's
    // min/max HU widened by max(reach, kBoundMargin) · (max − min) (reach 1: the paper's 3-vertex
    // formula reaches 2·max − min; the margin covers a fraction a float rounding puts a hair
    // outside [0, 1] at the domain's faces)
    const float* blo = nullptr;
    const float* bhi = nullptr;
    // The same bounds over 2 cells along each of two axes (dlo/dhi[a]: the axes other than a,
    // the knots of family a) or all three (index 3, trilinear): the packets' one-gather bound
    const float* dlo[4]{};
    const float* dhi[4]{};
    int nc[3]{1, 1, 1};
    int cell = 8;
    // Output
    float* out = nullptr;
    int width = 0, height = 0, tile = 16, tiles_x = 1, tiles_y = 1;
    std::vector<std::int64_t>* tile_samples = nullptr;
    std::vector<std::int64_t>* tile_hits = nullptr;
    // Pre-integrated classification (composite, classification "preintegrated")
    const PreintTable* preint = nullptr;
};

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
    /// MIP/MinIP fold whole runs of knots into m (march.hpp, fold_kind): tau and dt unused.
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

inline float jitter01(std::uint64_t seed, int x, int y) noexcept {
    std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (static_cast<std::uint64_t>(y) * 65536u +
                                                      static_cast<std::uint64_t>(x) + 1u);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return static_cast<float>(z >> 40) * (1.0f / 16777216.0f);
}

/// Writes pixel (x, y): the ray's colour over the background, composited last.
inline void put_pixel(const Job& job, int x, int y, const float px[4]) noexcept {
    const auto& bg = job.s->background;
    const float rest = (1.0f - px[3]) * static_cast<float>(bg[3]);
    float* o = job.out + 4 * (static_cast<std::size_t>(y) * job.width + x);
    o[0] = px[0] + rest * static_cast<float>(bg[0]);
    o[1] = px[1] + rest * static_cast<float>(bg[1]);
    o[2] = px[2] + rest * static_cast<float>(bg[2]);
    o[3] = px[3] + rest;
}

/// Knot and crossing MIP/MinIP of an int16 volume with the AVX2 kernels: rays go in packets of
/// 8 neighbouring pixels of a row (with MIP skipping, by the chunks that can change a lane).
template <class Cursor, class Comp, class F>
inline constexpr bool kPacketed = [] {
    if constexpr (requires(Cursor & c, Comp & m) { c.packet_begin(m); })
        return fold_kind<Comp>() >= 0 && kIsInt16Field<F> && PLANECAST_RENDER_X86;
    else
        return false;
}();

/// A ray of the image (a packet's lane or a pixel): its setup and frame (jittered when the
/// scene asks), or none if it misses the volume.
struct LaneRay {
    core::Ray r;
    RaySetup rs;
    RayFrame fr;
};
inline std::optional<LaneRay> lane_ray(const Job& job, int x, int y) {
    const RenderSettings& s = *job.s;
    const core::Ray r = job.rays->ray(x, y);
    const RaySetup rs = setup_ray(job.grid, job.p2i, r, s.effects);
    if (!rs.hit) return std::nullopt;
    const float off = kEffectsBuilt && s.effects.jitter_seed
                          ? jitter01(*s.effects.jitter_seed, x, y) * job.step
                          : 0.0f;
    return LaneRay{r, rs, make_frame(job.grid, rs, off)};
}

#if PLANECAST_RENDER_X86
/// The packet loops' frame: tiles in parallel, each row of a tile in packets of up to 8 pixels;
/// per packet a fresh State st, `lane(st, l, ray, comp)` for each lane whose ray hits (its
/// compositor just made), then `fold(st, comp)`, then the pixels (a lane without a ray is
/// background). The tile's sample and hit counts go to the job.
template <class Comp, class State, class GF, class Lane, class Fold>
void for_each_packet(const Job& job, const GF& gfield, Lane&& lane, Fold&& fold) {
    const std::int64_t tiles = static_cast<std::int64_t>(job.tiles_x) * job.tiles_y;
    core::parallel_for(tiles, job.s->threads, [&](std::int64_t t) {
        const int tx = static_cast<int>(t % job.tiles_x), ty = static_cast<int>(t / job.tiles_x);
        const int x0 = tx * job.tile, y0 = ty * job.tile;
        const int x1 = std::min(x0 + job.tile, job.width), y1 = std::min(y0 + job.tile, job.height);
        std::int64_t samples = 0, hits = 0;
        for (int y = y0; y < y1; ++y)
            for (int xp = x0; xp < x1; xp += 8) {
                const int lanes = std::min(8, x1 - xp);
                State st;
                std::optional<Comp> comp[8];
                for (int l = 0; l < lanes; ++l) {
                    const auto lr = lane_ray(job, xp + l, y);
                    if (!lr) continue;
                    ++hits;
                    comp[l].emplace(job, gfield, lr->fr, lr->r);
                    lane(st, l, *lr, *comp[l]);
                }
                fold(st, comp);
                for (int l = 0; l < lanes; ++l) {
                    float px[4] = {0, 0, 0, 0};
                    if (comp[l]) {
                        comp[l]->finish(px);
                        samples += comp[l]->count;
                    }
                    put_pixel(job, xp + l, y, px);
                }
            }
        (*job.tile_samples)[static_cast<std::size_t>(t)] = samples;
        (*job.tile_hits)[static_cast<std::size_t>(t)] = hits;
    });
}

/// MIP/MinIP skipping in packets (issue 12 point 5). A packet's samples are cut into chunks
/// (knots: those of one 8-plane layer of macro cells; trilinear: runs of steps that move at most
/// 7 voxels along any axis), each lane's chunk bounded by the cells its samples read
/// (`chunk_bound8`). Each lane's brightest chunk (MinIP: darkest) is folded first, so the running
/// extrema are high at once; then every other chunk only if some lane's bound exceeds its running
/// max (MinIP: is below its running min). A skipped sample is ≤ its cell's bound ≤ the lane's max:
/// the image is the brute-force one bit for bit (max/min do not depend on the order).
struct SkipChunks {
    std::vector<float> bound;  ///< 8 per chunk: lane l's bound, ±inf for a lane not in it
    std::vector<int> first, last;
    std::vector<std::uint8_t> done;
    void clear() { bound.clear(), first.clear(), last.clear(), done.clear(); }
};
inline SkipChunks& skip_chunks() {
    thread_local SkipChunks c;
    c.clear();
    return c;
}

/// The bound of each lane's chunk from the voxel cells its first and last sample read (ia0/ia1
/// along axis a, …, as clamp(trunc(position)); positions are monotone along a ray, so every
/// sample in between reads cells between them): one gather from the table that bounds 2 cells
/// along each axis it is dilated over (t: Job::dhi/dlo), from the chunk's lowest cell;
/// "must sample" (±inf) where the chunk spans more than that.
template <int kKind>
PLANECAST_AVX2 inline __m256 chunk_bound8(const float* t, const int cs[3], __m256i ia0, __m256i ia1,
                                          __m256i ib0, __m256i ib1, __m256i ic0, __m256i ic1,
                                          int span_a) noexcept {
    const __m256i lo_a = _mm256_srli_epi32(_mm256_min_epi32(ia0, ia1), 3);
    const __m256i hi_a = _mm256_srli_epi32(_mm256_max_epi32(ia0, ia1), 3);
    const __m256i lo_b = _mm256_srli_epi32(_mm256_min_epi32(ib0, ib1), 3);
    const __m256i hi_b = _mm256_srli_epi32(_mm256_max_epi32(ib0, ib1), 3);
    const __m256i lo_c = _mm256_srli_epi32(_mm256_min_epi32(ic0, ic1), 3);
    const __m256i hi_c = _mm256_srli_epi32(_mm256_max_epi32(ic0, ic1), 3);
    const __m256i one = _mm256_set1_epi32(1);
    const __m256i wide = _mm256_or_si256(
        _mm256_or_si256(_mm256_cmpgt_epi32(_mm256_sub_epi32(hi_a, lo_a), _mm256_set1_epi32(span_a)),
                        _mm256_cmpgt_epi32(_mm256_sub_epi32(hi_b, lo_b), one)),
        _mm256_cmpgt_epi32(_mm256_sub_epi32(hi_c, lo_c), one));
    const __m256i idx =
        _mm256_add_epi32(_mm256_add_epi32(_mm256_mullo_epi32(lo_a, _mm256_set1_epi32(cs[0])),
                                          _mm256_mullo_epi32(lo_b, _mm256_set1_epi32(cs[1]))),
                         _mm256_mullo_epi32(lo_c, _mm256_set1_epi32(cs[2])));
    const __m256 b = _mm256_i32gather_ps(t, idx, 4);
    const __m256 must = _mm256_set1_ps(kKind == 0 ? std::numeric_limits<float>::infinity()
                                                  : -std::numeric_limits<float>::infinity());
    return _mm256_blendv_ps(b, must, _mm256_castsi256_ps(wide));
}

/// Can chunk c change some lane's running value m?
template <int kKind>
PLANECAST_AVX2 inline bool chunk_gains(const SkipChunks& ch, int c, const float* m) noexcept {
    const __m256 b = _mm256_loadu_ps(ch.bound.data() + 8 * c);
    const __m256 mv = _mm256_loadu_ps(m);
    const __m256 gain =
        kKind == 0 ? _mm256_cmp_ps(b, mv, _CMP_GT_OQ) : _mm256_cmp_ps(b, mv, _CMP_LT_OQ);
    return _mm256_movemask_ps(gain) != 0;
}

/// The first chunk from `from` on that can change some lane's running value, and in e the
/// last chunk of its run of such chunks; n if none. (Runs through one unneeded chunk between
/// two needed ones measured the same on the head MIP.)
template <int kKind>
PLANECAST_AVX2 inline int next_needed_run(const SkipChunks& ch, int from, const float* m,
                                          int& e) noexcept {
    const int n = static_cast<int>(ch.first.size());
    for (int c = from; c < n; ++c) {
        if (ch.done[c] || !chunk_gains<kKind>(ch, c, m)) continue;
        e = c;
        while (e + 1 < n && !ch.done[e + 1] && chunk_gains<kKind>(ch, e + 1, m)) ++e;
        return c;
    }
    return n;
}

/// Folds the chunks (their bounds in ch) with fold(first, last): each lane's extreme chunk
/// first, then the others some lane's running value m can still gain from.
template <int kKind, class FoldChunk, class Prefetch>
PLANECAST_AVX2 inline void fold_needed_chunks(SkipChunks& ch, float* m, FoldChunk&& fold,
                                              Prefetch&& prefetch) {
    const int n = static_cast<int>(ch.first.size());
    if (n == 0) return;
    ch.done.assign(static_cast<std::size_t>(n), 0);
    // Each lane's extreme chunk
    __m256 best = _mm256_loadu_ps(ch.bound.data());
    __m256i arg = _mm256_setzero_si256();
    for (int c = 1; c < n; ++c) {
        const __m256 b = _mm256_loadu_ps(ch.bound.data() + 8 * c);
        const __m256 better =
            kKind == 0 ? _mm256_cmp_ps(b, best, _CMP_GT_OQ) : _mm256_cmp_ps(b, best, _CMP_LT_OQ);
        best = _mm256_blendv_ps(best, b, better);
        arg = _mm256_blendv_epi8(arg, _mm256_set1_epi32(c), _mm256_castps_si256(better));
    }
    alignas(32) int a8[8];
    _mm256_store_si256(reinterpret_cast<__m256i*>(a8), arg);
    for (int l = 0; l < 8; ++l) {
        const int c = a8[l];
        if (!ch.done[c] && chunk_gains<kKind>(ch, c, m)) fold(ch.first[c], ch.last[c]);
        ch.done[c] = 1;
    }
    // Then the others in order, consecutive needed chunks (by the running values before the
    // first of them) in one call, so the kernel's prefetch runs on through them; the next
    // run's start is prefetched before this one is folded (its latency overlaps the fold)
    int e = -1;
    int c = next_needed_run<kKind>(ch, 0, m, e);
    while (c < n) {
        int e2 = -1;
        const int c2 = next_needed_run<kKind>(ch, e + 1, m, e2);
        if (c2 < n) prefetch(ch.first[c2]);
        fold(ch.first[c], ch.last[e]);
        c = next_needed_run<kKind>(ch, c2, m, e);
    }
}

/// The in-plane cells (u, v) knot k of the packet's lanes reads, as packet_fold_i16 computes
/// its position.
PLANECAST_AVX2 inline void knot_cells8(const simd::PacketParams& q, __m256 p0a, __m256 inv_da,
                                       __m256 p0u, __m256 du, __m256 p0v, __m256 dv, int k,
                                       __m256i& iu, __m256i& iv) noexcept {
    const __m256 tau =
        _mm256_mul_ps(_mm256_sub_ps(_mm256_cvtepi32_ps(_mm256_set1_epi32(k * q.n)), p0a), inv_da);
    iu = simd::cell8(_mm256_add_ps(p0u, _mm256_mul_ps(tau, du)), q.cmax_u);
    iv = simd::cell8(_mm256_add_ps(p0v, _mm256_mul_ps(tau, dv)), q.cmax_v);
}

/// Starts loading the voxels of knots k0 .. k1 of the packet's first and last lane (the lines
/// between them are those of the other lanes), as packet_fold_i16 locates them.
inline void prefetch_knots(const std::int16_t* p, const simd::PacketParams& q, int k0,
                           int k1) noexcept {
    int l0 = 0, l1 = 7;
    while (l0 < 7 && q.klo[l0] > q.khi[l0]) ++l0;
    while (l1 > l0 && q.klo[l1] > q.khi[l1]) --l1;
    for (int k = k0; k <= k1; ++k) {
        const int j = k * q.n;
        for (int l : {l0, l1}) {
            const float tau = (static_cast<float>(j) - q.p0a[l]) * q.inv_da[l];
            const int iu = cell_of(q.p0u[l] + tau * q.du[l], q.cmax_u);
            const int iv = cell_of(q.p0v[l] + tau * q.dv[l], q.cmax_v);
            const std::int64_t b = static_cast<std::int64_t>(j) * q.st_a +
                                   static_cast<std::int64_t>(iu) * q.st_u +
                                   static_cast<std::int64_t>(iv) * q.st_v;
            __builtin_prefetch(p + b);
            __builtin_prefetch(p + b + q.off_u + q.off_v);
        }
    }
}

/// The same for steps s0 .. s1 of a trilinear packet.
inline void prefetch_steps(const std::int16_t* p, const simd::TriPacket& q, int s0,
                           int s1) noexcept {
    const simd::TriParams& g = q.geo;
    for (int s = s0; s <= s1; ++s)
        for (int l : {0, 7}) {
            if (q.count[l] <= s) continue;
            const float tau = q.off[l] + static_cast<float>(s) * q.step;
            const int i = cell_of(q.p0x[l] + tau * q.dx[l], g.cmax[0]);
            const int j = cell_of(q.p0y[l] + tau * q.dy[l], g.cmax[1]);
            const int k = cell_of(q.p0z[l] + tau * q.dz[l], g.cmax[2]);
            const std::int64_t b =
                i + static_cast<std::int64_t>(j) * g.st1 + static_cast<std::int64_t>(k) * g.st2;
            __builtin_prefetch(p + b);
            __builtin_prefetch(p + b + g.oy);
            __builtin_prefetch(p + b + g.oz);
            __builtin_prefetch(p + b + g.oy + g.oz);
        }
}

/// Knot packets with skipping: the chunks are the knots of one 8-plane layer of cells (one knot
/// each for a stride above 8); lane l folds its knots klo[l] .. khi[l] of each needed chunk.
template <bool kPaper, int kKind>
PLANECAST_AVX2 void skip_fold_knots(const Job& job, const std::int16_t* p,
                                    const simd::PacketParams& q, int family, int kmin, int kmax,
                                    float* m, std::int64_t* taken) {
    SkipChunks& ch = skip_chunks();
    const int a = family, u = (a + 1) % 3, v = (a + 2) % 3;
    const std::int64_t cst[3] = {1, job.nc[0], static_cast<std::int64_t>(job.nc[0]) * job.nc[1]};
    const int cs[3] = {static_cast<int>(cst[a]), static_cast<int>(cst[u]),
                       static_cast<int>(cst[v])};
    const int cmax_a = job.grid.cmax[a];
    const float* t = kKind == 0 ? job.dhi[a] : job.dlo[a];
    const __m256 p0a = _mm256_load_ps(q.p0a), inv_da = _mm256_load_ps(q.inv_da);
    const __m256 p0u = _mm256_load_ps(q.p0u), du = _mm256_load_ps(q.du);
    const __m256 p0v = _mm256_load_ps(q.p0v), dv = _mm256_load_ps(q.dv);
    const __m256i klo = _mm256_load_si256(reinterpret_cast<const __m256i*>(q.klo));
    const __m256i khi = _mm256_load_si256(reinterpret_cast<const __m256i*>(q.khi));
    const __m256 none = _mm256_set1_ps(kKind == 0 ? -std::numeric_limits<float>::infinity()
                                                  : std::numeric_limits<float>::infinity());
    for (int k = kmin; k <= kmax;) {
        const int layer = (k * q.n) >> 3;
        const int k1 = q.n <= 8 ? std::min(kmax, ((layer + 1) * 8 - 1) / q.n) : k;
        __m256i iu0, iv0, iu1, iv1;
        knot_cells8(q, p0a, inv_da, p0u, du, p0v, dv, k, iu0, iv0);
        knot_cells8(q, p0a, inv_da, p0u, du, p0v, dv, k1, iu1, iv1);
        const __m256i ia0 = _mm256_set1_epi32(std::clamp(k * q.n, 0, cmax_a));
        const __m256i ia1 = _mm256_set1_epi32(std::clamp(k1 * q.n, 0, cmax_a));
        __m256 b = chunk_bound8<kKind>(t, cs, ia0, ia1, iu0, iu1, iv0, iv1, 0);
        const __m256i out = _mm256_or_si256(_mm256_cmpgt_epi32(klo, _mm256_set1_epi32(k1)),
                                            _mm256_cmpgt_epi32(_mm256_set1_epi32(k), khi));
        b = _mm256_blendv_ps(b, none, _mm256_castsi256_ps(out));
        ch.bound.resize(ch.bound.size() + 8);
        _mm256_storeu_ps(ch.bound.data() + ch.bound.size() - 8, b);
        ch.first.push_back(k), ch.last.push_back(k1);
        k = k1 + 1;
    }
    fold_needed_chunks<kKind>(
        ch, m,
        [&](int k0, int k1) {
            simd::packet_fold_i16<kPaper, kKind>(p, q, k0, k1, m);
            for (int l = 0; l < 8; ++l)
                taken[l] += std::max(0, std::min(k1, q.khi[l]) - std::max(k0, q.klo[l]) + 1);
        },
        [&](int k0) { prefetch_knots(p, q, k0, std::min(kmax, k0 + 3)); });
}

/// The voxel cells step s of the packet's lanes reads, as tri_packet_fold_i16 computes its
/// position.
PLANECAST_AVX2 inline void tri_cells8(const simd::TriPacket& q, int s, __m256i& i, __m256i& j,
                                      __m256i& k) noexcept {
    const __m256 tau = _mm256_add_ps(
        _mm256_load_ps(q.off),
        _mm256_mul_ps(_mm256_cvtepi32_ps(_mm256_set1_epi32(s)), _mm256_set1_ps(q.step)));
    i = simd::cell8(_mm256_add_ps(_mm256_load_ps(q.p0x), _mm256_mul_ps(tau, _mm256_load_ps(q.dx))),
                    q.geo.cmax[0]);
    j = simd::cell8(_mm256_add_ps(_mm256_load_ps(q.p0y), _mm256_mul_ps(tau, _mm256_load_ps(q.dy))),
                    q.geo.cmax[1]);
    k = simd::cell8(_mm256_add_ps(_mm256_load_ps(q.p0z), _mm256_mul_ps(tau, _mm256_load_ps(q.dz))),
                    q.geo.cmax[2]);
}

/// Trilinear packets with skipping: chunks of steps that move at most 7 voxels along any axis
/// (so that a lane's chunk reads at most 2 cells per axis).
template <int kKind>
PLANECAST_AVX2 void skip_fold_tri(const Job& job, const std::int16_t* p, const simd::TriPacket& q,
                                  int smax, float* m, std::int64_t* taken) {
    SkipChunks& ch = skip_chunks();
    float dmax = 0.0f;
    for (int l = 0; l < 8; ++l)
        if (q.count[l] > 0)
            dmax = std::max({dmax, std::abs(q.dx[l]), std::abs(q.dy[l]), std::abs(q.dz[l])});
    const float span = 7.0f / (q.step * dmax);
    const int len = span < 1e6f ? std::max(1, 1 + static_cast<int>(span)) : 1000000;
    const int cs[3] = {1, job.nc[0], job.nc[0] * job.nc[1]};
    const float* t = kKind == 0 ? job.dhi[3] : job.dlo[3];
    const __m256i count = _mm256_load_si256(reinterpret_cast<const __m256i*>(q.count));
    const __m256 none = _mm256_set1_ps(kKind == 0 ? -std::numeric_limits<float>::infinity()
                                                  : std::numeric_limits<float>::infinity());
    for (int s = 0; s < smax; s += len) {
        const int s1 = std::min(smax, s + len);
        __m256i i0, j0, k0, i1, j1, k1;
        tri_cells8(q, s, i0, j0, k0);
        tri_cells8(q, s1 - 1, i1, j1, k1);
        __m256 b = chunk_bound8<kKind>(t, cs, i0, i1, j0, j1, k0, k1, 1);
        const __m256i in = _mm256_cmpgt_epi32(count, _mm256_set1_epi32(s));
        b = _mm256_blendv_ps(none, b, _mm256_castsi256_ps(in));
        ch.bound.resize(ch.bound.size() + 8);
        _mm256_storeu_ps(ch.bound.data() + ch.bound.size() - 8, b);
        ch.first.push_back(s), ch.last.push_back(s1 - 1);
    }
    fold_needed_chunks<kKind>(
        ch, m,
        [&](int s0, int s1) {
            simd::tri_packet_fold_i16<kKind>(p, q, s1 + 1, m, s0);
            for (int l = 0; l < 8; ++l) taken[l] += std::max(0, std::min(s1 + 1, q.count[l]) - s0);
        },
        [&](int s0) { prefetch_steps(p, q, s0, std::min(smax - 1, s0 + 3)); });
}

/// The image loop of kPacketed: per packet, each ray's segment ends (and any ray whose family
/// differs from the packet's first) one by one, the interior knots of the others by
/// packet_fold_i16, eight rays a plane at a time (with skipping: only the chunks some lane
/// needs). Every ray folds the same values as alone.
template <class Cursor, class Comp, class F, class GF>
void cast_packets(const Job& job, const F& field, const GF& gfield, bool skip) {
    const RenderSettings& s = *job.s;
    constexpr int kKind = fold_kind<Comp>();
    constexpr bool kPaper = !std::is_same_v<Cursor, KnotCursor<F, false>> &&
                            !std::is_same_v<Cursor, CrossingCursor<F, false>>;
    const std::int64_t n_vox = std::int64_t{job.grid.ext[0]} * job.grid.ext[1] * job.grid.ext[2];
    struct State {
        std::optional<Cursor> cur[8];
        simd::PacketParams q;
        int family = -1, kmin = std::numeric_limits<int>::max(), kmax = -1;
        State() {
            for (int l = 0; l < 8; ++l) q.klo[l] = 1, q.khi[l] = 0;
        }
    };
    auto lane = [&](State& st, int l, const LaneRay& lr, Comp& comp) {
        simd::PacketParams& q = st.q;
        q.n_vox = n_vox;
        Cursor& c = st.cur[l].emplace(field, job.grid, lr.rs, lr.fr, job.step, s.plane_family);
        int cnt = c.packet_begin(comp);
        if (cnt < 0) {
            c.run(0.0f, lr.fr.tau_end, comp);
            cnt = 0;
        }
        if (cnt == 0) return;
        const auto& line = c.line();
        const int k0 = c.first(), k1 = k0 + c.dir() * (cnt - 1);
        int lo = std::min(k0, k1), hi = std::max(k0, k1);
        comp.count += cnt;
        if (st.family < 0) st.family = line.axis();
        if (line.axis() != st.family) {  // another family than the packet's: alone
            comp.m = line.template fold<kKind>(lo, 1, hi - lo + 1, comp.m);
            return;
        }
        // x normal: the kernel reads voxel pairs (x, x + 1), so x <= E_x − 2
        const int cap = st.family == 0 ? (job.grid.ext[0] - 2) / line.plane_of(1) : hi;
        if (hi > cap) {
            const int from = std::max(lo, cap + 1);
            comp.m = line.template fold<kKind>(from, 1, hi - from + 1, comp.m);
            hi = cap;
        }
        if (lo <= hi) {
            line.lane(q, l);
            q.klo[l] = lo, q.khi[l] = hi;
            st.kmin = std::min(st.kmin, lo), st.kmax = std::max(st.kmax, hi);
            if (skip) comp.count -= hi - lo + 1;  // counted as they are folded
        }
    };
    auto fold = [&](State& st, std::optional<Comp>(&comp)[8]) {
        if (st.kmin > st.kmax) return;
        alignas(32) float m[8];
        for (int l = 0; l < 8; ++l) m[l] = comp[l] ? comp[l]->m : 0.0f;
        std::int64_t taken[8] = {0, 0, 0, 0, 0, 0, 0, 0};
        if (skip)
            skip_fold_knots<kPaper, kKind>(job, field.p, st.q, st.family, st.kmin, st.kmax, m,
                                           taken);
        else
            simd::packet_fold_i16<kPaper, kKind>(field.p, st.q, st.kmin, st.kmax, m);
        for (int l = 0; l < 8; ++l)
            if (comp[l] && st.q.klo[l] <= st.q.khi[l]) {
                comp[l]->m = m[l];
                comp[l]->count += taken[l];
            }
    };
    for_each_packet<Comp, State>(job, gfield, lane, fold);
}

/// Trilinear MIP/MinIP of an int16 volume, AVX2: packets of 8 neighbouring pixels of a row,
/// the 8 rays' samples of one step computed together (tri_packet_fold_i16; with skipping, the
/// needed chunks of steps); every ray folds the same samples, with the same values, as alone.
template <class F, class Comp, class GF>
void cast_tri_packets(const Job& job, const F& field, const GF& gfield, bool skip) {
    const RenderSettings& s = *job.s;
    constexpr int kKind = fold_kind<Comp>();
    const std::int64_t n_vox = std::int64_t{job.grid.ext[0]} * job.grid.ext[1] * job.grid.ext[2];
    struct State {
        simd::TriPacket q;
        int smax = 0;
    };
    auto lane = [&](State& st, int l, const LaneRay& lr, Comp& comp) {
        st.q.n_vox = n_vox;
        const TrilinearCursor<F> cur(field, job.grid, lr.rs, lr.fr, job.step, s.plane_family);
        st.q.count[l] = cur.packet_lane(st.q, l);
        if (!skip) comp.count += st.q.count[l];
        st.smax = std::max(st.smax, st.q.count[l]);
    };
    auto fold = [&](State& st, std::optional<Comp>(&comp)[8]) {
        if (st.smax <= 0) return;
        alignas(32) float m[8];
        for (int l = 0; l < 8; ++l) m[l] = comp[l] ? comp[l]->m : 0.0f;
        std::int64_t taken[8] = {0, 0, 0, 0, 0, 0, 0, 0};
        if (skip)
            skip_fold_tri<kKind>(job, field.p, st.q, st.smax, m, taken);
        else
            simd::tri_packet_fold_i16<kKind>(field.p, st.q, st.smax, m);
        for (int l = 0; l < 8; ++l)
            if (comp[l]) comp[l]->m = m[l], comp[l]->count += taken[l];
    };
    for_each_packet<Comp, State>(job, gfield, lane, fold);
}
#endif

/// The image loop: tiles in parallel, each pixel independent of the others and of the thread
/// that renders it (bit-identical for any thread count). MIP/MinIP of int16 volumes (AVX2) go
/// in packets, with skipping when the scene declares it (docs/render.md, "MIP skipping").
template <class Cursor, class Comp, class F, class GF>
void cast_image(const Job& job, const F& field, const GF& gfield) {
    const bool ess = kEffectsBuilt && job.ess;
#if PLANECAST_RENDER_X86
    if constexpr (std::is_same_v<Cursor, TrilinearCursor<F>> && fold_kind<Comp>() >= 0 &&
                  kIsInt16Field<F>) {
        if (job.grid.simd) {
            cast_tri_packets<F, Comp>(job, field, gfield, ess);
            return;
        }
    }
    if constexpr (kPacketed<Cursor, Comp, F>) {
        if (job.grid.simd) {
            cast_packets<Cursor, Comp>(job, field, gfield, ess);
            return;
        }
    }
#endif
    const RenderSettings& s = *job.s;
    const std::int64_t tiles = static_cast<std::int64_t>(job.tiles_x) * job.tiles_y;
    core::parallel_for(tiles, s.threads, [&](std::int64_t t) {
        const int tx = static_cast<int>(t % job.tiles_x), ty = static_cast<int>(t / job.tiles_x);
        const int x0 = tx * job.tile, y0 = ty * job.tile;
        const int x1 = std::min(x0 + job.tile, job.width), y1 = std::min(y0 + job.tile, job.height);
        std::int64_t samples = 0, hits = 0;
        for (int y = y0; y < y1; ++y) {
            for (int x = x0; x < x1; ++x) {
                float px[4] = {0, 0, 0, 0};
                if (const auto lr = lane_ray(job, x, y)) {
                    ++hits;
                    const RaySetup& rs = lr->rs;
                    const RayFrame& fr = lr->fr;
                    Cursor cur(field, job.grid, rs, fr, job.step, s.plane_family);
                    Comp comp(job, gfield, fr, lr->r);
                    auto sample = [&](float a, float b) { return cur.run(a, b, comp); };
                    if constexpr (Comp::kExtremum) {
                        if (ess) {
                            const float* lo = job.blo;
                            const float* hi = job.bhi;
                            occupied_runs<true>(
                                job, rs, fr, cur.margin(),
                                [&](std::int64_t c) { return comp.needs(lo[c], hi[c]); }, sample);
                        } else {
                            cur.run(0.0f, fr.tau_end, comp);
                        }
                    } else if (ess) {
                        const std::uint8_t* occ = job.occ->data();
                        occupied_runs(
                            job, rs, fr, cur.margin(),
                            [occ](std::int64_t c) { return occ[c] != 0; }, sample);
                    } else
                        cur.run(0.0f, fr.tau_end, comp);
                    comp.finish(px);
                    samples += comp.count;
                }
                put_pixel(job, x, y, px);  // background composited last
            }
        }
        (*job.tile_samples)[static_cast<std::size_t>(t)] = samples;
        (*job.tile_hits)[static_cast<std::size_t>(t)] = hits;
    });
}
/// The effect code a compositor is built with: none when the image declares no effect, else
/// all of it (CompositeComp picks the declared set at run time).
inline constexpr int kFlagsAll = kFlagShade | kFlagGop | kFlagEt;
template <class Fn>
void with_flags(int flags, Fn&& fn) {
    if constexpr (!kEffectsBuilt) {
        (void)flags;
        fn(std::integral_constant<int, 0>{});
    } else if ((flags & kFlagsAll) == 0) {
        fn(std::integral_constant<int, 0>{});
    } else {
        fn(std::integral_constant<int, kFlagsAll>{});
    }
}

/// One dispatch per image: voxel type × classification × mode × effect set.
template <template <class> class CursorT>
void dispatch(const Job& job) {
    auto scalar = [&](auto tag) {
        using T = decltype(tag);
        const ScalarField<T> f{static_cast<const T*>(job.voxels)};
        using Cur = CursorT<ScalarField<T>>;
        if (job.s->mode == Mode::Composite && job.s->classification == Classification::Pre) {
            const RgbaField rf{job.rgba};
            using CurP = CursorT<RgbaField>;
            with_flags(job.flags, [&](auto fl) {
                cast_image<CurP, CompositeComp<Vec4, ScalarField<T>, decltype(fl)::value,
                                               CurP::kVariableStep, true>>(job, rf, f);
            });
            return;
        }
        switch (job.s->mode) {
            case Mode::Composite:
                with_flags(job.flags, [&](auto fl) {
                    cast_image<Cur, CompositeComp<float, ScalarField<T>, decltype(fl)::value,
                                                  Cur::kVariableStep, false>>(job, f, f);
                });
                break;
            case Mode::Mip:
                cast_image<Cur, ScalarComp<0>>(job, f, f);
                break;
            case Mode::Minip:
                cast_image<Cur, ScalarComp<1>>(job, f, f);
                break;
            case Mode::Average:
                cast_image<Cur, ScalarComp<2>>(job, f, f);
                break;
        }
    };
    if (job.type == core::VoxelType::Int16)
        scalar(std::int16_t{});
    else
        scalar(float{});
}

template <class F>
using PlaneBilinear = PlaneCursor<F, false>;
template <class F>
using PlanePaper = PlaneCursor<F, true>;
/// MIP, MinIP and average only (the `knots` step mode, which has no composite yet).
template <template <class> class CursorT>
void dispatch_scalar(const Job& job) {
    auto scalar = [&](auto tag) {
        using T = decltype(tag);
        const ScalarField<T> f{static_cast<const T*>(job.voxels)};
        using Cur = CursorT<ScalarField<T>>;
        switch (job.s->mode) {
            case Mode::Mip:
                cast_image<Cur, ScalarComp<0>>(job, f, f);
                break;
            case Mode::Minip:
                cast_image<Cur, ScalarComp<1>>(job, f, f);
                break;
            case Mode::Average:
                cast_image<Cur, ScalarComp<2>>(job, f, f);
                break;
            case Mode::Composite:
                break;  // refused by validate()
        }
    };
    if (job.type == core::VoxelType::Int16)
        scalar(std::int16_t{});
    else
        scalar(float{});
}

template <class F>
using KnotsBilinear = KnotCursor<F, false>;
template <class F>
using KnotsPaper = KnotCursor<F, true>;
template <class F>
using CrossingsBilinear = CrossingCursor<F, false>;
template <class F>
using CrossingsPaper = CrossingCursor<F, true>;

void render_trilinear(const Job& job);
void render_plane(const Job& job);
void render_crossings(const Job& job);
void render_knots(const Job& job);
void render_preintegrated(const Job& job);

}  // namespace planecast::render::detail
