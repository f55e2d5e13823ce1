// SPDX-License-Identifier: Apache-2.0 — libs/phantom/test/phantom_test.cpp: the analytic phantoms
// have the documented values, smooth edges, an exact test sphere, and fast sampling.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include <planecast/phantom/phantom.hpp>

namespace {

using planecast::core::Vec3;
using planecast::phantom::Anatomy;
using planecast::phantom::hu_at;

TEST(Phantom, ParsesAnatomyNames) {
    EXPECT_EQ(planecast::phantom::parse_anatomy("head"), Anatomy::Head);
    EXPECT_EQ(planecast::phantom::parse_anatomy("heart"), Anatomy::Heart);
    EXPECT_FALSE(planecast::phantom::parse_anatomy("knee"));
    EXPECT_STREQ(planecast::phantom::to_string(Anatomy::Heart), "heart");
}

TEST(Phantom, HeadHasTheIssueTissueValues) {
    EXPECT_EQ(hu_at(Anatomy::Head, {0, 0, 200}), -1000.0);  // air above the head
    EXPECT_EQ(hu_at(Anatomy::Head, {200, 0, 0}), -1000.0);  // air beside it
    EXPECT_EQ(hu_at(Anatomy::Head, {67, 0, 8}), 1000.0);    // skull shell
    EXPECT_EQ(hu_at(Anatomy::Head, {0, -40, 50}), 30.0);    // white matter
    EXPECT_EQ(hu_at(Anatomy::Head, {-58, 0, 10}), 38.0);    // grey matter
    EXPECT_EQ(hu_at(Anatomy::Head, {11, -2, 22}), 5.0);     // lateral ventricle
    EXPECT_EQ(hu_at(Anatomy::Head, {38, 18, 35}), 70.0);    // haemorrhage
    EXPECT_EQ(hu_at(Anatomy::Head, {0, 0, 86}), 300.0);     // superior sagittal sinus
}

TEST(Phantom, HeartHasTheIssueTissueValues) {
    EXPECT_EQ(hu_at(Anatomy::Heart, {-90, 8, 0}), -850.0);   // right lung
    EXPECT_EQ(hu_at(Anatomy::Heart, {22, -8, -8}), 350.0);   // left ventricle (contrast)
    EXPECT_EQ(hu_at(Anatomy::Heart, {0, 62, 0}), 700.0);     // vertebral body
    EXPECT_EQ(hu_at(Anatomy::Heart, {135, 0, 0}), -100.0);   // subcutaneous fat
    EXPECT_EQ(hu_at(Anatomy::Heart, {0, 0, 0}), 40.0);       // myocardium (septum)
    EXPECT_EQ(hu_at(Anatomy::Heart, {0, 200, 0}), -1000.0);  // air behind the back
}

TEST(Phantom, HeartSphereIsExactInEveryDirection) {
    using planecast::phantom::kHeartSphereCentre;
    using planecast::phantom::kHeartSphereRadiusMm;
    EXPECT_EQ(hu_at(Anatomy::Heart, kHeartSphereCentre), planecast::phantom::kHeartSphereHu);
    std::mt19937 rng(5);
    std::normal_distribution<double> n;
    for (int i = 0; i < 200; ++i) {
        const Vec3 d = planecast::core::normalized({n(rng), n(rng), n(rng)});
        // On the surface the smooth edge is exactly half way between sphere and lung.
        const double surface = hu_at(Anatomy::Heart, kHeartSphereCentre + kHeartSphereRadiusMm * d);
        EXPECT_NEAR(surface, 0.5 * (100.0 - 850.0), 1e-9);
        EXPECT_EQ(hu_at(Anatomy::Heart, kHeartSphereCentre + (kHeartSphereRadiusMm + 1.0) * d),
                  -850.0);
        EXPECT_EQ(hu_at(Anatomy::Heart, kHeartSphereCentre + (kHeartSphereRadiusMm - 1.0) * d),
                  100.0);
    }
}

TEST(Phantom, EdgesAreSmoothAndValuesBounded) {
    // Max contrast 2000 HU over a 1.5 mm quintic edge: slope <= 2000 * 1.875 / 1.5 HU/mm.
    constexpr double kMaxSlopeHuPerMm = 2000.0 * 1.875 / 1.5, kStep = 0.01;
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-110.0, 110.0);
    for (Anatomy a : {Anatomy::Head, Anatomy::Heart})
        for (int i = 0; i < 20000; ++i) {
            const Vec3 p{u(rng), u(rng), u(rng)};
            const double v = hu_at(a, p);
            ASSERT_GE(v, -1000.0);
            ASSERT_LE(v, 1000.0);
            for (Vec3 d : {Vec3{kStep, 0, 0}, Vec3{0, kStep, 0}, Vec3{0, 0, kStep}})
                ASSERT_LE(std::abs(hu_at(a, p + d) - v), kMaxSlopeHuPerMm * kStep * 1.5)
                    << "at " << p.x << "," << p.y << "," << p.z;
        }
}

TEST(Phantom, BatchEvaluationIsBitIdenticalToPointEvaluation) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-120.0, 120.0);
    for (Anatomy a : {Anatomy::Head, Anatomy::Heart})
        for (int row = 0; row < 50; ++row) {
            // A row of points crossing many shapes, as an image row does.
            const Vec3 start{u(rng), u(rng), u(rng) * 0.4}, step{0.9, 0.05, 0.01};
            std::vector<Vec3> points;
            for (int i = 0; i < 256; ++i) points.push_back(start + double(i) * step);
            std::vector<double> batch(points.size()), slab(points.size());
            planecast::phantom::hu_at(a, points, batch);
            planecast::phantom::hu_slab(a, points, {0, 0.6, 0.8}, 3.0, 5, slab);
            for (std::size_t i = 0; i < points.size(); ++i) {
                ASSERT_EQ(batch[i], hu_at(a, points[i]));
                ASSERT_EQ(slab[i],
                          planecast::phantom::hu_slab(a, points[i], {0, 0.6, 0.8}, 3.0, 5));
            }
        }
}

TEST(Phantom, SampleMatchesHuAtVoxelCentres) {
    planecast::core::Geometry g;
    g.extent = {9, 7, 5};
    g.spacing = {20, 25, 30};
    g.origin = {-80, -75, -60};
    const planecast::core::Volume v = planecast::phantom::sample(Anatomy::Head, g);
    const auto m = g.index_to_patient();
    for (int k = 0; k < 5; ++k)
        for (int j = 0; j < 7; ++j)
            for (int i = 0; i < 9; ++i)
                EXPECT_EQ(v.at(i, j, k),
                          static_cast<float>(
                              hu_at(Anatomy::Head, m.apply({double(i), double(j), double(k)}))));
}

TEST(Phantom, PartialVolumeAveragesAlongTheNormal) {
    const Vec3 z{0, 0, 1};
    // Inside a uniform region the slab mean is the value itself.
    EXPECT_NEAR(planecast::phantom::hu_slab(Anatomy::Head, {0, -40, 50}, z, 4.0, 5), 30.0, 1e-9);
    // Across the top of the skull (outer surface at z = 96) it mixes bone and scalp.
    const double pv = planecast::phantom::hu_slab(Anatomy::Head, {0, 0, 96}, z, 6.0, 8);
    EXPECT_GT(pv, 40.0);
    EXPECT_LT(pv, 1000.0);
    // A thin slab converges to the point value.
    EXPECT_NEAR(planecast::phantom::hu_slab(Anatomy::Head, {0, 0, 96}, z, 1e-6, 3),
                hu_at(Anatomy::Head, {0, 0, 96}), 1e-3);
    // The slab mean is the mean of closely spaced point samples.
    double mean = 0.0;
    constexpr int kN = 4000;
    for (int i = 0; i < kN; ++i) mean += hu_at(Anatomy::Head, {0, 0, 93 + 6.0 * (i + 0.5) / kN});
    EXPECT_NEAR(pv, mean / kN, 2.0);

    planecast::core::Geometry g;
    g.extent = {4, 4, 3};
    g.spacing = {2, 2, 3};
    g.origin = {-4, -44, 47};
    const auto v = planecast::phantom::sample_partial_volume(Anatomy::Head, g, 3.0, 4);
    EXPECT_NEAR(v.at(1, 1, 1), 30.0, 1e-4);
}

}  // namespace
