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
    // MIP/MinIP skipping: the macro cells' min/max HU, widened by `reach` · (max − min) for an
    // interpolation that extrapolates (the paper's 3-vertex formula reaches 2·max − min)
    const float* cmin = nullptr;
    const float* cmax = nullptr;
    float reach = 0.0f;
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

/// Knot and crossing MIP/MinIP of an int16 volume with the AVX2 kernels and no skipping: rays
/// go in packets of 8 neighbouring pixels of a row.
template <class Cursor, class Comp, class F>
inline constexpr bool kPacketed = [] {
    if constexpr (requires(Cursor & c, Comp & m) { c.packet_begin(m); })
        return fold_kind<Comp>() >= 0 && kIsInt16Field<F> && PLANECAST_RENDER_X86;
    else
        return false;
}();

#if PLANECAST_RENDER_X86
/// The packet loops' frame: tiles in parallel, each row of a tile in packets of up to 8 pixels,
/// `packet(xp, y, lanes, samples, hits)` for each; the tile's sample and hit counts go to the job.
template <class Packet>
void for_each_packet(const Job& job, Packet&& packet) {
    const std::int64_t tiles = static_cast<std::int64_t>(job.tiles_x) * job.tiles_y;
    core::parallel_for(tiles, job.s->threads, [&](std::int64_t t) {
        const int tx = static_cast<int>(t % job.tiles_x), ty = static_cast<int>(t / job.tiles_x);
        const int x0 = tx * job.tile, y0 = ty * job.tile;
        const int x1 = std::min(x0 + job.tile, job.width), y1 = std::min(y0 + job.tile, job.height);
        std::int64_t samples = 0, hits = 0;
        for (int y = y0; y < y1; ++y)
            for (int xp = x0; xp < x1; xp += 8) packet(xp, y, std::min(8, x1 - xp), samples, hits);
        (*job.tile_samples)[static_cast<std::size_t>(t)] = samples;
        (*job.tile_hits)[static_cast<std::size_t>(t)] = hits;
    });
}

/// A packet lane's ray: its setup and frame (jittered when the scene asks), or none if it misses.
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

/// A packet's pixels (a lane without a ray is background) and its sample count.
template <class Comp>
void put_packet(const Job& job, std::optional<Comp> (&comp)[8], int xp, int y, int lanes,
                std::int64_t& samples) {
    for (int l = 0; l < lanes; ++l) {
        float px[4] = {0, 0, 0, 0};
        if (comp[l]) {
            comp[l]->finish(px);
            samples += comp[l]->count;
        }
        put_pixel(job, xp + l, y, px);
    }
}
#endif

#if PLANECAST_RENDER_X86
/// The image loop of kPacketed: per packet, each ray's segment ends (and any ray whose family
/// differs from the packet's first) one by one, the interior knots of the others by one
/// packet_fold_i16, eight rays a plane at a time. Every ray folds the same values as alone.
template <class Cursor, class Comp, class F, class GF>
void cast_packets(const Job& job, const F& field, const GF& gfield) {
    const RenderSettings& s = *job.s;
    constexpr int kKind = fold_kind<Comp>();
    const std::int64_t n_vox = std::int64_t{job.grid.ext[0]} * job.grid.ext[1] * job.grid.ext[2];
    for_each_packet(job, [&](int xp, int y, int lanes, std::int64_t& samples, std::int64_t& hits) {
        std::optional<Cursor> cur[8];
        std::optional<Comp> comp[8];
        int cnt[8] = {0, 0, 0, 0, 0, 0, 0, 0};
        simd::PacketParams q;
        q.n_vox = n_vox;
        int family = -1, kmin = std::numeric_limits<int>::max(), kmax = -1;
        for (int l = 0; l < 8; ++l) q.klo[l] = 1, q.khi[l] = 0;
        for (int l = 0; l < lanes; ++l) {
            const auto lr = lane_ray(job, xp + l, y);
            if (!lr) continue;
            ++hits;
            const core::Ray& r = lr->r;
            const RaySetup& rs = lr->rs;
            const RayFrame& fr = lr->fr;
            cur[l].emplace(field, job.grid, rs, fr, job.step, s.plane_family);
            comp[l].emplace(job, gfield, fr, r);
            cnt[l] = cur[l]->packet_begin(*comp[l]);
            if (cnt[l] < 0) {
                cur[l]->run(0.0f, fr.tau_end, *comp[l]);
                cnt[l] = 0;
            }
            if (cnt[l] == 0) continue;
            const auto& line = cur[l]->line();
            const int k0 = cur[l]->first();
            const int k1 = k0 + cur[l]->dir() * (cnt[l] - 1);
            int lo = std::min(k0, k1), hi = std::max(k0, k1);
            if (family < 0) family = line.axis();
            if (line.axis() == family) {
                // x normal: the kernel reads voxel pairs (x, x + 1), so x <= E_x − 2
                const int cap = family == 0 ? (job.grid.ext[0] - 2) / line.plane_of(1) : hi;
                if (hi > cap) {
                    const int from = std::max(lo, cap + 1);
                    comp[l]->m = line.template fold<kKind>(from, 1, hi - from + 1, comp[l]->m);
                    hi = cap;
                }
                if (lo <= hi) {
                    line.lane(q, l);
                    q.klo[l] = lo, q.khi[l] = hi;
                    kmin = std::min(kmin, lo), kmax = std::max(kmax, hi);
                }
            } else {  // another family than the packet's: alone
                comp[l]->m = line.template fold<kKind>(lo, 1, hi - lo + 1, comp[l]->m);
            }
            comp[l]->count += cnt[l];
        }
        if (kmin <= kmax) {
            alignas(32) float m[8];
            for (int l = 0; l < 8; ++l) m[l] = comp[l] ? comp[l]->m : 0.0f;
            constexpr bool kPaper = !std::is_same_v<Cursor, KnotCursor<F, false>> &&
                                    !std::is_same_v<Cursor, CrossingCursor<F, false>>;
            if constexpr (kPaper)
                simd::packet_fold_i16<true, kKind>(field.p, q, kmin, kmax, m);
            else
                simd::packet_fold_i16<false, kKind>(field.p, q, kmin, kmax, m);
            for (int l = 0; l < lanes; ++l)
                if (comp[l] && q.klo[l] <= q.khi[l]) comp[l]->m = m[l];
        }
        put_packet(job, comp, xp, y, lanes, samples);
    });
}
#endif

#if PLANECAST_RENDER_X86
/// Trilinear MIP/MinIP of an int16 volume, AVX2, no skipping: packets of 8 neighbouring pixels
/// of a row, the 8 rays' samples of one step computed together (tri_packet_fold_i16); every ray
/// folds the same samples, with the same values, as alone.
template <class F, class Comp, class GF>
void cast_tri_packets(const Job& job, const F& field, const GF& gfield) {
    const RenderSettings& s = *job.s;
    constexpr int kKind = fold_kind<Comp>();
    const std::int64_t n_vox = std::int64_t{job.grid.ext[0]} * job.grid.ext[1] * job.grid.ext[2];
    for_each_packet(job, [&](int xp, int y, int lanes, std::int64_t& samples, std::int64_t& hits) {
        std::optional<Comp> comp[8];
        simd::TriPacket q;
        q.n_vox = n_vox;
        int smax = 0;
        for (int l = 0; l < lanes; ++l) {
            const auto lr = lane_ray(job, xp + l, y);
            if (!lr) continue;
            ++hits;
            const core::Ray& r = lr->r;
            const RaySetup& rs = lr->rs;
            const RayFrame& fr = lr->fr;
            const TrilinearCursor<F> cur(field, job.grid, rs, fr, job.step, s.plane_family);
            comp[l].emplace(job, gfield, fr, r);
            q.count[l] = cur.packet_lane(q, l);
            comp[l]->count += q.count[l];
            smax = std::max(smax, q.count[l]);
        }
        if (smax > 0) {
            alignas(32) float m[8];
            for (int l = 0; l < 8; ++l) m[l] = comp[l] ? comp[l]->m : 0.0f;
            simd::tri_packet_fold_i16<kKind>(field.p, q, smax, m);
            for (int l = 0; l < lanes; ++l)
                if (comp[l]) comp[l]->m = m[l];
        }
        put_packet(job, comp, xp, y, lanes, samples);
    });
}
#endif

/// The image loop: tiles in parallel, each pixel independent of the others and of the thread
/// that renders it (bit-identical for any thread count).
template <class Cursor, class Comp, class F, class GF>
void cast_image(const Job& job, const F& field, const GF& gfield) {
#if PLANECAST_RENDER_X86
    if constexpr (std::is_same_v<Cursor, TrilinearCursor<F>> && fold_kind<Comp>() >= 0 &&
                  kIsInt16Field<F>) {
        if (job.grid.simd && !(kEffectsBuilt && job.ess)) {
            cast_tri_packets<F, Comp>(job, field, gfield);
            return;
        }
    }
    if constexpr (kPacketed<Cursor, Comp, F>) {
        if (job.grid.simd && !(kEffectsBuilt && job.ess)) {
            cast_packets<Cursor, Comp>(job, field, gfield);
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
                const core::Ray r = job.rays->ray(x, y);
                const RaySetup rs = setup_ray(job.grid, job.p2i, r, s.effects);
                float px[4] = {0, 0, 0, 0};
                if (rs.hit) {
                    ++hits;
                    const float off = kEffectsBuilt && s.effects.jitter_seed
                                          ? jitter01(*s.effects.jitter_seed, x, y) * job.step
                                          : 0.0f;
                    const RayFrame fr = make_frame(job.grid, rs, off);
                    Cursor cur(field, job.grid, rs, fr, job.step, s.plane_family);
                    Comp comp(job, gfield, fr, r);
                    auto sample = [&](float a, float b) { return cur.run(a, b, comp); };
                    if constexpr (Comp::kExtremum) {
                        if (kEffectsBuilt && job.ess) {
                            const float* lo = job.cmin;
                            const float* hi = job.cmax;
                            const float k = job.reach;
                            occupied_runs<true>(
                                job, rs, fr, cur.margin(),
                                [&](std::int64_t c) {
                                    const float w = k * (hi[c] - lo[c]);
                                    return comp.needs(lo[c] - w, hi[c] + w);
                                },
                                sample);
                        } else {
                            cur.run(0.0f, fr.tau_end, comp);
                        }
                    } else if (kEffectsBuilt && job.ess) {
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
