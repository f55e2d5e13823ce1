// SPDX-License-Identifier: Apache-2.0 — libs/phantom/src/model_tube.cpp: tubes along uniform
// Catmull–Rom splines with a linearly varying radius, and their signed distance.
#include <algorithm>
#include <cmath>

#include "model_node.hpp"

#include <planecast/core/error.hpp>
#include <planecast/phantom/model.hpp>
#include <planecast/phantom/phantom.hpp>

namespace planecast::phantom {

using core::Vec3;

Model::Id Model::tube(std::vector<Vec3> pts, std::vector<double> radii) {
    if (pts.size() < 2 || radii.size() != pts.size())
        throw Error(Errc::BadInput, "phantom model: a tube needs >= 2 points and one radius each");
    for (double r : radii)
        if (!(r > 0.0)) throw Error(Errc::BadInput, "phantom model: tube radii must be > 0");
    Spline s;
    const std::size_t n = pts.size();
    // Ends extended linearly, so evenly spaced collinear points give a straight, uniform tube.
    auto at = [&](std::ptrdiff_t i) -> Vec3 {
        if (i < 0) return 2.0 * pts[0] - pts[1];
        if (i >= std::ptrdiff_t(n)) return 2.0 * pts[n - 1] - pts[n - 2];
        return pts[std::size_t(i)];
    };
    Node node;
    node.op = Op::Tube;
    for (std::size_t i = 0; i + 1 < n; ++i) {
        const std::ptrdiff_t k = std::ptrdiff_t(i);
        const Vec3 p0 = at(k - 1), p1 = at(k), p2 = at(k + 1), p3 = at(k + 2);
        TubeSpan t;
        t.c0 = p1;
        t.c1 = 0.5 * (p2 - p0);
        t.c2 = 0.5 * (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3);
        t.c3 = 0.5 * (3.0 * p1 - p0 - 3.0 * p2 + p3);
        t.r0 = radii[i];
        t.r1 = radii[i + 1];
        // The span lies in the hull of its Bézier points.
        for (const Vec3& b : {p1, p1 + (p2 - p0) / 6.0, p2 - (p3 - p1) / 6.0, p2}) t.hull.add(b);
        node.box.add(t.hull.grown(std::max(t.r0, t.r1) + kEdgeHalfWidthMm));
        s.spans.push_back(t);
    }
    s.set_band(kEdgeHalfWidthMm);
    splines_.push_back(std::move(s));
    node.a = static_cast<Id>(splines_.size() - 1);
    return add(node);
}

namespace {

inline Vec3 curve(const TubeSpan& t, double u) noexcept {
    return t.c0 + u * (t.c1 + u * (t.c2 + u * t.c3));
}
inline Vec3 tangent(const TubeSpan& t, double u) noexcept {
    return t.c1 + u * (2.0 * t.c2 + u * 3.0 * t.c3);
}
inline Vec3 curvature(const TubeSpan& t, double u) noexcept {
    return 2.0 * t.c2 + (6.0 * u) * t.c3;
}

// Distance from p to the span's surface: the nearest centre-line point by Newton on
// g(u) = (C(u) − p)·C'(u), started at the best of 9 samples, minus the radius there.
double span_distance(const TubeSpan& t, Vec3 p) noexcept {
    double best_u = 0.0, best = 1e300;
    for (int i = 0; i <= 8; ++i) {
        const double u = i / 8.0;
        const Vec3 d = curve(t, u) - p;
        const double d2 = dot(d, d);
        if (d2 < best) {
            best = d2;
            best_u = u;
        }
    }
    double u = best_u;
    for (int iter = 0; iter < 5; ++iter) {
        const Vec3 d = curve(t, u) - p;
        const Vec3 c1 = tangent(t, u);
        const double g = dot(d, c1), gp = dot(c1, c1) + dot(d, curvature(t, u));
        if (!(gp > 0.0)) break;
        u = std::clamp(u - g / gp, 0.0, 1.0);
        const Vec3 e = curve(t, u) - p;
        const double e2 = dot(e, e);
        if (e2 < best) {
            best = e2;
            best_u = u;
        }
    }
    return std::sqrt(best) - (t.r0 + best_u * (t.r1 - t.r0));
}

}  // namespace

void Model::Spline::set_band(double b) noexcept {
    band = b;
    for (TubeSpan& t : spans) t.box = t.hull.grown(std::max(t.r0, t.r1) + b);
}

double tube_distance(const Model::Spline& s, Vec3 p) noexcept {
    double best = s.band;
    for (const TubeSpan& t : s.spans)
        if (t.box.contains(p)) best = std::min(best, span_distance(t, p));
    return best;
}

}  // namespace planecast::phantom
