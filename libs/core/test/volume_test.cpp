// SPDX-License-Identifier: Apache-2.0 — volume storage, layout and validation.
#include <limits>

#include <gtest/gtest.h>

#include <planecast/core/error.hpp>
#include <planecast/core/volume.hpp>

namespace planecast::core {
namespace {

Geometry small_geometry() {
    Geometry g;
    g.extent = {3, 4, 5};
    g.spacing = {0.5, 0.5, 2.0};
    return g;
}

TEST(Volume, LayoutIsXFastest) {
    Volume v = Volume::make_int16(small_geometry());
    EXPECT_EQ(v.linear_index(1, 0, 0), 1u);
    EXPECT_EQ(v.linear_index(0, 1, 0), 3u);
    EXPECT_EQ(v.linear_index(0, 0, 1), 12u);
    v.set(2, 3, 4, -1024.4);
    EXPECT_EQ(v.int16()[v.linear_index(2, 3, 4)], -1024);
    EXPECT_EQ(v.size(), 60u);
    EXPECT_EQ(v.bytes(), 120u);
}

TEST(Volume, Int16SetSaturates) {
    Volume v = Volume::make_int16(small_geometry());
    v.set(0, 0, 0, 1e9);
    v.set(1, 0, 0, -1e9);
    EXPECT_EQ(v.at(0, 0, 0), 32767);
    EXPECT_EQ(v.at(1, 0, 0), -32768);
}

TEST(Volume, WrongTypedAccessIsACheckFailure) {
    Volume v = Volume::make_float(small_geometry(), 1.5f);
    EXPECT_DOUBLE_EQ(v.at(1, 1, 1), 1.5);
    EXPECT_THROW(v.int16(), Error);
}

TEST(Validate, RejectsBadGeometryBeforeAllocating) {
    Geometry g = small_geometry();
    g.extent = {65535, 65535, 5000};
    try {
        (void)Volume::make_int16(g);
        FAIL() << "expected LimitExceeded";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), Errc::LimitExceeded);
    }
    g = small_geometry();
    g.spacing.z = -1.0;
    EXPECT_THROW(validate(g, "x"), Error);
    g = small_geometry();
    g.extent[1] = 0;
    EXPECT_THROW(validate(g, "x"), Error);
    g = small_geometry();
    g.direction = Mat3::from_columns({1, 0, 0}, {1, 0, 0}, {0, 0, 1});
    EXPECT_THROW(validate(g, "x"), Error);
    g = small_geometry();
    g.origin.x = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(validate(g, "x"), Error);
}

}  // namespace
}  // namespace planecast::core
