// SPDX-License-Identifier: Apache-2.0 — libs/bench/src/speedup.cpp: time at equal error along
// measured error-against-time curves, interpolated in log-log.
#include <algorithm>
#include <cmath>
#include <limits>

#include <planecast/bench/speedup.hpp>

namespace planecast::bench {
namespace {

constexpr double kFloor = 1e-12;

double clamp_error(double e) { return std::max(e, kFloor); }

// Fastest time one curve reaches `error` and where: measured points first, then segment crossings
std::optional<std::pair<double, std::string>> curve_time(const Curve& c, double error) {
    std::optional<std::pair<double, std::string>> best;
    auto offer = [&](double t, const std::string& at) {
        if (std::isfinite(t) && t > 0.0 && (!best || t < best->first)) best = {t, at};
    };
    const double le = std::log(clamp_error(error));
    for (const CurvePoint& p : c.points)
        if (clamp_error(p.error) <= clamp_error(error)) offer(p.seconds, p.step);
    for (std::size_t i = 0; i + 1 < c.points.size(); ++i) {
        const CurvePoint& a = c.points[i];
        const CurvePoint& b = c.points[i + 1];
        const double la = std::log(clamp_error(a.error)), lb = std::log(clamp_error(b.error));
        if (la == lb || le < std::min(la, lb) || le > std::max(la, lb)) continue;
        // Interpolate log time linearly in log error between the two measured points
        const double f = (le - la) / (lb - la);
        offer(std::exp(std::log(a.seconds) + f * (std::log(b.seconds) - std::log(a.seconds))),
              a.step.empty() && b.step.empty() ? std::string() : a.step + "-" + b.step);
    }
    return best;
}

std::pair<double, double> error_range(std::span<const Curve> g) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const Curve& c : g)
        for (const CurvePoint& p : c.points) {
            lo = std::min(lo, clamp_error(p.error));
            hi = std::max(hi, clamp_error(p.error));
        }
    return {lo, hi};
}

}  // namespace

std::optional<TimeAtError> time_at_error(std::span<const Curve> group, double error) {
    std::optional<TimeAtError> best;
    for (const Curve& c : group) {
        const auto t = curve_time(c, error);
        if (t && (!best || t->first < best->seconds))
            best = TimeAtError{t->first, c.label, t->second};
    }
    return best;
}

std::vector<double> common_error_levels(std::span<const Curve> a, std::span<const Curve> b,
                                        int levels) {
    const auto [alo, ahi] = error_range(a);
    const auto [blo, bhi] = error_range(b);
    const double lo = std::max(alo, blo), hi = std::min(ahi, bhi);
    std::vector<double> out;
    if (!(lo <= hi) || levels < 1) return out;
    if (levels == 1 || lo == hi) return {lo};
    for (int i = 0; i < levels; ++i) {
        const double f = static_cast<double>(i) / (levels - 1);
        out.push_back(std::exp(std::log(hi) + f * (std::log(lo) - std::log(hi))));
    }
    out.front() = hi;  // exact ends: no rounding pushes a level out of a curve's range
    out.back() = lo;
    return out;
}

std::vector<SpeedupRow> equal_error_speedup(std::span<const Curve> trilinear,
                                            std::span<const Curve> plane,
                                            std::span<const double> levels) {
    std::vector<SpeedupRow> rows;
    for (const double e : levels) {
        const auto t = time_at_error(trilinear, e);
        const auto p = time_at_error(plane, e);
        if (!t || !p) continue;
        rows.push_back({e, *t, *p, t->seconds / p->seconds});
    }
    return rows;
}

}  // namespace planecast::bench
