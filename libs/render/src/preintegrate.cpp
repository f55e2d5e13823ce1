// SPDX-License-Identifier: Apache-2.0 — libs/render/src/preintegrate.cpp: the pre-integration
// table (prefix integrals of extinction and extinction-weighted colour), O(n) in the LUT size.
#include "preintegrate.hpp"

#include <cmath>
#include <limits>

namespace planecast::render::detail {

PreintTable build_preint_table(const std::vector<float>& rgba, int n, double hu_min,
                               double inv_step, double unit_inv) {
    auto at = [&](int i, int c) {
        return std::clamp(static_cast<double>(rgba[4 * static_cast<std::size_t>(i) + c]), 0.0, 1.0);
    };
    auto same = [&](int i, int j) {
        for (int c = 0; c < 4; ++c)
            if (at(i, c) != at(j, c)) return false;
        return true;
    };
    // The HU range where the TF varies: beyond it the end entries hold
    int i0 = 0, i1 = n - 1;
    while (i0 < n - 1 && same(i0, i0 + 1)) ++i0;
    while (i1 > i0 && same(i1, i1 - 1)) --i1;
    // One grid point more on each side, so that the end points carry the TF's end values (the
    // opacity-1 adjustment below may lower a point next to a change)
    i0 = std::max(i0 - 1, 0);
    const int m = std::max(i1 - i0 + 2, 2);
    auto entry = [&](int k) { return std::min(i0 + k, n - 1); };
    PreintTable t;
    t.h = 1.0 / inv_step;
    t.inv_h = inv_step;
    t.hu0 = hu_min + i0 * t.h;
    t.n = m;
    // Extinction per unit distance at each grid point, −ln(1 − α), opacity 1 as kTauMax
    std::vector<double> tau(static_cast<std::size_t>(m));
    for (int k = 0; k < m; ++k) {
        const double a = at(entry(k), 3);
        tau[k] = a >= 1.0 ? PreintTable::kTauMax : std::min(-std::log1p(-a), PreintTable::kTauMax);
    }
    // Where opacity reaches 1 within one grid interval, τ = −ln(1 − α) is log-singular there, and
    // a τ linear up to kTauMax would overstate that interval's integral by orders of magnitude:
    // within that interval only, the opaque end's τ is lowered so that the interval holds the
    // exact integral of −ln(1 − α) for α linear (mean 1 − ln u for 1 − α going from u to 0).
    t.v.assign(static_cast<std::size_t>(m), PreintTable::Entry{});
    auto fill = [&](float out[4], double tk, int k) {
        out[0] = static_cast<float>(tk * unit_inv);
        for (int c = 0; c < 3; ++c)
            out[1 + c] = static_cast<float>(tk * unit_inv * at(entry(k), c));
    };
    for (int k = 0; k < m; ++k) {
        PreintTable::Entry& e = t.v[static_cast<std::size_t>(k)];
        const int k1 = std::min(k + 1, m - 1);
        double ts = tau[k], te = tau[k1];
        const double a0 = at(entry(k), 3), a1 = at(entry(k1), 3);
        if ((a0 >= 1.0) != (a1 >= 1.0)) {
            const double u = 1.0 - std::min(a0, a1);
            const double open = a0 >= 1.0 ? te : ts;
            const double eff =
                std::min(std::max(2.0 * (1.0 - std::log(u)) - open, open), PreintTable::kTauMax);
            (a0 >= 1.0 ? ts : te) = eff;
        }
        fill(e.s, ts, k);
        fill(e.e, te, k1);
        if (k > 0) {
            const PreintTable::Entry& p = t.v[static_cast<std::size_t>(k - 1)];
            for (int c = 0; c < 4; ++c)
                e.i[c] = p.i[c] + 0.5 * t.h * (static_cast<double>(p.s[c]) + p.e[c]);
        }
    }
    float b[4], f[4];
    fill(b, tau[0], 0);
    fill(f, tau[m - 1], m - 1);
    for (int c = 0; c < 4; ++c) t.before[c] = b[c], t.after[c] = f[c];
    // Colour variation per interval (where τ is zero at one end the colour τ·c / τ is constant
    // across it, τ·c being zero there too) and its prefix over the grid points
    t.tv.assign(static_cast<std::size_t>(m), 0.0f);
    double run = 0;
    for (int k = 0; k + 1 < m; ++k) {
        const PreintTable::Entry& e = t.v[static_cast<std::size_t>(k)];
        double var = 0;
        if (e.s[0] > 0.0f && e.e[0] > 0.0f)
            for (int c = 1; c < 4; ++c)
                var = std::max(var, std::abs(static_cast<double>(e.e[c]) / e.e[0] -
                                             static_cast<double>(e.s[c]) / e.s[0]));
        run += var;
        // Rounded up so that a difference of two prefixes is not below the sum it stands for
        t.tv[static_cast<std::size_t>(k) + 1] =
            std::nextafter(static_cast<float>(run), std::numeric_limits<float>::infinity());
    }
    // The clear ends: grid intervals with no extinction at either end, from the first one up
    // (from the last one down), where also nothing comes before (after) the grid. The bounds
    // are rounded inwards to float, so a float value beyond one lies in the clear range.
    auto zero = [&](int k) { return t.v[k].s[0] == 0.0f && t.v[k].e[0] == 0.0f; };
    if (t.before[0] == 0.0) {
        int k = 0;
        while (k < m - 1 && zero(k)) ++k;  // intervals 0 .. k − 1 are clear
        const double lo = t.hu0 + k * t.h;
        float f32 = static_cast<float>(lo);
        if (static_cast<double>(f32) > lo) f32 = std::nextafter(f32, -INFINITY);
        t.clear_lo = f32;
    }
    if (t.after[0] == 0.0) {
        int k = m - 2;
        while (k >= 0 && zero(k)) --k;  // intervals k + 1 .. m − 2 are clear
        const double hi = t.hu0 + (k + 1) * t.h;
        float f32 = static_cast<float>(hi);
        if (static_cast<double>(f32) < hi) f32 = std::nextafter(f32, INFINITY);
        t.clear_hi = f32;
    }
    return t;
}

}  // namespace planecast::render::detail
