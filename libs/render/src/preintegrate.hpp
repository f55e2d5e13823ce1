// SPDX-License-Identifier: Apache-2.0 — libs/render/src/preintegrate.hpp: pre-integrated
// classification (SPEC §6, Engel, Kraus, Ertl 2001) in the 1-D antiderivative form: prefix
// integrals of the extinction τ and of τ·colour over HU, so that a linear segment of any length
// is composited with two table reads (one per end; the front one is the previous back one).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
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
    std::size_t bytes() const noexcept { return v.size() * sizeof(Entry); }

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
        double m[4], depth;
        moments(sf, If, sb, Ib, d, m, depth);
        if (!(depth > kMaxDepth) || max_levels <= 0) {
            piece(m, depth, out);
            return;
        }
        thick(sf, If, sb, Ib, d, max_levels, std::min(stop, kOpaque), out);
    }
    static constexpr int kMaxLevels = 16;
    static constexpr double kOpaque = 1.0 - 1e-7;

private:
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
    /// Front-to-back over the halves of [sa, sb] (d mm) into acc / col (premultiplied), halving
    /// while a piece is thick, until acc reaches `stop`.
    void split(double sa, const double Ia[4], double sb, const double Ib[4], double d, int levels,
               double stop, double& acc, double col[3]) const noexcept {
        double m[4], depth;
        moments(sa, Ia, sb, Ib, d, m, depth);
        if (!(depth > kMaxDepth) || levels <= 0 || std::abs(sb - sa) <= h) {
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
