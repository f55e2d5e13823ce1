// SPDX-License-Identifier: Apache-2.0 — libs/phantom/test/anatomy_test.cpp: the anatomical head
// and chest have their tissue values where the anatomy says, agree with brute-force evaluation,
// and their plaques hold the declared volume and calcium mass.
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include <planecast/phantom/model.hpp>
#include <planecast/phantom/phantom.hpp>

namespace {

using planecast::core::Vec3;
using planecast::phantom::Anatomy;
using planecast::phantom::hu_at;

TEST(Anatomy, ParsesTheNewNames) {
    EXPECT_EQ(planecast::phantom::parse_anatomy("head-ct"), Anatomy::HeadCt);
    EXPECT_EQ(planecast::phantom::parse_anatomy("chest-cta"), Anatomy::ChestCta);
    EXPECT_STREQ(planecast::phantom::to_string(Anatomy::ChestCt), "chest-ct");
    EXPECT_TRUE(planecast::phantom::is_head(Anatomy::HeadCt));
    EXPECT_FALSE(planecast::phantom::is_head(Anatomy::ChestCta));
    EXPECT_EQ(planecast::phantom::model(Anatomy::Head), nullptr);
}

TEST(Anatomy, HeadHasTablesDiploeTeethAndAir) {
    EXPECT_EQ(hu_at(Anatomy::HeadCt, {0, 0, 200}), -1000.0);
    EXPECT_EQ(hu_at(Anatomy::HeadCt, {0, 2, 104}), 1800.0);     // outer table at the vertex
    EXPECT_EQ(hu_at(Anatomy::HeadCt, {0, 3.5, 100.7}), 550.0);  // diploë
    const double a = -6.0 * 3.14159265358979 / 180.0;           // an upper incisor's enamel
    const double enamel = hu_at(Anatomy::HeadCt, {30 * std::sin(a), -38 - 30 * std::cos(a), -72.2});
    EXPECT_GE(enamel, 2500.0);
    EXPECT_LE(enamel, 3000.0);
    EXPECT_EQ(hu_at(Anatomy::HeadCt, {25, -58, -50}), -1000.0);  // maxillary sinus
    EXPECT_EQ(hu_at(Anatomy::HeadCt, {30, -76.5, -20}), 120.0);  // lens
    EXPECT_EQ(hu_at(Anatomy::HeadCt, {0, 22, 12}), 350.0);       // pineal calcification
    const double brain = hu_at(Anatomy::HeadCt, {30, 20, 40});
    EXPECT_GE(brain, 8.0);
    EXPECT_LE(brain, 38.0);
}

TEST(Anatomy, ChestHasContrastOnlyWhenDeclared) {
    const Vec3 aorta{28, 50, 0};  // descending aorta
    EXPECT_EQ(hu_at(Anatomy::ChestCta, aorta), 450.0);
    EXPECT_EQ(hu_at(Anatomy::ChestCt, aorta), 42.0);
    EXPECT_EQ(hu_at(Anatomy::ChestCta, {-100, 10, 0}), -860.0);  // right lung
    EXPECT_EQ(hu_at(Anatomy::ChestCta, {0, 78, 80}), 230.0);     // vertebral cancellous bone
}

TEST(Anatomy, HierarchyMatchesBruteForceBitForBit) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-150, 150);
    for (Anatomy a : {Anatomy::HeadCt, Anatomy::ChestCta}) {
        const planecast::phantom::Model& m = *planecast::phantom::model(a);
        EXPECT_GT(m.structures(), 150u);
        // Rows as the sampler evaluates them (chunks culled by distance bounds).
        for (double z = -100; z <= 100; z += 29.3)
            for (double y = -120; y <= 120; y += 14.9) {
                std::vector<Vec3> row;
                for (int i = 0; i < 256; ++i) row.push_back({-124.5 + 0.973 * i, y, z});
                std::vector<double> out(row.size());
                m.hu_at(row, -1000.0, out);
                for (std::size_t i = 0; i < row.size(); ++i)
                    ASSERT_EQ(out[i], m.hu_at_brute_force(row[i], -1000.0)) << to_string(a);
            }
        for (int i = 0; i < 3000; ++i) {
            const Vec3 p{u(rng), u(rng), 0.8 * u(rng)};
            ASSERT_EQ(m.hu_at(p, -1000.0), m.hu_at_brute_force(p, -1000.0))
                << to_string(a) << " " << p.x << " " << p.y << " " << p.z;
        }
    }
}

// The plaque in the truth: weight w = (hu − hu without it) / (plaque HU − hu without it),
// integrated on a 0.2 mm grid, gives the volume; the calcium mass is c_HA · HU · that volume.
TEST(Anatomy, PlaquesHoldTheirDeclaredVolumeAndCalciumMass) {
    for (Anatomy a : {Anatomy::ChestCt, Anatomy::ChestCta}) {
        const planecast::phantom::Model& m = *planecast::phantom::model(a);
        const auto plaques = planecast::phantom::plaques(a);
        ASSERT_EQ(plaques.size(), 6u);
        int calcified = 0;
        for (const auto& p : plaques) {
            const double h = 0.2, reach = p.radius_mm + 1.0;
            double volume = 0.0, mass = 0.0;
            for (double z = -reach; z <= reach; z += h)
                for (double y = -reach; y <= reach; y += h)
                    for (double x = -reach; x <= reach; x += h) {
                        const Vec3 q = p.centre + Vec3{x, y, z};
                        const double under = m.hu_at_without(q, -1000.0, p.structure);
                        const double w = (hu_at(a, q) - under) / (p.hu - under);
                        volume += w * h * h * h;
                        if (p.calcified)
                            mass += planecast::phantom::kCalciumMgPerMm3Hu * p.hu * w * h * h * h;
                    }
            std::printf("%s %s plaque: volume %.4f / %.4f mm3, calcium %.5f / %.5f mg\n",
                        to_string(a), p.vessel.c_str(), volume, p.volume_mm3, mass,
                        p.calcium_mass_mg);
            EXPECT_NEAR(volume, p.volume_mm3, 0.01 * p.volume_mm3) << p.vessel;
            EXPECT_NEAR(mass, p.calcium_mass_mg, 0.01 * p.calcium_mass_mg + 1e-12) << p.vessel;
            EXPECT_GT(p.volume_mm3, 4.0 / 3.0 * 3.14159 * std::pow(p.radius_mm - 0.75, 3));
            calcified += p.calcified;
        }
        EXPECT_EQ(calcified, 4);
    }
}

}  // namespace
