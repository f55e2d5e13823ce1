// SPDX-License-Identifier: Apache-2.0 — matrix and affine inverses for planecast/core/geometry.hpp.
#include <planecast/core/geometry.hpp>

namespace planecast::core {

std::optional<Mat3> inverse(const Mat3& m, double eps) noexcept {
    const double det = determinant(m);
    const double scale = norm(m.row(0)) * norm(m.row(1)) * norm(m.row(2));
    if (!std::isfinite(det) || std::abs(det) <= eps * scale || scale == 0.0) return std::nullopt;
    // Adjugate: the rows of the inverse are cross products of the columns' complements.
    const Vec3 c0 = m.column(0), c1 = m.column(1), c2 = m.column(2);
    const Vec3 r0 = cross(c1, c2), r1 = cross(c2, c0), r2 = cross(c0, c1);
    Mat3 inv;
    for (int c = 0; c < 3; ++c) {
        inv(0, c) = r0[c] / det;
        inv(1, c) = r1[c] / det;
        inv(2, c) = r2[c] / det;
    }
    return inv;
}

std::optional<Affine> inverse(const Affine& a) noexcept {
    const auto lin = inverse(a.linear);
    if (!lin) return std::nullopt;
    return Affine{*lin, -(*lin * a.translation)};
}

}  // namespace planecast::core
