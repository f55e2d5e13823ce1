// SPDX-License-Identifier: Apache-2.0 — libs/render/src/preintegrate.hpp: pre-integrated
// classification (SPEC §6, Engel, Kraus, Ertl 2001) in the 1-D antiderivative form: prefix
// integrals of the extinction τ and of τ·colour over HU, so that a linear segment of any length
// is composited with two table reads (one per end; the front one is the previous back one).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace planecast::render::detail {

/// Prefix integrals I(s) = {T, Kr, Kg, Kb}(s) = ∫ {τ, τ·r, τ·g, τ·b} ds over HU (τ per mm), on a
/// regular grid (the render LUT's) over the HU range where the TF varies, with {τ, τ·c} linear
/// within each grid interval (I exactly quadratic there) and constant beyond the ends (the TF
/// is constant there). Doubles for I: it grows to ~1e6 and a segment needs differences of it.
struct PreintTable {
    /// Grid point k: I at the point, and {τ, τ·c} at the start and at the end of interval k
    /// (the same as the points' values except next to an opacity-1 node, see the builder).
    struct Entry {
        double i[4];
        float s[4], e[4];
    };
    std::vector<Entry> v;
    double hu0 = 0, h = 1, inv_h = 1;
    int n = 2;
    double before[4]{}, after[4]{};  ///< {τ, τ·c} before the first / after the last point
    /// Opacity 1 (infinite extinction) is extinction kTauMax per unit distance: a segment
    /// longer than 0.017 unit distances is then opaque to float precision.
    static constexpr double kTauMax = 1000.0;
    /// A segment whose optical depth exceeds kMaxDepth is split (its values are linear, so a
    /// piece is again a segment): bounds the colour error of the 1-D form, which ignores
    /// attenuation within a segment (tested, docs/render.md).
    static constexpr double kMaxDepth = 0.1;

    [[gnu::always_inline]] void integral(double s, double out[4]) const noexcept {
        const double x = (s - hu0) * inv_h;
        if (!(x > 0.0)) {
            for (int c = 0; c < 4; ++c) out[c] = v[0].i[c] + (s - hu0) * before[c];
            return;
        }
        const double last = n - 1;
        if (x >= last) {
            const double dx = s - (hu0 + last * h);
            for (int c = 0; c < 4; ++c) out[c] = v[n - 1].i[c] + dx * after[c];
            return;
        }
        const auto k = static_cast<std::size_t>(x);
        const double f = x - static_cast<double>(k);
        const Entry& a = v[k];
        const double hf = h * f;
        for (int c = 0; c < 4; ++c)
            out[c] = a.i[c] + hf * (a.s[c] + 0.5 * f * (static_cast<double>(a.e[c]) - a.s[c]));
    }
    /// dI/ds at s: {τ, τ·c} (a segment whose two ends have the same value).
    void slope(double s, double out[4]) const noexcept {
        const double x = (s - hu0) * inv_h;
        if (!(x > 0.0) || x >= n - 1) {
            const double* e = x > 0.0 ? after : before;
            for (int c = 0; c < 4; ++c) out[c] = e[c];
            return;
        }
        const auto k = static_cast<std::size_t>(x);
        const double f = x - static_cast<double>(k);
        const Entry& a = v[k];
        for (int c = 0; c < 4; ++c) out[c] = a.s[c] + f * (static_cast<double>(a.e[c]) - a.s[c]);
    }
    std::size_t bytes() const noexcept {
        return v.size() * sizeof(Entry) + tv.size() * sizeof(float);
    }

    /// HU below clear_lo (above clear_hi) have no extinction, nor has any grid interval there:
    /// a segment with both ends there is transparent, known from its two float values before
    /// any table read (air and fat on every built-in TF). ±infinity when there is no such range.
    float clear_lo = -std::numeric_limits<float>::infinity();
    float clear_hi = std::numeric_limits<float>::infinity();
    [[gnu::always_inline]] bool clear(float sf, float sb) const noexcept {
        return std::max(sf, sb) < clear_lo || std::min(sf, sb) > clear_hi;
    }

    /// No extinction between sf and sb (equal τ integrals, ends not within 1e-4 grid intervals
    /// of each other): segment() would give opacity 0, so the caller can skip it before any
    /// division or exponential (the bulk of a ray's segments lies where the TF is transparent).
    [[gnu::always_inline]] bool transparent(double sf, const double If[4], double sb,
                                            const double Ib[4]) const noexcept {
        return If[0] == Ib[0] && std::abs(sb - sf) > 1e-4 * h;
    }

    /// The linear segment from value sf (integrals If) to sb (Ib), d mm long: out = {r, g, b}
    /// (colour, not premultiplied) and opacity. An optically thick segment (depth > kMaxDepth)
    /// is cut into pieces, front first (`split`), and stops once opaque: the colour error of the
    /// 1-D form is then that of thin pieces (tested). max_levels = 0 gives the plain 1-D form (a
    /// test hook). `stop` < 1: only the segment's front part up to opacity `stop` is wanted (the
    /// ray terminates early there): cutting ends once the pieces reach it, the result is that
    /// front part (opacity ≥ stop, its colour).
    [[gnu::always_inline]] void segment(double sf, const double If[4], double sb,
                                        const double Ib[4], double d, float out[4],
                                        int max_levels = kMaxLevels,
                                        double stop = kOpaque) const noexcept {
        if (max_levels <= 0) {
            double m[4], depth;
            moments(sf, If, sb, Ib, d, m, depth);
            piece(m, depth, out);
            return;
        }
        if (thin(static_cast<float>(sf), If, static_cast<float>(sb), Ib, static_cast<float>(d),
                 out))
            return;
        thick(sf, If, sb, Ib, d, max_levels, std::min(stop, kOpaque), out);
    }
    static constexpr int kMaxLevels = 16;
    static constexpr double kOpaque = 1.0 - 1e-7;
    /// A thick piece is composited whole when its colour error bound is below kColourTol times
    /// its opacity (whole(); tested against the quadrature).
    static constexpr double kColourTol = 1e-3;
    /// Prefix over the grid points of each interval's colour variation (largest over r, g, b;
    /// the colour τ·c / τ is monotone within an interval, {τ, τ·c} being linear there).
    std::vector<float> tv;

    /// The hot path of segment(): a thin segment (optical depth <= kMaxDepth, the bulk of a
    /// ray's visible segments) in float once the integral differences are taken in double (the
    /// integrals are large, their differences small), with a low-latency polynomial for the
    /// opacity. False, and `out` untouched, when the segment is thick: the caller then calls
    /// thick() (and computes its stop only then).
    [[gnu::always_inline]] bool thin(float sf, const double If[4], float sb, const double Ib[4],
                                     float d, float out[4]) const noexcept {
        const float ds = sb - sf;
        float m[4], depth;
        if (std::abs(ds) > 1e-4f * static_cast<float>(h)) {
            for (int c = 0; c < 4; ++c) m[c] = static_cast<float>(Ib[c] - If[c]);
            depth = m[0] * (d / ds);
        } else {
            double sl[4];
            slope(0.5 * (static_cast<double>(sf) + sb), sl);
            for (int c = 0; c < 4; ++c) m[c] = static_cast<float>(sl[c]);
            depth = m[0] * d;
        }
        if (depth > static_cast<float>(kMaxDepth)) return false;
        out[3] = absorb_thin(std::max(depth, 0.0f));
        const float inv = m[0] != 0.0f ? 1.0f / m[0] : 0.0f;
        for (int c = 0; c < 3; ++c) out[c] = std::clamp(m[c + 1] * inv, 0.0f, 1.0f);
        return true;
    }

    /// A thick segment, out of line (few per ray: the ones where the ray becomes opaque).
    [[gnu::noinline]] void thick(double sf, const double If[4], double sb, const double Ib[4],
                                 double d, int max_levels, double stop,
                                 float out[4]) const noexcept {
        double acc = 0, col[3] = {0, 0, 0};
        split(sf, If, sb, Ib, d, max_levels, stop, acc, col);
        out[3] = static_cast<float>(acc);
        const double inv = acc > 0.0 ? 1.0 / acc : 0.0;
        for (int c = 0; c < 3; ++c) out[c] = static_cast<float>(std::min(col[c] * inv, 1.0));
    }

private:
    /// 1 − exp(−x) for 0 <= x <= kMaxDepth in float: x·(1 − x/2 + x²/6 − x³/24 + x⁴/120)
    /// (truncation x⁶/720 <= 1.4e-9, below float's rounding of the result), evaluated in
    /// Estrin's form (three dependent multiply-adds instead of five).
    [[gnu::always_inline]] static float absorb_thin(float x) noexcept {
        const float x2 = x * x;
        const float lo = 1.0f - 0.5f * x;
        const float hi = (1.0f / 6.0f - x * (1.0f / 24.0f)) + x2 * (1.0f / 120.0f);
        return x * (lo + x2 * hi);
    }
    /// Front-to-back over the halves of [sa, sb] (d mm) into acc / col (premultiplied), halving
    /// while a piece is thick, until acc reaches `stop`.
    void split(double sa, const double Ia[4], double sb, const double Ib[4], double d, int levels,
               double stop, double& acc, double col[3]) const noexcept {
        double m[4], depth;
        moments(sa, Ia, sb, Ib, d, m, depth);
        if (levels <= 0 || std::abs(sb - sa) <= h || whole(sa, sb, depth, acc, stop)) {
            float e[4];
            piece(m, depth, e);
            const double w = (1.0 - acc) * e[3];
            for (int c = 0; c < 3; ++c) col[c] += w * e[c];
            acc += w;
            return;
        }
        const double sm = 0.5 * (sa + sb);
        double im[4];
        integral(sm, im);
        split(sa, Ia, sm, im, 0.5 * d, levels - 1, stop, acc, col);
        if (acc < stop) split(sm, im, sb, Ib, 0.5 * d, levels - 1, stop, acc, col);
    }
    /// Can the piece [sa, sb] of optical depth `depth` be composited whole (the 1-D form: exact
    /// opacity, the τ-weighted mean colour)? Yes when thin (depth <= kMaxDepth), or when its
    /// colour varies so little that the 1-D form's colour error is below kColourTol times its
    /// opacity: with u the optical depth along the piece and D its total, the exact colour is
    /// ∫ c(u) D e^(−Du) du and the 1-D form ∫ c(u) α du; their difference is at most the colour's
    /// total variation TV over the piece times spread(D) = ∫ |D e^(−Du) − α| du / 2
    /// = 1 − r (1 − ln r) with r = α / D (≈ D² / 8 for small D, → 1 for large D). Summed over
    /// a ray the accepted pieces then err by at most kColourTol per channel (Σ T·α <= 1). A piece
    /// within which the ray stops (acc reaches `stop`) must have TV <= kColourTol, since any
    /// front part of it takes the whole piece's colour.
    bool whole(double sa, double sb, double depth, double acc, double stop) const noexcept {
        if (!(depth > kMaxDepth)) return true;
        const double var = colour_tv(sa, sb);
        if (!(var > 0.0)) return true;
        // No transcendental: α <= min(D, 1) for the stop test (a wrong "crosses" only asks
        // more), α >= D / (1 + D) and spread(D) <= min(D² / 8, 1) (numerically: spread / (D²/8)
        // peaks at 0.995) for the bound
        if (stop < kOpaque && acc + (1.0 - acc) * std::min(depth, 1.0) >= stop)
            return var <= kColourTol;
        return var * std::min(0.125 * depth * depth, 1.0) * (1.0 + depth) <= kColourTol * depth;
    }
    /// An upper bound of the total variation of the colour (largest over r, g, b) between sa
    /// and sb: the prefix tv over the grid points that enclose both (the colour is constant
    /// beyond the grid).
    double colour_tv(double sa, double sb) const noexcept {
        const double lo = (std::min(sa, sb) - hu0) * inv_h, hi = (std::max(sa, sb) - hu0) * inv_h;
        const double last = n - 1;
        const auto k0 = static_cast<std::size_t>(std::clamp(std::floor(lo), 0.0, last));
        const auto k1 = static_cast<std::size_t>(std::clamp(std::ceil(hi), 0.0, last));
        return static_cast<double>(tv[k1]) - tv[k0];
    }
    /// {τ, τ·c} over the segment [sf, sb] up to a common positive factor (m[c + 1] / m[0] is the
    /// τ-weighted mean colour) and the segment's optical depth (d mm long): the integral
    /// differences themselves (no division by sb − sf for the colour), or the slope where the
    /// ends (nearly) coincide.
    [[gnu::always_inline]] void moments(double sf, const double If[4], double sb,
                                        const double Ib[4], double d, double m[4],
                                        double& depth) const noexcept {
        const double ds = sb - sf;
        if (std::abs(ds) > 1e-4 * h) {
            for (int c = 0; c < 4; ++c) m[c] = Ib[c] - If[c];
            depth = m[0] * (d / ds);
        } else {
            slope(0.5 * (sf + sb), m);
            depth = m[0] * d;
        }
    }
    /// 1 − exp(−x) for x ≥ 0: the Taylor polynomial for a thin piece (x ≤ kMaxDepth: truncation
    /// below 2e-11, far below float), expm1 otherwise.
    [[gnu::always_inline]] static double absorb(double x) noexcept {
        if (x <= kMaxDepth)
            return x * (1.0 -
                        x * (1.0 / 2 - x * (1.0 / 6 - x * (1.0 / 24 - x * (1.0 / 120 - x / 720)))));
        return -std::expm1(-x);
    }
    /// Opacity exact for the piece's length; colour its τ-weighted mean (exact when the
    /// piece's own attenuation is negligible).
    [[gnu::always_inline]] static void piece(const double m[4], double depth,
                                             float out[4]) noexcept {
        out[3] = static_cast<float>(absorb(std::max(depth, 0.0)));
        const double inv = m[0] != 0.0 ? 1.0 / m[0] : 0.0;
        for (int c = 0; c < 3; ++c)
            out[c] = static_cast<float>(std::clamp(m[c + 1] * inv, 0.0, 1.0));
    }
};

/// Builds the table from the render LUT (n entries of {r, g, b, opacity per unit distance} at
/// hu_min + i / inv_step): the same TF post-classification uses. Constant ends are trimmed.
PreintTable build_preint_table(const std::vector<float>& rgba, int n, double hu_min,
                               double inv_step, double unit_inv);

}  // namespace planecast::render::detail
