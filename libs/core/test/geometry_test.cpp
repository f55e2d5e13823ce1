// SPDX-License-Identifier: Apache-2.0 — vector, matrix and affine transform contracts.
#include <gtest/gtest.h>

#include <planecast/core/geometry.hpp>
#include <planecast/core/volume.hpp>

namespace planecast::core {
namespace {

void expect_near(Vec3 a, Vec3 b, double tol = 1e-9) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

TEST(Vec3, CrossProductIsRightHanded) {
    expect_near(cross({1, 0, 0}, {0, 1, 0}), {0, 0, 1});
    EXPECT_DOUBLE_EQ(dot({1, 2, 3}, {4, -5, 6}), 12.0);
    EXPECT_DOUBLE_EQ(norm({3, 4, 0}), 5.0);
    expect_near(normalized({0, 0, 0}), {0, 0, 0});
}

TEST(Mat3, InverseTimesMatrixIsIdentityForNonOrthogonalMatrix) {
    // Columns of a sheared (gantry-tilted) direction: the third axis leans 18.5° in y.
    const double s = std::sin(0.3229), c = std::cos(0.3229);
    const Mat3 m = Mat3::from_columns({1, 0, 0}, {0, 0.9483237, -0.3173047}, {0, s, c});
    const auto inv = inverse(m);
    ASSERT_TRUE(inv.has_value());
    const Mat3 p = *inv * m;
    for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(p(r, k), r == k ? 1.0 : 0.0, 1e-12);
}

TEST(Mat3, SingularMatrixHasNoInverse) {
    const Mat3 m = Mat3::from_columns({1, 0, 0}, {0, 1, 0}, {1, 1, 0});
    EXPECT_FALSE(inverse(m).has_value());
    EXPECT_FALSE(inverse(Mat3::diagonal({0, 1, 1})).has_value());
}

TEST(Mat3, FromColumnsPlacesColumns) {
    const Mat3 m = Mat3::from_columns({1, 2, 3}, {4, 5, 6}, {7, 8, 9});
    expect_near(m.column(1), {4, 5, 6});
    expect_near(m.row(0), {1, 4, 7});
    expect_near(m * Vec3{1, 0, 0}, {1, 2, 3});
    EXPECT_EQ(transpose(transpose(m)), m);
}

TEST(Affine, IndexToPatientFollowsSpecFormula) {
    Geometry g;
    g.extent = {4, 5, 6};
    g.spacing = {0.5, 0.25, 2.0};
    g.origin = {-10, 20, 30};
    g.direction = Mat3::from_columns({0, 1, 0}, {-1, 0, 0}, {0, 0, 1});
    // p = origin + direction · diag(spacing) · (i, j, k)
    const Vec3 p = g.index_to_patient().apply({2, 4, 1});
    expect_near(p, {-10 - 0.25 * 4, 20 + 0.5 * 2, 30 + 2.0});
}

TEST(Affine, RoundTripThroughInverseOnObliqueShearedGeometry) {
    Geometry g;
    g.spacing = {0.486, 0.486, 0.7};
    g.origin = {-124.3, -98.1, 201.7};
    const Vec3 r = normalized({0.9, 0.3, 0.1});
    const Vec3 c = normalized(cross({0.1, -0.2, 1.0}, r));
    const Vec3 shear = normalized(cross(r, c) + Vec3{0, 0.4, 0});  // not orthogonal to r, c
    g.direction = Mat3::from_columns(r, c, shear);
    const Affine fwd = g.index_to_patient();
    const Affine back = g.patient_to_index();
    for (Vec3 idx : {Vec3{0, 0, 0}, Vec3{511, 511, 294}, Vec3{17.25, 3.5, 100.75}}) {
        expect_near(back.apply(fwd.apply(idx)), idx, 1e-9);
    }
    const Affine id = compose(back, fwd);
    for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(id.linear(i, k), i == k ? 1.0 : 0.0, 1e-12);
    EXPECT_FALSE(g.is_orthonormal());
}

TEST(Affine, ComposeAppliesRightOperandFirst) {
    const Affine scale{Mat3::diagonal({2, 2, 2}), {0, 0, 0}};
    const Affine shift{Mat3::identity(), {1, 0, 0}};
    expect_near(compose(scale, shift).apply({0, 0, 0}), {2, 0, 0});
    expect_near(compose(shift, scale).apply({0, 0, 0}), {1, 0, 0});
}

TEST(Ray, TransformMapsPointsConsistently) {
    const Affine a{Mat3::from_columns({0, 1, 0}, {-1, 0, 0}, {0, 0, 3}), {5, 6, 7}};
    const Ray world{{1, 2, 3}, {0.6, 0.8, 0}};
    const Ray idx = transform(a, world);
    for (double t : {0.0, 1.5, -2.0, 1e4}) expect_near(idx.at(t), a.apply(world.at(t)), 1e-9);
}

}  // namespace
}  // namespace planecast::core
