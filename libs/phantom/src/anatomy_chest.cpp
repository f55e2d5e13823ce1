// SPDX-License-Identifier: Apache-2.0 — libs/phantom/src/anatomy_chest.cpp: the anatomical chest
// ("chest-ct", "chest-cta"): body wall, ribs, spine, sternum, scapulae, lungs with branching
// pulmonary arteries, the heart's chambers and myocardium, the aorta, coronaries and plaques.
#include <cmath>
#include <numbers>

#include "anatomy.hpp"

namespace planecast::phantom::anatomy {

using core::Mat3;
using core::Vec3;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct Contrast {
    double lv, rv, la, ra, aorta, pulmonary, coronary, vein;
};

void body_wall(Model& m) {
    const auto skin = m.cylinder({0, 14, 0}, 165, 112, 400);
    m.paint(skin, 30.0, "skin");
    m.set_envelope(skin, 0.0, m.cylinder({0, 12, 0}, 138, 80, 380));
    m.paint(m.cylinder({0, 14, 0}, 162, 109, 401), -100.0, "subcutaneous fat");
    m.paint(m.cylinder({0, 12, 0}, 150, 90, 402), 50.0, "chest-wall muscle");
    m.paint(m.cylinder({0, 12, 0}, 140, 82, 403), -90.0, "extrapleural fat");
    for (double s : {-1.0, 1.0})
        m.paint(m.cylinder({27 * s, 106, 0}, 24, 15, 404), 50.0, "paraspinal muscle");
    for (double s : {-1.0, 1.0}) {  // scapulae on the posterior wall
        const Mat3 r = rotation_zyx(-32 * s);
        m.paint(m.superquadric({100 * s, 72, 20}, {45, 5, 70}, 4.0, r), 1000.0, "scapula");
        m.paint(m.superquadric({100 * s, 72, 20}, {42, 2.5, 66}, 4.0, r), 300.0,
                "scapula cancellous");
    }
}

// Ribs: tubes around the chest wall from the spine to the costal cartilage, sloping down.
void ribs(Model& m) {
    for (int level = 0; level < 9; ++level) {
        const double z0 = 110.0 - 26.0 * level;
        for (double s : {-1.0, 1.0}) {
            std::vector<Vec3> pts;
            std::vector<double> outer, inner;
            for (int i = 0; i <= 10; ++i) {
                const double a = (-80.0 + 15.0 * i) * kDeg;  // −80° beside the spine → 70°
                const double t = i / 10.0;
                pts.push_back({s * (20 + 118 * std::cos(a) * (0.55 + 0.45 * std::sin(t * 3.0))),
                               12 + 78 * std::sin(-a) + (i == 0 ? 4 : 0), z0 - 50.0 * t * t});
                outer.push_back(4.5);
                inner.push_back(2.8);
            }
            m.paint(m.tube(pts, outer), 1100.0, "rib cortex");
            m.paint(m.tube(pts, inner), 250.0, "rib marrow");
            const Vec3 end = pts.back();
            m.paint(m.tube({end, {s * 14, -72, end.z - 8}}, {4.0, 3.5}), 120.0, "costal cartilage");
        }
    }
    m.paint(m.superquadric({0, -74, -10}, {16, 6, 90}, 4.0), 1000.0, "sternum cortex");
    m.paint(m.superquadric({0, -74, -10}, {14, 4, 88}, 4.0), 300.0, "sternum cancellous");
}

void spine(Model& m) {
    for (int i = 0; i < 16; ++i) {
        const double z = 190.0 - 26.0 * i;
        const auto body = m.cylinder({0, 78, z}, 19, 16, 11);
        m.paint(body, 1000.0, "vertebral cortex");
        m.paint(m.cylinder({0, 78, z}, 17, 14, 9.5), 230.0, "vertebral cancellous");
        m.paint(m.cylinder({0, 78, z - 13}, 18, 15, 2), 90.0, "intervertebral disc");
        m.paint(m.torus({0, 104, z}, 11, 4.0), 900.0, "vertebral arch");
        m.paint(m.box({0, 116, z - 5}, {3, 7, 4}, rotation_zyx(0, 0, 25)), 900.0,
                "spinous process");
        for (double s : {-1.0, 1.0})
            m.paint(m.box({22 * s, 104, z}, {12, 4, 5}, rotation_zyx(20 * s)), 900.0,
                    "transverse process");
    }
    m.paint(m.cylinder({0, 104, 0}, 8, 7, 410), 30.0, "spinal canal");
}

// A pulmonary artery tree: a segment from `a` along `dir`, split in two until radius < 1 mm.
void branch(Model& m, Vec3 a, Vec3 dir, double len, double r, double hu, int depth, int seed) {
    const Vec3 b = a + len * dir;
    const double r1 = std::max(0.5, r * 0.72);
    m.paint(m.tube({a, 0.5 * (a + b) + 0.06 * len * Vec3{std::sin(seed * 1.7), 0, 0}, b},
                   {r, 0.5 * (r + r1), r1}),
            hu, "pulmonary artery");
    if (depth == 0 || r1 < 1.0) return;
    // Two children, turned ±28° about alternating axes.
    const Vec3 axis =
        core::normalized(depth % 2 ? cross(dir, Vec3{0, 0, 1}) : cross(dir, Vec3{1, 0, 0}));
    for (double s : {-1.0, 1.0}) {
        const double t = s * 28.0 * kDeg;
        const Vec3 d = core::normalized(std::cos(t) * dir + std::sin(t) * cross(axis, dir));
        branch(m, b, d, len * 0.82, r1, hu, depth - 1, seed * 2 + (s > 0));
    }
}

// The heart frame: local z from base to apex (left, anterior, inferior), x anterior, y left.
struct HeartFrame {
    Vec3 centre{0, 0, 0};
    Mat3 rot;  // world → local
    Vec3 world(Vec3 local) const { return centre + transpose(rot) * local; }
};
HeartFrame heart_frame() {
    const Vec3 z = core::normalized({0.5, -0.45, -0.74});
    Vec3 x = Vec3{0, -1, 0} - dot(Vec3{0, -1, 0}, z) * z;
    x = core::normalized(x);
    Vec3 y = cross(z, x);
    if (y.x < 0) y = -1.0 * y;
    return {{0, 0, 0}, Mat3{{x.x, x.y, x.z, y.x, y.y, y.z, z.x, z.y, z.z}}};
}

constexpr Vec3 kMyo{44, 41, 56};  // myocardial ellipsoid semi-axes (local), centre local (0,0,6)

// A curve on the epicardium `lift` mm outside the myocardium: (azimuth, elevation) in degrees,
// azimuth 0 anterior, +90 left; elevation −90 base, +90 apex.
std::vector<Vec3> epicardial(const HeartFrame& f, std::vector<std::array<double, 2>> ae,
                             double lift) {
    std::vector<Vec3> out;
    for (auto [az, el] : ae) {
        const double a = az * kDeg, e = el * kDeg;
        const Vec3 local{(kMyo.x + lift) * std::cos(e) * std::cos(a),
                         (kMyo.y + lift) * std::cos(e) * std::sin(a),
                         6 + (kMyo.z + lift) * std::sin(e)};
        out.push_back(f.world(local));
    }
    return out;
}

std::vector<double> taper(std::size_t n, double r0, double r1) {
    std::vector<double> r;
    for (std::size_t i = 0; i < n; ++i) r.push_back(r0 + (r1 - r0) * double(i) / double(n - 1));
    return r;
}

}  // namespace

namespace {

struct Vessel {
    const char* name;
    std::vector<Vec3> points;
    std::vector<double> radii;
};

std::vector<Vessel> coronaries(const HeartFrame& f, Vec3 root) {
    constexpr double kLift = 2.5;
    using AE = std::vector<std::array<double, 2>>;
    auto curve = [&](const char* name, AE ae, double r0, double r1) {
        const auto p = epicardial(f, std::move(ae), kLift);
        return Vessel{name, p, taper(p.size(), r0, r1)};
    };
    std::vector<Vessel> v;
    const Vec3 bif = epicardial(f, {{40, -62}}, kLift)[0];
    const Vec3 ostium_l = root + 13.0 * core::normalized(bif - root);
    v.push_back({"left main", {ostium_l, 0.5 * (ostium_l + bif), bif}, {2.3, 2.2, 2.1}});
    v.push_back(curve("LAD", {{40, -62}, {20, -50}, {8, -30}, {3, -5}, {0, 20}, {-2, 45}, {-5, 70}},
                      2.0, 0.8));
    v.push_back(curve("D1", {{8, -30}, {30, -20}, {50, -5}, {65, 15}}, 1.3, 0.7));
    v.push_back(curve("D2", {{3, -5}, {25, 5}, {45, 20}, {55, 35}}, 1.1, 0.6));
    v.push_back(curve("LCx", {{40, -62}, {65, -66}, {95, -68}, {125, -66}, {155, -62}}, 1.8, 1.0));
    v.push_back(curve("OM1", {{80, -67}, {85, -45}, {90, -20}, {92, 5}}, 1.2, 0.7));
    v.push_back(curve("OM2", {{125, -66}, {128, -40}, {130, -15}}, 1.0, 0.6));
    const Vec3 first_r = epicardial(f, {{-30, -64}}, kLift)[0];
    const Vec3 ostium_r = root + 13.0 * core::normalized(first_r - root);
    Vessel rca =
        curve("RCA", {{-30, -64}, {-60, -68}, {-95, -70}, {-130, -68}, {-165, -64}, {-185, -55}},
              2.2, 1.3);
    rca.points.insert(rca.points.begin(), ostium_r);
    rca.radii.insert(rca.radii.begin(), 2.3);
    v.push_back(rca);
    v.push_back(curve("PDA", {{-185, -55}, {-185, -30}, {-183, -5}, {-180, 20}}, 1.3, 0.7));
    return v;
}

// Volume of a sphere of radius r under the smooth-edge rule: ∫ 4πs² edge(s − r) ds, the inner
// ball exactly, the edge band by composite Simpson (exact to ~1e-12 for this polynomial).
double smooth_sphere_volume(double r) {
    const double w = kEdgeHalfWidthMm;
    const double a = std::max(0.0, r - w), b = r + w;
    double v = 4.0 / 3.0 * std::numbers::pi * a * a * a;
    const int n = 400;
    const double h = (b - a) / n;
    double sum = 0.0;
    for (int i = 0; i <= n; ++i) {
        const double s = a + i * h;
        const double c = i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0);
        sum += c * 4.0 * std::numbers::pi * s * s * edge_weight(s - r);
    }
    return v + sum * h / 3.0;
}

void add_plaques(Model& m, const std::vector<Vessel>& v, std::vector<Plaque>& out) {
    struct Spec {
        std::size_t vessel, point;
        bool calcified;
        double radius, hu;
    };
    const Spec specs[] = {{0, 2, true, 1.6, 800.0}, {1, 1, true, 1.8, 650.0},
                          {1, 3, false, 1.4, 30.0}, {4, 2, true, 1.2, 900.0},
                          {7, 3, true, 2.0, 700.0}, {7, 4, false, 1.6, 25.0}};
    for (const Spec& s : specs) {
        const Vessel& ves = v[s.vessel];
        const Vec3 c = ves.points[s.point];
        const Vec3 t =
            ves.points[std::min(s.point + 1, ves.points.size() - 1)] - ves.points[s.point - 1];
        const Vec3 n = core::normalized(cross(t, Vec3{0.3, 0.5, 0.8}));
        Plaque p;
        p.vessel = ves.name;
        p.calcified = s.calcified;
        p.centre = c + (0.6 * ves.radii[s.point]) * n;
        p.radius_mm = s.radius;
        p.hu = s.hu;
        p.volume_mm3 = smooth_sphere_volume(s.radius);
        p.calcium_mass_mg = s.calcified ? kCalciumMgPerMm3Hu * s.hu * p.volume_mm3 : 0.0;
        p.structure =
            m.paint(m.ellipsoid(p.centre, {s.radius, s.radius, s.radius}), s.hu,
                    std::string(s.calcified ? "calcified" : "soft") + " plaque " + ves.name);
        out.push_back(p);
    }
}

void lungs(Model& m, double hu) {
    Model::Id lung[2];
    int i = 0;
    for (double s : {-1.0, 1.0}) {
        lung[i] = m.superquadric({66 * s, 12, 0}, {62, 72, 260}, 2.6);
        m.paint(lung[i], -860.0, s < 0 ? "right lung" : "left lung");
        ++i;
    }
    // Arterial trees from each hilum, kept inside their lung.
    for (int k = 0; k < 2; ++k) {
        const double s = k == 0 ? -1.0 : 1.0;
        const std::size_t before = m.structures();
        branch(m, {52 * s, 22, 40}, core::normalized({0.45 * s, 0.1, 0.9}), 28, 5.0, hu, 6, 1);
        branch(m, {52 * s, 24, 36}, core::normalized({0.5 * s, 0.3, -0.8}), 32, 5.5, hu, 6, 2);
        branch(m, {55 * s, 10, 38}, core::normalized({0.6 * s, -0.6, -0.2}), 26, 4.5, hu, 6, 3);
        m.clip(before, lung[k]);
    }
}

}  // namespace

Model make_chest(bool cta, std::vector<Plaque>& plaques) {
    const Contrast c = cta ? Contrast{450, 320, 430, 300, 450, 330, 420, 250}
                           : Contrast{40, 40, 40, 40, 42, 40, 40, 40};
    Model m;
    body_wall(m);
    lungs(m, c.pulmonary);
    ribs(m);
    spine(m);
    m.paint(m.cylinder({0, 5, 0}, 36, 70, 300), -90.0, "mediastinal fat");
    const HeartFrame f = heart_frame();
    auto L = [&](Vec3 local) { return f.world(local); };
    m.paint(m.ellipsoid(L({0, 0, 4}), {54, 51, 66}, f.rot), -90.0, "pericardial fat");
    m.paint(m.ellipsoid(L({0, 0, 6}), kMyo, f.rot), cta ? 100.0 : 50.0, "myocardium");
    m.paint(m.ellipsoid(L({-20, 8, -52}), {28.5, 26.5, 20.5}, f.rot), cta ? 100.0 : 50.0,
            "left atrial wall");
    m.paint(m.ellipsoid(L({-20, 8, -52}), {26, 24, 18}, f.rot), c.la, "left atrium");
    m.paint(m.ellipsoid(L({2, -30, -46}), {24.5, 22.5, 24.5}, f.rot), cta ? 100.0 : 50.0,
            "right atrial wall");
    m.paint(m.ellipsoid(L({2, -30, -46}), {22, 20, 22}, f.rot), c.ra, "right atrium");
    m.paint(m.subtract(m.ellipsoid(L({14, -16, 0}), {24, 22, 40}, f.rot),
                       m.ellipsoid(L({-4, 8, 8}), {31, 30, 48}, f.rot)),
            c.rv, "right ventricle");
    m.paint(m.ellipsoid(L({-4, 8, 10}), {20, 19, 38}, f.rot), c.lv, "left ventricle");
    const Vec3 root = L({5, -2, -60});
    m.paint(m.tube({root,
                    root + Vec3{-3, -8, 15},
                    root + Vec3{-8, -8, 45},
                    {-5, 0, 100},
                    {12, 30, 108},
                    {26, 48, 90},
                    {28, 50, 60},
                    {28, 50, 0},
                    {26, 50, -100},
                    {24, 50, -300}},
                   {15, 14, 14, 13, 12, 11.5, 11, 11, 11, 11}),
            c.aorta, "aorta");
    const Vec3 rvot = L({34, -12, -40});
    const Vec3 bif{2, 8, 50};
    m.paint(m.tube({rvot, rvot + Vec3{3, -3, 16}, bif}, {13, 13, 13}), c.pulmonary,
            "pulmonary trunk");
    for (double s : {-1.0, 1.0})
        m.paint(m.tube({bif, {28 * s, 18, 48}, {52 * s, 22, 40}}, {10, 9, 8}), c.pulmonary,
                s < 0 ? "right pulmonary artery" : "left pulmonary artery");
    m.paint(m.tube({L({2, -30, -60}), {-38, 5, 60}, {-38, 5, 200}}, {10, 10, 10}), c.vein,
            "superior vena cava");
    const std::vector<Vessel> cor = coronaries(f, root);
    for (const Vessel& v : cor) m.paint(m.tube(v.points, v.radii), c.coronary, v.name);
    add_plaques(m, cor, plaques);
    m.finish();
    return m;
}

}  // namespace planecast::phantom::anatomy
