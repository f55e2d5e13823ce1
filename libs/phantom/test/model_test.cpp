// SPDX-License-Identifier: Apache-2.0 — libs/phantom/test/model_test.cpp: every primitive of
// phantom::Model against its closed form, CSG and blends, and the BVH against brute force.
#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include <planecast/core/error.hpp>
#include <planecast/phantom/model.hpp>
#include <planecast/phantom/phantom.hpp>

namespace {

using planecast::core::Mat3;
using planecast::core::Vec3;
using planecast::phantom::edge_weight;
using planecast::phantom::Model;
using planecast::phantom::rotation_zyx;

Vec3 random_point(std::mt19937& rng, double half) {
    std::uniform_real_distribution<double> u(-half, half);
    return {u(rng), u(rng), u(rng)};
}

TEST(Model, SphereAndEllipsoidMatchTheirClosedForms) {
    std::mt19937 rng(1);
    Model m;
    const Mat3 r = rotation_zyx(30, 20, 10);
    const auto e = m.ellipsoid({5, -3, 2}, {20, 12, 8}, r);
    const auto s = m.ellipsoid({1, 2, 3}, {9, 9, 9});
    m.paint(e, 100, "e");
    m.finish();
    for (int i = 0; i < 2000; ++i) {
        const Vec3 p = random_point(rng, 25);
        const Vec3 q = r * (p - Vec3{5, -3, 2});
        const Vec3 u{q.x / 20, q.y / 12, q.z / 8};
        const double f = std::sqrt(dot(u, u));
        const double g = std::sqrt(u.x * u.x / 400 + u.y * u.y / 144 + u.z * u.z / 64);
        EXPECT_NEAR(m.distance(e, p), (f - 1) * f / g, 1e-9);
        EXPECT_NEAR(m.distance(s, p), norm(p - Vec3{1, 2, 3}) - 9.0, 1e-9);
        EXPECT_NEAR(m.hu_at(p, -1000), -1000 + 1100 * edge_weight((f - 1) * f / g), 1e-9);
    }
}

TEST(Model, SuperquadricMatchesItsClosedForm) {
    std::mt19937 rng(2);
    Model m;
    const auto q = m.superquadric({0, 0, 0}, {10, 6, 4}, 4.0);
    EXPECT_NEAR(m.distance(q, {12, 0, 0}), 2.0, 1e-12);  // on an axis: exact distance
    EXPECT_NEAR(m.distance(q, {0, -5, 0}), -1.0, 1e-12);
    for (int i = 0; i < 2000; ++i) {
        const Vec3 p = random_point(rng, 14);
        const double a = std::abs(p.x) / 10, b = std::abs(p.y) / 6, c = std::abs(p.z) / 4;
        const double f = std::pow(std::pow(a, 4) + std::pow(b, 4) + std::pow(c, 4), 0.25);
        const double gx = std::pow(a / f, 3) / 10, gy = std::pow(b / f, 3) / 6,
                     gz = std::pow(c / f, 3) / 4;
        EXPECT_NEAR(m.distance(q, p), (f - 1) / std::sqrt(gx * gx + gy * gy + gz * gz), 1e-9);
    }
}

TEST(Model, BoxTorusAndCylinderAreExactDistances) {
    std::mt19937 rng(3);
    Model m;
    const auto b = m.box({0, 0, 0}, {5, 3, 2});
    const auto t = m.torus({0, 0, 0}, 10, 2);
    const auto c = m.cylinder({0, 0, 0}, 4, 4, 6);
    for (int i = 0; i < 2000; ++i) {
        const Vec3 p = random_point(rng, 15);
        // Box: outside, distance to the clamped point; inside, minus the nearest face.
        const Vec3 n{std::clamp(p.x, -5.0, 5.0), std::clamp(p.y, -3.0, 3.0),
                     std::clamp(p.z, -2.0, 2.0)};
        const double inside = std::min({5 - std::abs(p.x), 3 - std::abs(p.y), 2 - std::abs(p.z)});
        EXPECT_NEAR(m.distance(b, p), inside > 0 ? -inside : norm(p - n), 1e-12);
        EXPECT_NEAR(m.distance(t, p), std::hypot(std::hypot(p.x, p.y) - 10, p.z) - 2, 1e-12);
        const double rho = std::hypot(p.x, p.y) - 4, z = std::abs(p.z) - 6;
        const double dc =
            rho < 0 && z < 0 ? std::max(rho, z) : std::hypot(std::max(rho, 0.0), std::max(z, 0.0));
        EXPECT_NEAR(m.distance(c, p), dc, 1e-12);
    }
}

// Nearest point on a span by dense sampling: the brute-force reference of the Newton search.
double tube_reference(const std::vector<Vec3>& pts, const std::vector<double>& r, Vec3 p) {
    const std::size_t n = pts.size();
    auto at = [&](std::ptrdiff_t i) {
        if (i < 0) return 2.0 * pts[0] - pts[1];
        if (i >= std::ptrdiff_t(n)) return 2.0 * pts[n - 1] - pts[n - 2];
        return pts[std::size_t(i)];
    };
    double best = 1e300;
    for (std::size_t i = 0; i + 1 < n; ++i) {
        const std::ptrdiff_t k = std::ptrdiff_t(i);
        const Vec3 p0 = at(k - 1), p1 = at(k), p2 = at(k + 1), p3 = at(k + 2);
        double span_best = 1e300, span_u = 0;
        for (int j = 0; j <= 50000; ++j) {
            const double u = j / 50000.0, u2 = u * u, u3 = u2 * u;
            const Vec3 c =
                0.5 * ((2.0 * p1) + u * (p2 - p0) + u2 * (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) +
                       u3 * (3.0 * p1 - p0 - 3.0 * p2 + p3));
            const double d = norm(p - c);
            if (d < span_best) {
                span_best = d;
                span_u = u;
            }
        }
        best = std::min(best, span_best - (r[i] + span_u * (r[i + 1] - r[i])));
    }
    return best;
}

TEST(Model, TubeFollowsItsSplineWithVaryingRadius) {
    Model m;
    // Evenly spaced collinear points: a straight tube, so the distance is radial minus radius.
    const auto straight = m.tube({{0, 0, -20}, {0, 0, 0}, {0, 0, 20}}, {3, 3, 3});
    EXPECT_NEAR(m.distance(straight, {3.5, 0, 7}), 0.5, 1e-9);
    EXPECT_EQ(m.distance(straight, {9, 0, 7}), planecast::phantom::kEdgeHalfWidthMm);  // beyond
    EXPECT_NEAR(m.distance(straight, {0, 1, -13}), -2.0, 1e-9);
    const std::vector<Vec3> pts{{0, 0, 0}, {10, 5, 2}, {18, -3, 8}, {25, 4, 15}};
    const std::vector<double> r{3.0, 2.5, 1.5, 1.0};
    const auto curved = m.tube(pts, r);
    const auto alone = m.tube(pts, r);
    // Under a 4 mm blend the tube must be exact within 0.75 + 1.25·4 = 5.75 mm of its surface.
    m.blend(curved, m.ellipsoid({200, 0, 0}, {1, 1, 1}), 4.0);
    const double band = planecast::phantom::kEdgeHalfWidthMm + 5.0;
    std::mt19937 rng(4);
    int near = 0;
    for (int i = 0; i < 300; ++i) {
        const Vec3 p = Vec3{12, 1, 7} + random_point(rng, 14);
        const double ref = tube_reference(pts, r, p);
        // Alone, only the edge band matters: exact inside it, the band beyond.
        if (ref < planecast::phantom::kEdgeHalfWidthMm) {
            EXPECT_NEAR(m.distance(alone, p), ref, 2e-5);
        } else {
            EXPECT_GE(m.distance(alone, p), planecast::phantom::kEdgeHalfWidthMm - 2e-5);
        }
        if (ref >= band) {
            EXPECT_GE(m.distance(curved, p), band - 2e-5);
            continue;
        }
        ++near;
        EXPECT_NEAR(m.distance(curved, p), ref, 2e-5) << p.x << " " << p.y << " " << p.z;
    }
    EXPECT_GT(near, 30);
}

TEST(Model, CsgAndBlendsCombineDistances) {
    Model m;
    const auto a = m.ellipsoid({0, 0, 0}, {5, 5, 5});
    const auto b = m.ellipsoid({6, 0, 0}, {4, 4, 4});
    const auto u = m.unite(a, b), i = m.intersect(a, b), d = m.subtract(a, b);
    const auto s = m.blend(a, b, 2.0);
    std::mt19937 rng(5);
    for (int k = 0; k < 2000; ++k) {
        const Vec3 p = random_point(rng, 12);
        const double da = norm(p) - 5, db = norm(p - Vec3{6, 0, 0}) - 4;
        EXPECT_NEAR(m.distance(u, p), std::min(da, db), 1e-12);
        EXPECT_NEAR(m.distance(i, p), std::max(da, db), 1e-12);
        EXPECT_NEAR(m.distance(d, p), std::max(da, -db), 1e-12);
        const double h = std::max(2.0 - std::abs(da - db), 0.0) / 2.0;
        EXPECT_NEAR(m.distance(s, p), std::min(da, db) - h * h * 0.5, 1e-12);
        if (std::abs(da - db) >= 2.0) {
            EXPECT_EQ(m.distance(s, p), m.distance(u, p));
        }
    }
    // On the seam the blend fills in by k/4.
    EXPECT_NEAR(m.distance(s, {3.5, 4.0, 0}) - m.distance(u, {3.5, 4.0, 0}), -0.5, 0.3);
    EXPECT_THROW(m.blend(a, b, 50.0), planecast::Error);
}

TEST(Model, PaintingCoversEarlierStructuresWithTheSmoothEdge) {
    Model m;
    m.paint(m.ellipsoid({0, 0, 0}, {10, 10, 10}), 50, "big");
    m.paint(m.ellipsoid({4, 0, 0}, {3, 3, 3}), 500, "small");
    m.finish();
    EXPECT_EQ(m.hu_at({4, 0, 0}, -1000), 500);
    EXPECT_EQ(m.hu_at({-5, 0, 0}, -1000), 50);
    EXPECT_EQ(m.hu_at({20, 0, 0}, -1000), -1000);
    EXPECT_NEAR(m.hu_at({7, 0, 0}, -1000), 0.5 * (500 + 50), 1e-12);
    EXPECT_NEAR(m.hu_at_without({4, 0, 0}, -1000, 1), 50, 1e-12);
}

// Many random primitives: the hierarchy, the chunked batch and brute force agree bit for bit.
TEST(Model, HierarchyReturnsWhatBruteForceReturnsBitForBit) {
    std::mt19937 rng(6);
    std::uniform_real_distribution<double> u(-60, 60), s(1, 12), ang(0, 180);
    Model m;
    for (int i = 0; i < 400; ++i) {
        const Vec3 c{u(rng), u(rng), u(rng)};
        const Mat3 r = rotation_zyx(ang(rng), ang(rng), ang(rng));
        Model::Id id = 0;
        switch (i % 6) {
            case 0:
                id = m.ellipsoid(c, {s(rng), s(rng), s(rng)}, r);
                break;
            case 1:
                id = m.superquadric(c, {s(rng), s(rng), s(rng)}, 1.5 + (i % 5), r);
                break;
            case 2:
                id = m.box(c, {s(rng), s(rng), s(rng)}, r);
                break;
            case 3:
                id = m.torus(c, s(rng) + 3, 1.5, r);
                break;
            case 4:
                id = m.tube({c, c + Vec3{s(rng), 5, 2}, c + Vec3{2, s(rng), 9}}, {2, 1.5, 1});
                break;
            default:
                id = m.blend(m.cylinder(c, s(rng), s(rng), s(rng), r),
                             m.subtract(m.ellipsoid(c, {9, 6, 5}), m.box(c, {3, 3, 9})), 3.0);
        }
        m.paint(i % 7 == 0 ? m.fold(id, 1.0, 2.0) : id, double(i), "s");
    }
    m.finish();
    std::vector<Vec3> row;
    for (int i = 0; i < 20000; ++i) {
        const Vec3 p = random_point(rng, 70);
        ASSERT_EQ(m.hu_at(p, -1000), m.hu_at_brute_force(p, -1000));
    }
    for (int i = 0; i < 500; ++i) row.push_back(Vec3{-70 + 0.28 * i, 3.1, -7.2});
    std::vector<double> out(row.size());
    m.hu_at(row, -1000, out);
    for (std::size_t i = 0; i < row.size(); ++i)
        ASSERT_EQ(out[i], m.hu_at_brute_force(row[i], -1000));
}

}  // namespace

namespace {

// The envelope grid rests on lower_bound: never above the distance anywhere in the box.
TEST(Model, LowerBoundNeverExceedsTheDistanceInTheBox) {
    Model m;
    const auto e = m.ellipsoid({3, -2, 5}, {20, 35, 28});
    const auto c = m.cylinder({0, 10, -40}, 25, 30, 20);
    const auto u = m.unite(e, c);
    const auto b = m.box({-10, 20, 0}, {8, 5, 30});
    const auto csg = m.fold(m.blend(m.subtract(m.intersect(u, b), e), c, 3.0), 2.0, 2.5);
    std::mt19937 rng(8);
    std::uniform_real_distribution<double> pos(-90, 90), size(0.5, 12), t(0, 1);
    int informative = 0;
    for (int i = 0; i < 3000; ++i) {
        const Vec3 lo{pos(rng), pos(rng), pos(rng)};
        const planecast::phantom::Aabb box{lo, lo + Vec3{size(rng), size(rng), size(rng)}};
        for (const auto id : {e, c, u, b, csg}) {
            const double bound = m.lower_bound(id, box);
            informative += bound > 0.0;
            for (int k = 0; k < 8; ++k) {
                const Vec3 p =
                    box.lo + Vec3{t(rng) * (box.hi.x - box.lo.x), t(rng) * (box.hi.y - box.lo.y),
                                  t(rng) * (box.hi.z - box.lo.z)};
                ASSERT_LE(bound, m.distance(id, p) + 1e-9);
                ASSERT_GE(m.upper_bound(id, box), m.distance(id, p) - 1e-9);
            }
        }
    }
    EXPECT_GT(informative, 3000);
    EXPECT_EQ(m.lower_bound(m.ellipsoid({0, 0, 0}, {5, 5, 5}, rotation_zyx(10)), {}), -1e300);
}

}  // namespace
