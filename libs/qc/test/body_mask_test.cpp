// SPDX-License-Identifier: Apache-2.0 — libs/qc/test/body_mask_test.cpp: the body mask keeps the
// body, fills its holes and drops a table plate (apart, or bridged by a thin strap); the masked
// copy never writes the input.
#include <gtest/gtest.h>

#include <planecast/qc/body_mask.hpp>

namespace {

using namespace planecast;

core::Volume phantom_with_table(bool bridged) {
    core::Geometry g;
    g.extent = {96, 96, 10};
    g.spacing = {1.0, 1.0, 2.0};
    g.direction = core::Mat3::from_columns({1, 0, 0}, {0, 1, 0}, {0, 0, 1});
    core::Volume v = core::Volume::make_int16(g, -1000);
    for (std::int64_t k = 0; k < 10; ++k)
        for (std::int64_t j = 0; j < 96; ++j)
            for (std::int64_t i = 0; i < 96; ++i) {
                const double r = std::hypot(i - 48.0, j - 44.0);
                if (r < 30.0) v.set(i, j, k, r < 6.0 ? -900.0 : 40.0);  // an air pocket inside
                if (j >= 80 && j < 83 && i >= 5 && i < 91) v.set(i, j, k, 300.0);  // table 3 mm
                if (bridged && j >= 74 && j < 80 && i >= 47 && i < 49) v.set(i, j, k, 60.0);
            }
    return v;
}

void expect_table_gone(bool bridged) {
    const core::Volume v = phantom_with_table(bridged);
    const qc::BodyMask m = qc::body_mask(v);
    const auto at = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
        return m.inside[v.linear_index(i, j, k)] != 0;
    };
    EXPECT_TRUE(at(48, 44, 5)) << "the air pocket is filled";
    EXPECT_TRUE(at(48, 20, 5));
    EXPECT_TRUE(at(70, 44, 5));
    for (std::int64_t i = 5; i < 91; i += 5) EXPECT_FALSE(at(i, 81, 5)) << i;
    EXPECT_GT(m.removed_voxels, 86 * 3 * 10 - 1);
    const core::Volume masked = qc::masked_copy(v, m);
    EXPECT_EQ(masked.at(20, 81, 3), -1024.0);
    EXPECT_EQ(v.at(20, 81, 3), 300.0) << "the input is never written";
    EXPECT_EQ(masked.at(48, 30, 3), 40.0);
}

TEST(BodyMask, TableApartIsRemoved) { expect_table_gone(false); }
TEST(BodyMask, TableBridgedByAThinStrapIsRemoved) { expect_table_gone(true); }

}  // namespace
