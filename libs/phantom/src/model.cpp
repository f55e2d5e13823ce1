// SPDX-License-Identifier: Apache-2.0 — libs/phantom/src/model.cpp: the analytic primitives of
// planecast::phantom::Model, their signed distances and bounds, CSG and smooth blends.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "model_node.hpp"

#include <planecast/core/check.hpp>
#include <planecast/core/error.hpp>
#include <planecast/phantom/model.hpp>
#include <planecast/phantom/phantom.hpp>

namespace planecast::phantom {

using core::Mat3;
using core::Vec3;

void Aabb::add(Vec3 p) noexcept {
    for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], p[k]);
        hi[k] = std::max(hi[k], p[k]);
    }
}
void Aabb::add(const Aabb& b) noexcept {
    add(b.lo);
    add(b.hi);
}
Aabb Aabb::grown(double mm) const noexcept {
    return {lo - Vec3{mm, mm, mm}, hi + Vec3{mm, mm, mm}};
}

double edge_weight(double d) noexcept {
    const double t = std::clamp((kEdgeHalfWidthMm - d) / (2.0 * kEdgeHalfWidthMm), 0.0, 1.0);
    return t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
}

Mat3 rotation_zyx(double z_deg, double y_deg, double x_deg) noexcept {
    const double k = std::numbers::pi / 180.0;
    const double cz = std::cos(z_deg * k), sz = std::sin(z_deg * k);
    const double cy = std::cos(y_deg * k), sy = std::sin(y_deg * k);
    const double cx = std::cos(x_deg * k), sx = std::sin(x_deg * k);
    const Mat3 rz{{cz, sz, 0, -sz, cz, 0, 0, 0, 1}};
    const Mat3 ry{{cy, 0, -sy, 0, 1, 0, sy, 0, cy}};
    const Mat3 rx{{1, 0, 0, 0, cx, sx, 0, -sx, cx}};
    return rx * ry * rz;  // world → local
}

namespace {

// World box of a local box [-half, half] under the rotation rows `rot`, about `centre`.
Aabb rotated_box(Vec3 centre, Vec3 half, const Mat3& rot) {
    Vec3 h;
    for (int k = 0; k < 3; ++k)
        h[k] = std::abs(rot(0, k)) * half.x + std::abs(rot(1, k)) * half.y +
               std::abs(rot(2, k)) * half.z;
    return {centre - h, centre + h};
}

double ellipsoid_distance(Vec3 q, Vec3 inv) noexcept {
    double f2 = 0.0, g2 = 0.0;
    for (int i = 0; i < 3; ++i) {
        const double u = q[i] * inv[i];
        f2 += u * u;
        g2 += u * u * inv[i] * inv[i];
    }
    if (f2 < 1e-24) return -1e9;
    const double f = std::sqrt(f2);
    return (f - 1.0) * f / std::sqrt(g2);
}

// t^(e−1) for the exponent e, with integer exponents multiplied out (the common case).
inline double power_m1(double t, double e, int ie) noexcept {
    switch (ie) {
        case 2:
            return t;
        case 3:
            return t * t;
        case 4:
            return t * t * t;
        default:
            return std::pow(t, e - 1.0);
    }
}

double superquadric_distance(Vec3 q, Vec3 inv, double e) noexcept {
    const int ie = e == std::floor(e) && e >= 2.0 && e <= 4.0 ? int(e) : 0;
    double s = 0.0;
    Vec3 t, tm;
    for (int i = 0; i < 3; ++i) {
        t[i] = std::abs(q[i]) * inv[i];
        tm[i] = power_m1(t[i], e, ie);
        s += tm[i] * t[i];
    }
    if (s < 1e-300) return -1e9;
    const double f = ie == 2 ? std::sqrt(s) : (ie == 3 ? std::cbrt(s) : std::pow(s, 1.0 / e));
    // ∂f/∂q_i = (t_i / f)^(e−1) · inv_i = t_i^(e−1) · inv_i / f^(e−1), f^(e−1) = s / f
    const double scale = f / s;
    double g2 = 0.0;
    for (int i = 0; i < 3; ++i) {
        const double gi = tm[i] * scale * inv[i];
        g2 += gi * gi;
    }
    return (f - 1.0) / std::sqrt(g2);
}

double box_distance(Vec3 q, Vec3 half) noexcept {
    const Vec3 d{std::abs(q.x) - half.x, std::abs(q.y) - half.y, std::abs(q.z) - half.z};
    const Vec3 o{std::max(d.x, 0.0), std::max(d.y, 0.0), std::max(d.z, 0.0)};
    return norm(o) + std::min(std::max(d.x, std::max(d.y, d.z)), 0.0);
}

double torus_distance(Vec3 q, double major, double minor) noexcept {
    const double ring = std::sqrt(q.x * q.x + q.y * q.y) - major;
    return std::sqrt(ring * ring + q.z * q.z) - minor;
}

double cylinder_distance(Vec3 q, Vec3 inv, double hz) noexcept {
    const double r = ellipsoid_distance({q.x, q.y, 0.0}, {inv.x, inv.y, 0.0});
    const double z = std::abs(q.z) - hz;
    return std::min(std::max(r, z), 0.0) +
           std::sqrt(std::max(r, 0.0) * std::max(r, 0.0) + std::max(z, 0.0) * std::max(z, 0.0));
}

// 4v(1 − |v|) with v = t/π wrapped to [−1, 1): a C1 periodic stand-in for sin(t).
inline double parabolic_sine(double t) noexcept {
    const double u = t * (0.5 / std::numbers::pi);
    const double v = 2.0 * (u - std::floor(u + 0.5));
    return 4.0 * v * (1.0 - std::abs(v));
}

// Polynomial smooth minimum (radius k): min(a, b) − h²k/4, h = max(k − |a − b|, 0) / k.
double smooth_min(double a, double b, double k) noexcept {
    const double h = std::max(k - std::abs(a - b), 0.0) / k;
    return std::min(a, b) - h * h * k * 0.25;
}

}  // namespace

Model::Model() = default;
Model::~Model() = default;
Model::Model(Model&&) noexcept = default;
Model& Model::operator=(Model&&) noexcept = default;

Model::Id Model::add(Node n) {
    PLANECAST_CHECK(!finished_);
    n.aligned = n.rot == Mat3{};
    nodes_.push_back(n);
    return static_cast<Id>(nodes_.size() - 1);
}

Model::Id Model::ellipsoid(Vec3 c, Vec3 semi, const Mat3& rot) {
    Node n;
    n.op = Op::Ellipsoid;
    n.centre = c;
    n.rot = rot;
    n.size = semi;
    n.inv = {1.0 / semi.x, 1.0 / semi.y, 1.0 / semi.z};
    n.box = rotated_box(c, semi, rot).grown(kEdgeHalfWidthMm);
    return add(n);
}

Model::Id Model::superquadric(Vec3 c, Vec3 semi, double exponent, const Mat3& rot) {
    PLANECAST_CHECK(exponent >= 1.0);
    Node n = nodes_[static_cast<std::size_t>(ellipsoid(c, semi, rot))];
    nodes_.pop_back();
    n.op = Op::Superquadric;
    n.param = exponent;
    // |q_i| ≤ s_i·f, and d < w needs f < 1 + w·|∇f| with |∇f| ≤ √3·max(1/s_i).
    const double grow =
        1.0 + kEdgeHalfWidthMm * std::sqrt(3.0) * std::max({n.inv.x, n.inv.y, n.inv.z});
    n.box = rotated_box(c, grow * semi, rot);
    return add(n);
}

Model::Id Model::box(Vec3 c, Vec3 half, const Mat3& rot) {
    Node n;
    n.op = Op::Box;
    n.centre = c;
    n.rot = rot;
    n.size = half;
    n.box = rotated_box(c, half, rot).grown(kEdgeHalfWidthMm);
    return add(n);
}

Model::Id Model::torus(Vec3 c, double major, double minor, const Mat3& rot) {
    Node n;
    n.op = Op::Torus;
    n.centre = c;
    n.rot = rot;
    n.size = {major, minor, 0.0};
    n.box = rotated_box(c, {major + minor, major + minor, minor}, rot).grown(kEdgeHalfWidthMm);
    return add(n);
}

Model::Id Model::cylinder(Vec3 c, double sx, double sy, double hz, const Mat3& rot) {
    Node n;
    n.op = Op::Cylinder;
    n.centre = c;
    n.rot = rot;
    n.size = {sx, sy, hz};
    n.inv = {1.0 / sx, 1.0 / sy, 0.0};
    n.box = rotated_box(c, {sx, sy, hz}, rot).grown(kEdgeHalfWidthMm);
    return add(n);
}

Model::Node Model::pair(std::uint8_t op, Id a, Id b) const {
    Node n;
    n.op = static_cast<Op>(op);
    n.a = a;
    n.b = b;
    n.box = nodes_[std::size_t(a)].box;
    return n;
}

Model::Id Model::unite(Id a, Id b) {
    Node n = pair(std::uint8_t(Op::Union), a, b);
    n.box.add(nodes_[std::size_t(b)].box);
    return add(n);
}

Model::Id Model::intersect(Id a, Id b) {
    Node n = pair(std::uint8_t(Op::Intersection), a, b);
    const Aabb& x = nodes_[std::size_t(a)].box;
    const Aabb& y = nodes_[std::size_t(b)].box;
    for (int k = 0; k < 3; ++k) {
        n.box.lo[k] = std::max(x.lo[k], y.lo[k]);
        n.box.hi[k] = std::max(n.box.lo[k], std::min(x.hi[k], y.hi[k]));
    }
    return add(n);
}

Model::Id Model::subtract(Id a, Id b) { return add(pair(std::uint8_t(Op::Difference), a, b)); }

Model::Id Model::blend(Id a, Id b, double radius) {
    if (!(radius > 0.0 && radius <= kMaxBlendMm))
        throw Error(Errc::BadInput, "phantom model: blend radius must lie in (0, " +
                                        std::to_string(kMaxBlendMm) + "] mm");
    Node n = nodes_[std::size_t(unite(a, b))];
    nodes_.pop_back();
    n.op = Op::Blend;
    n.param = radius;
    n.box = n.box.grown(0.25 * radius);  // smooth-min lowers the distance by at most k/4
    require_band(a, kEdgeHalfWidthMm + 1.25 * radius);
    require_band(b, kEdgeHalfWidthMm + 1.25 * radius);
    return add(n);
}

Model::Id Model::fold(Id a, double amplitude, double wavelength) {
    Node n;
    n.op = Op::Fold;
    n.a = a;
    n.param = amplitude;
    n.inv = {1.0 / wavelength, 0.0, 0.0};
    n.box = nodes_[std::size_t(a)].box.grown(std::abs(amplitude));
    require_band(a, kEdgeHalfWidthMm + std::abs(amplitude));
    return add(n);
}

// Tubes below `id` must be exact within `band` of their surface (blends and folds above need it).
void Model::require_band(Id id, double band) {
    Node& n = nodes_[std::size_t(id)];
    switch (n.op) {
        case Op::Tube: {
            Spline& s = splines_[std::size_t(n.a)];
            if (band > s.band) s.set_band(band);
            return;
        }
        case Op::Union:
        case Op::Intersection:
        case Op::Difference:
            require_band(n.a, band);
            require_band(n.b, band);
            return;
        case Op::Blend:
            require_band(n.a, band + 1.25 * n.param);
            require_band(n.b, band + 1.25 * n.param);
            return;
        case Op::Fold:
            require_band(n.a, band + std::abs(n.param));
            return;
        default:
            return;
    }
}

Aabb Model::bounds(Id node) const noexcept { return nodes_[std::size_t(node)].box; }

namespace {
inline Vec3 local(const Model::Node& n, Vec3 p) noexcept {
    return n.aligned ? p - n.centre : n.rot * (p - n.centre);
}
}  // namespace

double Model::distance(Id id, Vec3 p) const noexcept {
    const Node& n = nodes_[std::size_t(id)];
    switch (n.op) {
        case Op::Ellipsoid:
            return ellipsoid_distance(local(n, p), n.inv);
        case Op::Superquadric:
            return superquadric_distance(local(n, p), n.inv, n.param);
        case Op::Box:
            return box_distance(local(n, p), n.size);
        case Op::Torus:
            return torus_distance(local(n, p), n.size.x, n.size.y);
        case Op::Cylinder:
            return cylinder_distance(local(n, p), n.inv, n.size.z);
        case Op::Tube:
            return tube_distance(splines_[std::size_t(n.a)], p);
        case Op::Union:
            return std::min(distance(n.a, p), distance(n.b, p));
        case Op::Intersection:
            return std::max(distance(n.a, p), distance(n.b, p));
        case Op::Difference:
            return std::max(distance(n.a, p), -distance(n.b, p));
        case Op::Blend:
            return smooth_min(distance(n.a, p), distance(n.b, p), n.param);
        case Op::Fold: {
            const double w = n.inv.x;
            return distance(n.a, p) + n.param * parabolic_sine(p.x * w) * parabolic_sine(p.y * w) *
                                          parabolic_sine(p.z * w);
        }
    }
    return 1e9;
}

namespace {
// min over the box of Σ (q_i · inv_i)² for q = p − centre (separable: clamp 0 into the box).
double min_f2(const Aabb& box, Vec3 c, Vec3 inv, int dims) noexcept {
    double f2 = 0.0;
    for (int i = 0; i < dims; ++i) {
        const double lo = box.lo[i] - c[i], hi = box.hi[i] - c[i];
        const double q = lo > 0.0 ? lo : (hi < 0.0 ? hi : 0.0);
        f2 += q * q * inv[i] * inv[i];
    }
    return f2;
}
}  // namespace

// For f ≥ 1 the ellipsoid rule gives d = (f − 1)·f/|∇f| ≥ (f − 1)·min(semi), as |∇f| ≤ f·max(inv).
double Model::lower_bound(Id id, const Aabb& box) const noexcept {
    constexpr double kNone = -1e300;
    const Node& n = nodes_[std::size_t(id)];
    switch (n.op) {
        case Op::Ellipsoid: {
            if (!n.aligned) return kNone;
            const double f = std::sqrt(min_f2(box, n.centre, n.inv, 3));
            return f >= 1.0 ? (f - 1.0) * std::min({n.size.x, n.size.y, n.size.z}) : kNone;
        }
        case Op::Cylinder: {
            if (!n.aligned) return kNone;
            const double f = std::sqrt(min_f2(box, n.centre, n.inv, 2));
            const double r = f >= 1.0 ? (f - 1.0) * std::min(n.size.x, n.size.y) : kNone;
            const double lo = box.lo.z - n.centre.z, hi = box.hi.z - n.centre.z;
            const double z = (lo > 0.0 ? lo : (hi < 0.0 ? -hi : 0.0)) - n.size.z;
            return std::max(r, z);  // the cylinder's distance is at least max(r, z)
        }
        case Op::Box: {
            if (!n.aligned) return kNone;
            double g2 = 0.0;  // squared gap between the boxes: the distance is at least that
            for (int i = 0; i < 3; ++i) {
                const double gap = std::max({box.lo[i] - (n.centre[i] + n.size[i]),
                                             (n.centre[i] - n.size[i]) - box.hi[i], 0.0});
                g2 += gap * gap;
            }
            return g2 > 0.0 ? std::sqrt(g2) : kNone;
        }
        case Op::Union:
            return std::min(lower_bound(n.a, box), lower_bound(n.b, box));
        case Op::Intersection:
            return std::max(lower_bound(n.a, box), lower_bound(n.b, box));
        case Op::Difference:  // max(a, −b) ≥ a
            return lower_bound(n.a, box);
        case Op::Blend:  // smooth-min ≥ min − k/4
            return std::min(lower_bound(n.a, box), lower_bound(n.b, box)) - 0.25 * n.param;
        case Op::Fold:
            return lower_bound(n.a, box) - std::abs(n.param);
        default:
            return kNone;
    }
}

namespace {
// max over the box of Σ (q_i · inv_i)² (at a corner, separably).
double max_f2(const Aabb& box, Vec3 c, Vec3 inv, int dims) noexcept {
    double f2 = 0.0;
    for (int i = 0; i < dims; ++i) {
        const double q = std::max(std::abs(box.lo[i] - c[i]), std::abs(box.hi[i] - c[i]));
        f2 += q * q * inv[i] * inv[i];
    }
    return f2;
}
}  // namespace

// Inside (f < 1): d = (f − 1)·f/|∇f| ≤ (f − 1)·min(semi), as f/|∇f| ≥ min(semi).
double Model::upper_bound(Id id, const Aabb& box) const noexcept {
    constexpr double kNone = 1e300;
    const Node& n = nodes_[std::size_t(id)];
    switch (n.op) {
        case Op::Ellipsoid: {
            if (!n.aligned) return kNone;
            const double f = std::sqrt(max_f2(box, n.centre, n.inv, 3));
            return f < 1.0 ? (f - 1.0) * std::min({n.size.x, n.size.y, n.size.z}) : kNone;
        }
        case Op::Cylinder: {
            if (!n.aligned) return kNone;
            const double f = std::sqrt(max_f2(box, n.centre, n.inv, 2));
            const double z =
                std::max(std::abs(box.lo.z - n.centre.z), std::abs(box.hi.z - n.centre.z)) -
                n.size.z;
            if (!(f < 1.0) || !(z < 0.0)) return kNone;
            return std::max((f - 1.0) * std::min(n.size.x, n.size.y), z);
        }
        case Op::Union:
            return std::min(upper_bound(n.a, box), upper_bound(n.b, box));
        default:
            return kNone;
    }
}

double Model::weight(std::size_t s, Vec3 p) const noexcept {
    return edge_weight(distance(paints_[s].root, p));
}

}  // namespace planecast::phantom
