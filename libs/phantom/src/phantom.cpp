// SPDX-License-Identifier: Apache-2.0 — libs/phantom/src/phantom.cpp: the analytic head and
// heart/chest phantoms, painted from smooth-edged ellipsoids, cylinders and capsules.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include <planecast/core/check.hpp>
#include <planecast/core/parallel.hpp>
#include <planecast/phantom/model.hpp>
#include <planecast/phantom/phantom.hpp>

namespace planecast::phantom {
namespace {

using core::Mat3;
using core::Vec3;

constexpr double kHuge = 1e9;  // "unbounded" extent of a cylinder along z, mm

// C2 quintic step of the signed distance d (mm, negative inside): 1 inside, 0 outside.
inline double edge(double d) noexcept {
    const double t = std::clamp((kEdgeHalfWidthMm - d) / (2.0 * kEdgeHalfWidthMm), 0.0, 1.0);
    return t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
}

// First-order signed distance to the unit level set of |q / semi| (exact for a sphere):
// f = |u| with u = q / semi, d ≈ (f − 1) / |∇f| = (f − 1) · f / |u / semi|.
template <int N>
inline double ellipsoid_distance(const std::array<double, N>& q,
                                 const std::array<double, N>& inv_semi) noexcept {
    double f2 = 0.0, g2 = 0.0;
    for (int i = 0; i < N; ++i) {
        const double u = q[i] * inv_semi[i];
        f2 += u * u;
        g2 += u * u * inv_semi[i] * inv_semi[i];
    }
    if (f2 < 1e-24) return -kHuge;  // at the centre: deep inside
    const double f = std::sqrt(f2);
    return (f - 1.0) * f / std::sqrt(g2);
}

enum class Kind { Ellipsoid, Cylinder, Capsule, RibShell };

// One painted shape. Unused fields stay zero; `lo`/`hi` bound where its weight is non-zero.
struct Shape {
    Kind kind = Kind::Ellipsoid;
    double hu = 0.0;
    Vec3 lo, hi;
    Vec3 centre;
    Mat3 rot;                  // rows: the shape's local axes in LPS
    Vec3 inv_semi;             // 1 / semi-axes (ellipsoid; cylinder uses x, y)
    double half_length = 0.0;  // cylinder and rib shell: half extent along z (mm)
    Vec3 inner_inv_semi;       // rib shell: the inner ellipse
    double period = 0.0;       // rib shell: rib spacing along z (mm)
    double band_half = 0.0;    // rib shell: half thickness of one rib along z (mm)
    Vec3 a, b;                 // capsule segment
    double radius = 0.0;       // capsule radius

    bool contains_box(Vec3 p) const noexcept {
        return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z &&
               p.z <= hi.z;
    }

    double weight(Vec3 p) const noexcept {
        switch (kind) {
            case Kind::Ellipsoid: {
                const Vec3 q = rot * (p - centre);
                return edge(
                    ellipsoid_distance<3>({q.x, q.y, q.z}, {inv_semi.x, inv_semi.y, inv_semi.z}));
            }
            case Kind::Cylinder: {
                const Vec3 q = p - centre;
                const double w_z = edge(std::abs(q.z) - half_length);
                if (w_z == 0.0) return 0.0;
                return w_z * edge(ellipsoid_distance<2>({q.x, q.y}, {inv_semi.x, inv_semi.y}));
            }
            case Kind::Capsule: {
                const Vec3 ab = b - a;
                const double t = std::clamp(dot(p - a, ab) / dot(ab, ab), 0.0, 1.0);
                return edge(norm(p - (a + t * ab)) - radius);
            }
            case Kind::RibShell: {
                const Vec3 q = p - centre;
                // Distance from the nearest rib's mid-plane along z, then the band profile.
                const double u = q.z - period * std::round(q.z / period);
                const double w_z =
                    edge(std::abs(u) - band_half) * edge(std::abs(q.z) - half_length);
                if (w_z == 0.0) return 0.0;
                const double w_out =
                    edge(ellipsoid_distance<2>({q.x, q.y}, {inv_semi.x, inv_semi.y}));
                if (w_out == 0.0) return 0.0;
                const double w_in =
                    edge(ellipsoid_distance<2>({q.x, q.y}, {inner_inv_semi.x, inner_inv_semi.y}));
                return w_z * w_out * (1.0 - w_in);
            }
        }
        return 0.0;
    }
};

Mat3 rotation_z(double degrees) noexcept {
    const double r = degrees * std::numbers::pi / 180.0;
    const double c = std::cos(r), s = std::sin(r);
    return {{c, s, 0, -s, c, 0, 0, 0, 1}};  // rows: local axes (world → local)
}

Shape ellipsoid(Vec3 c, Vec3 semi, double hu, double rot_z_deg = 0.0) {
    Shape s;
    s.kind = Kind::Ellipsoid;
    s.hu = hu;
    s.centre = c;
    s.rot = rotation_z(rot_z_deg);
    s.inv_semi = {1.0 / semi.x, 1.0 / semi.y, 1.0 / semi.z};
    // World half-extent along axis k: |Σ_i R(i,k) semi_i e_i| (the local axes are R's rows).
    Vec3 half;
    for (int k = 0; k < 3; ++k) {
        double sum = 0.0;
        for (int i = 0; i < 3; ++i) sum += std::pow(s.rot(i, k) * semi[i], 2);
        half[k] = std::sqrt(sum) + kEdgeHalfWidthMm;
    }
    s.lo = c - half;
    s.hi = c + half;
    return s;
}

Shape cylinder(Vec3 c, double semi_x, double semi_y, double half_length, double hu) {
    Shape s;
    s.kind = Kind::Cylinder;
    s.hu = hu;
    s.centre = c;
    s.inv_semi = {1.0 / semi_x, 1.0 / semi_y, 0.0};
    s.half_length = half_length;
    const Vec3 half{semi_x + kEdgeHalfWidthMm, semi_y + kEdgeHalfWidthMm,
                    half_length + kEdgeHalfWidthMm};
    s.lo = c - half;
    s.hi = c + half;
    return s;
}

Shape capsule(Vec3 a, Vec3 b, double radius, double hu) {
    Shape s;
    s.kind = Kind::Capsule;
    s.hu = hu;
    s.a = a;
    s.b = b;
    s.radius = radius;
    const double r = radius + kEdgeHalfWidthMm;
    s.lo = {std::min(a.x, b.x) - r, std::min(a.y, b.y) - r, std::min(a.z, b.z) - r};
    s.hi = {std::max(a.x, b.x) + r, std::max(a.y, b.y) + r, std::max(a.z, b.z) + r};
    return s;
}

Shape rib_shell(Vec3 c, Vec3 outer, Vec3 inner, double period, double band_half, double half_length,
                double hu) {
    Shape s = cylinder(c, outer.x, outer.y, half_length, hu);
    s.kind = Kind::RibShell;
    s.inner_inv_semi = {1.0 / inner.x, 1.0 / inner.y, 0.0};
    s.period = period;
    s.band_half = band_half;
    return s;
}

// A vessel as a chain of capsules through `points`.
void add_tube(std::vector<Shape>& shapes, const std::vector<Vec3>& points, double radius,
              double hu) {
    for (std::size_t i = 0; i + 1 < points.size(); ++i)
        shapes.push_back(capsule(points[i], points[i + 1], radius, hu));
}

// A curve on the surface of an ellipsoid (centre c, semi-axes `semi` scaled by `lift`, rotated
// by rot_z_deg), from (azimuth, elevation) a0 to a1 in degrees, as `n` points.
std::vector<Vec3> surface_curve(Vec3 c, Vec3 semi, double rot_z_deg, double lift,
                                std::array<double, 2> a0, std::array<double, 2> a1, int n) {
    const Mat3 to_world = transpose(rotation_z(rot_z_deg));
    std::vector<Vec3> out;
    for (int i = 0; i < n; ++i) {
        const double t = double(i) / double(n - 1);
        const double az = (a0[0] + t * (a1[0] - a0[0])) * std::numbers::pi / 180.0;
        const double el = (a0[1] + t * (a1[1] - a0[1])) * std::numbers::pi / 180.0;
        const Vec3 local{lift * semi.x * std::cos(el) * std::cos(az),
                         lift * semi.y * std::cos(el) * std::sin(az), lift * semi.z * std::sin(el)};
        out.push_back(c + to_world * local);
    }
    return out;
}

// Head, painter's order (later shapes cover earlier ones). LPS: +x left, +y posterior,
// +z superior. Sized for the head-paper field: 249 mm in-plane, 206 mm along z.
std::vector<Shape> make_head() {
    std::vector<Shape> s;
    s.push_back(cylinder({0, 15, -75}, 48, 52, 40, 40));    // neck soft tissue
    s.push_back(ellipsoid({0, 0, 0}, {76, 96, 100}, 40));   // scalp and face soft tissue
    s.push_back(ellipsoid({0, 0, 8}, {70, 90, 88}, 1000));  // skull (outer table)
    s.push_back(ellipsoid({0, 0, 10}, {64, 84, 82}, 38));   // brain, grey matter
    s.push_back(ellipsoid({0, 0, 18}, {48, 66, 58}, 30));   // white matter
    for (double x : {-32.0, 32.0}) s.push_back(ellipsoid({x, -72, -30}, {12, 12, 12}, 10));  // eyes
    for (double x : {-11.0, 11.0})
        s.push_back(ellipsoid({x, -2, 22}, {6, 26, 10}, 5));    // ventricles
    s.push_back(ellipsoid({0, 5, 5}, {2.5, 12, 8}, 5));         // third ventricle
    s.push_back(ellipsoid({38, 18, 35}, {11, 15, 9}, 70, 20));  // haemorrhage (left parietal)
    // Contrast vessels (+300 HU): carotids, vertebrals/basilar, circle of Willis, sinus.
    constexpr double kVessel = 300.0;
    for (double side : {-1.0, 1.0}) {
        add_tube(s, {{20 * side, 12, -100}, {16 * side, 8, -30}, {12 * side, 2, -8}}, 2.4, kVessel);
        add_tube(s, {{8 * side, 35, -100}, {0, 28, -60}}, 1.5, kVessel);
        add_tube(s, {{12 * side, 2, -8}, {30 * side, 0, -5}, {48 * side, -2, 2}}, 1.6, kVessel);
        add_tube(s, {{12 * side, 2, -8}, {3 * side, -35, 5}, {3 * side, -55, 40}}, 1.2, kVessel);
        add_tube(s, {{0, 22, -12}, {18 * side, 32, -8}, {30 * side, 45, -2}}, 1.3, kVessel);
    }
    add_tube(s, {{0, 28, -60}, {0, 22, -12}}, 1.7, kVessel);             // basilar artery
    add_tube(s, {{0, -35, 84}, {0, 0, 86}, {0, 35, 84}}, 3.0, kVessel);  // superior sagittal sinus
    return s;
}

// Heart/chest, painter's order. Sized for the heart-paper field: 163 mm in-plane, 82 mm along z.
std::vector<Shape> make_heart() {
    std::vector<Shape> s;
    constexpr double kLong = 400.0;  // half-length of the trunk cylinders (beyond any field)
    s.push_back(cylinder({0, 0, 0}, 140, 100, kLong, -100));  // subcutaneous fat
    s.push_back(cylinder({0, 0, 0}, 130, 90, kLong, 45));     // chest-wall muscle
    s.push_back(rib_shell({0, 0, 0}, {128, 88, 0}, {121, 81, 0}, 28, 5, kLong, 700));  // ribs
    s.push_back(cylinder({0, 0, 0}, 118, 80, kLong, -100));  // mediastinal fat
    for (double x : {-64.0, 64.0}) s.push_back(ellipsoid({x, 8, 0}, {48, 58, 140}, -850));  // lungs
    s.push_back(cylinder({0, 84, 0}, 12, 10, kLong, 700));   // posterior vertebral arch
    s.push_back(cylinder({0, 84, 0}, 7, 6, kLong, 20));      // spinal canal
    s.push_back(cylinder({0, 62, 0}, 18, 15, kLong, 700));   // vertebral body
    s.push_back(cylinder({0, -84, 0}, 14, 6, kLong, 700));   // sternum
    s.push_back(cylinder({22, 48, 0}, 12, 12, kLong, 350));  // descending aorta
    // Heart: pericardial fat, myocardium, contrast-filled chambers, great vessels.
    const Vec3 heart{8, -12, -5};
    const Vec3 myo{48, 40, 52};
    constexpr double kTurn = 30.0;  // long axis turned towards the left
    s.push_back(ellipsoid(heart, {54, 46, 58}, -100, kTurn));
    s.push_back(ellipsoid(heart, myo, 40, kTurn));
    s.push_back(ellipsoid({22, -8, -8}, {16, 14, 30}, 350, kTurn));     // left ventricle
    s.push_back(ellipsoid({-10, -28, -10}, {20, 10, 28}, 350, kTurn));  // right ventricle
    s.push_back(ellipsoid({12, 14, 22}, {16, 10, 12}, 350));            // left atrium
    s.push_back(ellipsoid({-24, 0, 12}, {14, 14, 16}, 350));            // right atrium
    s.push_back(capsule({0, -5, 20}, {0, -5, 80}, 13, 350));            // ascending aorta
    s.push_back(capsule({-5, -30, 25}, {5, -25, 70}, 11, 350));         // pulmonary trunk
    // Coronary arteries (+400 HU) in the epicardial fat, just outside the myocardium.
    constexpr double kCoronary = 400.0, kLift = 1.06;
    add_tube(s, surface_curve(heart, myo, kTurn, kLift, {-95, 55}, {-80, -70}, 10), 1.8,
             kCoronary);  // LAD
    add_tube(s, surface_curve(heart, myo, kTurn, kLift, {-70, 25}, {30, 5}, 9), 1.6,
             kCoronary);  // circumflex
    add_tube(s, surface_curve(heart, myo, kTurn, kLift, {-120, 25}, {-230, -10}, 10), 1.8,
             kCoronary);  // right coronary
    // The exact test sphere (a lung nodule), painted last so it is a true sphere.
    Shape sphere = ellipsoid(kHeartSphereCentre,
                             {kHeartSphereRadiusMm, kHeartSphereRadiusMm, kHeartSphereRadiusMm},
                             kHeartSphereHu);
    s.push_back(sphere);
    return s;
}

const std::vector<Shape>& shapes(Anatomy a) {
    static const std::vector<Shape> head = make_head();
    static const std::vector<Shape> heart = make_heart();
    return a == Anatomy::Heart ? heart : head;
}

// Gauss–Legendre nodes and weights on [-1, 1] for n = 1..8 points (Newton on P_n).
struct Quadrature {
    std::array<double, 8> x{}, w{};
};
const Quadrature& gauss_legendre(int n) {
    static const std::array<Quadrature, 9> table = [] {
        std::array<Quadrature, 9> t{};
        for (int m = 1; m <= 8; ++m) {
            for (int i = 0; i < m; ++i) {
                double x = std::cos(std::numbers::pi * (i + 0.75) / (m + 0.5));
                double dp = 1.0;
                for (int iter = 0; iter < 100; ++iter) {
                    double p0 = 1.0, p1 = x;  // P_0, P_1, then the recurrence up to P_m
                    for (int k = 2; k <= m; ++k) {
                        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
                        p0 = p1;
                        p1 = p2;
                    }
                    if (m == 1) p0 = 1.0;
                    dp = m * (x * p1 - p0) / (x * x - 1.0);
                    const double dx = p1 / dp;
                    x -= dx;
                    if (std::abs(dx) < 1e-15) break;
                }
                if (m == 1) {
                    x = 0.0;
                    dp = 1.0;
                }
                t[m].x[i] = x;
                t[m].w[i] = 2.0 / ((1.0 - x * x) * dp * dp);
            }
        }
        return t;
    }();
    return table[static_cast<std::size_t>(n)];
}

inline const Shape& deref(const Shape& s) noexcept { return s; }
inline const Shape& deref(const Shape* s) noexcept { return *s; }

// Front-to-back over a painter's list (the last shape is on top); stops once covered. `list`
// holds shapes or shape pointers in painting order.
template <class List>
inline double composite(const List& list, core::Vec3 p) noexcept {
    double value = 0.0, transmit = 1.0;
    for (auto it = list.rbegin(); it != list.rend(); ++it) {
        const Shape& s = deref(*it);
        if (!s.contains_box(p)) continue;
        const double w = s.weight(p);
        if (w == 0.0) continue;
        value += transmit * w * s.hu;
        transmit *= 1.0 - w;
        if (transmit == 0.0) return value;
    }
    return value + transmit * kAirHu;
}

// The shapes (in painting order) whose boxes meet the bounding box of `points`.
std::vector<const Shape*> cull(Anatomy a, std::span<const core::Vec3> points) {
    Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    for (const Vec3& p : points)
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], p[k]);
            hi[k] = std::max(hi[k], p[k]);
        }
    std::vector<const Shape*> out;
    for (const Shape& s : shapes(a))
        if (s.lo.x <= hi.x && s.hi.x >= lo.x && s.lo.y <= hi.y && s.hi.y >= lo.y &&
            s.lo.z <= hi.z && s.hi.z >= lo.z)
            out.push_back(&s);
    return out;
}

}  // namespace

double hu_at(Anatomy a, core::Vec3 p) noexcept {
    if (const Model* m = model(a)) return m->hu_at(p, kAirHu);
    return composite(shapes(a), p);
}

void hu_at(Anatomy a, std::span<const core::Vec3> points, std::span<double> out) {
    PLANECAST_CHECK(out.size() == points.size());
    if (points.empty()) return;
    if (const Model* m = model(a)) return m->hu_at(points, kAirHu, out);
    const std::vector<const Shape*> list = cull(a, points);
    for (std::size_t i = 0; i < points.size(); ++i) out[i] = composite(list, points[i]);
}

double hu_slab(Anatomy a, core::Vec3 p, core::Vec3 normal, double thickness_mm,
               int points) noexcept {
    PLANECAST_DCHECK(points >= 1 && points <= 8);
    const Quadrature& q = gauss_legendre(std::clamp(points, 1, 8));
    const double half = 0.5 * thickness_mm;
    double sum = 0.0;
    for (int i = 0; i < points; ++i) sum += q.w[i] * hu_at(a, p + (half * q.x[i]) * normal);
    return 0.5 * sum;
}

void hu_slab(Anatomy a, std::span<const core::Vec3> points, core::Vec3 normal, double thickness_mm,
             int points_per_slab, std::span<double> out) {
    PLANECAST_CHECK(out.size() == points.size() && points_per_slab >= 1 && points_per_slab <= 8);
    const Quadrature& q = gauss_legendre(points_per_slab);
    const double half = 0.5 * thickness_mm;
    std::vector<Vec3> shifted(points.size());
    std::vector<double> values(points.size());
    std::fill(out.begin(), out.end(), 0.0);
    // Same operations in the same order per point as the scalar hu_slab: identical results.
    for (int n = 0; n < points_per_slab; ++n) {
        for (std::size_t i = 0; i < points.size(); ++i)
            shifted[i] = points[i] + (half * q.x[n]) * normal;
        hu_at(a, shifted, values);
        for (std::size_t i = 0; i < points.size(); ++i) out[i] += q.w[n] * values[i];
    }
    for (double& v : out) v *= 0.5;
}

namespace {

// Samples `g` row by row; `row_values(points, out)` evaluates one row of voxel centres.
template <class F>
core::Volume sample_rows(const core::Geometry& g, F&& row_values) {
    core::Volume v = core::Volume::make_float(g);
    const core::Affine m = g.index_to_patient();
    std::span<float> out = v.float32();
    const std::int64_t nx = g.extent[0], ny = g.extent[1];
    core::parallel_for(g.extent[2], 0, [&](std::int64_t k) {
        std::vector<Vec3> points(static_cast<std::size_t>(nx));
        std::vector<double> values(points.size());
        for (std::int64_t j = 0; j < ny; ++j) {
            for (std::int64_t i = 0; i < nx; ++i)
                points[static_cast<std::size_t>(i)] = m.apply({double(i), double(j), double(k)});
            row_values(points, values);
            for (std::int64_t i = 0; i < nx; ++i)
                out[static_cast<std::size_t>((k * ny + j) * nx + i)] =
                    static_cast<float>(values[static_cast<std::size_t>(i)]);
        }
    });
    return v;
}

}  // namespace

core::Volume sample(Anatomy a, const core::Geometry& g) {
    return sample_rows(g,
                       [a](std::span<const Vec3> p, std::span<double> out) { hu_at(a, p, out); });
}

core::Volume sample_partial_volume(Anatomy a, const core::Geometry& g, double thickness_mm,
                                   int points) {
    PLANECAST_CHECK(points >= 1 && points <= 8 && thickness_mm > 0.0);
    const core::Vec3 normal = core::normalized(g.direction.column(2));
    return sample_rows(g, [&](std::span<const Vec3> p, std::span<double> out) {
        hu_slab(a, p, normal, thickness_mm, points, out);
    });
}

}  // namespace planecast::phantom
