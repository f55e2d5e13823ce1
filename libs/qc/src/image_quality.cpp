// SPDX-License-Identifier: Apache-2.0 — libs/qc/src/image_quality.cpp: region placement, noise,
// HU checks, FOV truncation, metal and table position (the NPS is in nps.cpp).
#include <algorithm>
#include <cmath>
#include <sstream>

#include <planecast/qc/image_quality.hpp>

namespace planecast::qc {
namespace {

struct Plane {
    const core::Volume& v;
    const BodyMask& m;
    std::int64_t k, nx, ny;
    bool in(std::int64_t i, std::int64_t j) const { return m.inside[v.linear_index(i, j, k)] != 0; }
};

// Statistics of a square (HU), with the fraction inside [lo, hi] and the body-mask count
struct SquareStats {
    double mean = 0, sd = 0, in_window = 0, clipped = 0;
    std::int64_t n = 0, body = 0;
};
SquareStats square(const Plane& p, std::int64_t i0, std::int64_t j0, std::int64_t s, double lo,
                   double hi, double vmin) {
    SquareStats r;
    double sum = 0, sq = 0;
    for (std::int64_t j = j0; j < j0 + s; ++j)
        for (std::int64_t i = i0; i < i0 + s; ++i) {
            const double x = p.v.at(i, j, p.k);
            sum += x, sq += x * x, ++r.n;
            r.body += p.in(i, j);
            r.in_window += x >= lo && x <= hi;
            r.clipped += x <= vmin;
        }
    r.mean = sum / static_cast<double>(r.n);
    r.sd = std::sqrt(std::max(0.0, (sq - sum * r.mean) / static_cast<double>(r.n - 1)));
    r.in_window /= static_cast<double>(r.n);
    r.clipped /= static_cast<double>(r.n);
    return r;
}

// The square nearest the body's centre that passes `ok` (stride half a square)
std::optional<Roi> place(const Plane& p, std::int64_t s, double ci, double cj, const char* name,
                         const auto& ok) {
    std::optional<Roi> best;
    double best_d = 1e300;
    for (std::int64_t j0 = 0; j0 + s <= p.ny; j0 += std::max<std::int64_t>(1, s / 2))
        for (std::int64_t i0 = 0; i0 + s <= p.nx; i0 += std::max<std::int64_t>(1, s / 2)) {
            const double d = std::hypot(i0 + s / 2.0 - ci, j0 + s / 2.0 - cj);
            if (d >= best_d) continue;
            SquareStats st;
            if (!ok(i0, j0, st)) continue;
            best_d = d;
            best = Roi{name, i0, j0, p.k, s, st.mean, st.sd, st.n, st.clipped};
        }
    return best;
}

double vmin_of(const core::Volume& v) {
    double m = 1e300;
    const auto& e = v.geometry().extent;
    for (std::int64_t k = 0; k < e[2]; k += std::max<std::int64_t>(1, e[2] / 8))
        for (std::int64_t j = 0; j < e[1]; j += 4)
            for (std::int64_t i = 0; i < e[0]; i += 4) m = std::min(m, v.at(i, j, k));
    return m;
}

void fov_and_metal(const core::Volume& v, const BodyMask& m, const QualityOptions& o,
                   ImageQuality& q) {
    const auto& g = v.geometry();
    const auto& e = g.extent;
    const double cx = (e[0] - 1) / 2.0, cy = (e[1] - 1) / 2.0;
    const double r = std::min(e[0], e[1]) / 2.0;
    std::int64_t band = 0, covered = 0, metal = 0;
    for (std::int64_t k = 0; k < e[2]; ++k)
        for (std::int64_t j = 0; j < e[1]; ++j)
            for (std::int64_t i = 0; i < e[0]; ++i) {
                const bool body = m.inside[v.linear_index(i, j, k)] != 0;
                const double d = std::hypot(i - cx, j - cy);
                if (d <= r && d > r - 3.0) ++band, covered += body;
                metal += body && v.at(i, j, k) > o.metal_hu;
            }
    q.truncation_fraction = band ? static_cast<double>(covered) / static_cast<double>(band) : 0.0;
    q.truncated = q.truncation_fraction > 0.02;
    q.metal_mm3 = static_cast<double>(metal) * g.spacing.x * g.spacing.y * g.spacing.z;
    q.metal = q.metal_mm3 >= o.metal_min_mm3;
}

// The removed (above air, not body) structure's densest row posterior to the body
void table(const core::Volume& v, const BodyMask& m, ImageQuality& q) {
    const auto& g = v.geometry();
    const auto& e = g.extent;
    std::vector<std::int64_t> rows(static_cast<std::size_t>(e[1]), 0);
    std::int64_t body_max_j = -1;
    for (std::int64_t k = 0; k < e[2]; ++k)
        for (std::int64_t j = 0; j < e[1]; ++j)
            for (std::int64_t i = 0; i < e[0]; ++i) {
                const bool body = m.inside[v.linear_index(i, j, k)] != 0;
                if (body) body_max_j = std::max(body_max_j, j);
                rows[j] += !body && v.at(i, j, k) > -500.0;
            }
    std::int64_t best = -1;
    for (std::int64_t j = std::max<std::int64_t>(0, body_max_j - e[1] / 4); j < e[1]; ++j)
        if (rows[j] > 0 && (best < 0 || rows[j] > rows[best])) best = j;
    if (best < 0) {
        q.notes.push_back("table: no structure outside the body found in the field of view");
        return;
    }
    const core::Vec3 p = g.index_to_patient().apply({0.0, static_cast<double>(best), 0.0});
    q.table_y_mm = p.y;
    q.table_gap_mm = (best - body_max_j) * g.spacing.y;
}

}  // namespace

void draw_thumbnail(const core::Volume& v, const BodyMask& m, std::int64_t k, bool head,
                    ImageQuality& q);

ImageQuality measure_quality(const core::Volume& v, const BodyMask& m, const QualityOptions& o) {
    ImageQuality q;
    const auto& g = v.geometry();
    const auto& e = g.extent;
    // The axial plane with the most body
    std::int64_t kbest = e[2] / 2, most = -1;
    double ci = 0, cj = 0;
    for (std::int64_t k = 0; k < e[2]; ++k) {
        std::int64_t n = 0;
        for (std::int64_t r = 0; r < e[0] * e[1]; ++r) n += m.inside[k * e[0] * e[1] + r];
        if (n > most) most = n, kbest = k;
    }
    const Plane p{v, m, kbest, e[0], e[1]};
    std::int64_t n = 0;
    for (std::int64_t j = 0; j < e[1]; ++j)
        for (std::int64_t i = 0; i < e[0]; ++i)
            if (p.in(i, j)) ci += i, cj += j, ++n;
    if (n == 0) {
        q.notes.push_back("no body found: no regions placed");
        return q;
    }
    ci /= n, cj /= n;
    const auto s = std::max<std::int64_t>(8, std::lround(o.roi_mm / g.spacing.x));
    const double vmin = vmin_of(v);
    const auto air = place(p, s, ci, cj, "air", [&](std::int64_t i0, std::int64_t j0, auto& st) {
        // No body within a quarter square of it
        const std::int64_t mg = s / 4;
        const std::int64_t a = std::max<std::int64_t>(0, i0 - mg),
                           b = std::max<std::int64_t>(0, j0 - mg);
        const std::int64_t span =
            std::min(std::min(e[0], i0 + s + mg) - a, std::min(e[1], j0 + s + mg) - b);
        if (square(p, a, b, span, -1e9, 1e9, vmin).body > 0) return false;
        st = square(p, i0, j0, s, -1100, -900, vmin);
        return st.in_window > 0.95 && st.clipped < 0.5 && st.sd > 0.0;
    });
    // Placement windows, wider than the check ranges so that an offset value is still measured
    const double lo = o.head ? -10.0 : -200.0, hi = o.head ? 90.0 : 0.0;
    const char* tissue = o.head ? "brain" : "fat";
    const auto tis = place(p, s, ci, cj, tissue, [&](std::int64_t i0, std::int64_t j0, auto& st) {
        st = square(p, i0, j0, s, lo, hi, vmin);
        return st.body == st.n && st.in_window > 0.95;
    });
    if (air)
        q.rois.push_back(*air);
    else
        q.notes.push_back("air: no region outside the body inside the field of view");
    if (tis)
        q.rois.push_back(*tis);
    else
        q.notes.push_back(std::string(tissue) + ": no homogeneous region found");
    // Stated ranges (docs/report.md): air -1010..-970, brain 20..45, fat -130..-70 HU
    const auto check = [&](const Roi& r, double low, double high) {
        q.checks.push_back({r.name, r.mean, low, high, r.mean >= low && r.mean <= high});
    };
    if (air) check(*air, -1010.0, -970.0);
    if (tis) check(*tis, o.head ? 20.0 : -130.0, o.head ? 45.0 : -70.0);
    // NPS: the tissue region's position (else the air region's, said so) on up to 7 planes
    // where it stays homogeneous and on the same side of the body outline
    const std::optional<Roi>& src = tis ? tis : air;
    // The patch must fit the region and the plane (a region is ≥ 8 voxels, a patch 16 or 32)
    if (src && src->size >= 16 && src->i0 + 16 <= e[0] && src->j0 + 16 <= e[1]) {
        const bool in_body = src->name != "air";
        const double wlo = in_body ? lo : -1100.0, whi = in_body ? hi : -900.0;
        const int npx = src->size >= 32 && src->i0 + 32 <= e[0] && src->j0 + 32 <= e[1] ? 32 : 16;
        std::vector<std::vector<double>> patches;
        for (std::int64_t k = std::max<std::int64_t>(0, kbest - 3);
             k <= std::min(e[2] - 1, kbest + 3); ++k) {
            const Plane pk{v, m, k, e[0], e[1]};
            const SquareStats st = square(pk, src->i0, src->j0, npx, wlo, whi, vmin);
            if (st.body != (in_body ? st.n : 0) || st.in_window < 0.95) continue;
            std::vector<double> patch;
            for (std::int64_t j = src->j0; j < src->j0 + npx; ++j)
                for (std::int64_t i = src->i0; i < src->i0 + npx; ++i)
                    patch.push_back(v.at(i, j, k));
            patches.push_back(std::move(patch));
        }
        if (!patches.empty()) {
            const auto nps = radial_nps(patches, npx, g.spacing.x);
            double num = 0, den = 0, peak = 0;
            for (const auto& [f, val] : nps) {
                num += f * val, den += val;
                if (val > peak) peak = val, q.nps_peak_per_mm = f;
            }
            if (den > 0) q.nps_mean_per_mm = num / den;
            std::ostringstream d;
            d << src->name << " region, " << patches.size() << " planes of " << npx << " x " << npx;
            q.nps_region = d.str();
        }
    }
    fov_and_metal(v, m, o, q);
    table(v, m, q);
    draw_thumbnail(v, m, kbest, o.head, q);
    return q;
}

}  // namespace planecast::qc
