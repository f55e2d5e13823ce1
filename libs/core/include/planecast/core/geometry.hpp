// SPDX-License-Identifier: Apache-2.0 — planecast/core/geometry.hpp: LPS vectors, 3×3 matrices,
// affine index↔patient transforms and rays (SPEC §2). Header-only value types.
#pragma once

#include <array>
#include <cmath>
#include <optional>

namespace planecast::core {

/// A 3-vector in double precision: an LPS position or direction in mm, or a continuous index.
struct Vec3 {
    double x = 0.0, y = 0.0, z = 0.0;

    constexpr double operator[](int i) const noexcept { return i == 0 ? x : (i == 1 ? y : z); }
    constexpr double& operator[](int i) noexcept { return i == 0 ? x : (i == 1 ? y : z); }
    friend constexpr bool operator==(const Vec3&, const Vec3&) = default;
};

constexpr Vec3 operator+(Vec3 a, Vec3 b) noexcept { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
constexpr Vec3 operator-(Vec3 a, Vec3 b) noexcept { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
constexpr Vec3 operator-(Vec3 a) noexcept { return {-a.x, -a.y, -a.z}; }
constexpr Vec3 operator*(double s, Vec3 a) noexcept { return {s * a.x, s * a.y, s * a.z}; }
constexpr Vec3 operator*(Vec3 a, double s) noexcept { return s * a; }
constexpr Vec3 operator/(Vec3 a, double s) noexcept { return {a.x / s, a.y / s, a.z / s}; }
constexpr double dot(Vec3 a, Vec3 b) noexcept { return a.x * b.x + a.y * b.y + a.z * b.z; }
constexpr Vec3 cross(Vec3 a, Vec3 b) noexcept {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(Vec3 a) noexcept { return std::sqrt(dot(a, a)); }
/// Unit vector along a; a zero vector stays zero.
inline Vec3 normalized(Vec3 a) noexcept {
    const double n = norm(a);
    return n > 0.0 ? a / n : a;
}

/// A 3×3 matrix, row-major storage; `m(r, c)` is row r, column c.
struct Mat3 {
    std::array<double, 9> e{1, 0, 0, 0, 1, 0, 0, 0, 1};

    constexpr double operator()(int r, int c) const noexcept { return e[r * 3 + c]; }
    constexpr double& operator()(int r, int c) noexcept { return e[r * 3 + c]; }
    constexpr Vec3 column(int c) const noexcept { return {e[c], e[3 + c], e[6 + c]}; }
    constexpr Vec3 row(int r) const noexcept { return {e[r * 3], e[r * 3 + 1], e[r * 3 + 2]}; }

    static constexpr Mat3 identity() noexcept { return {}; }
    /// The matrix whose columns are a, b, c (e.g. the three index axes in LPS).
    static constexpr Mat3 from_columns(Vec3 a, Vec3 b, Vec3 c) noexcept {
        return {{a.x, b.x, c.x, a.y, b.y, c.y, a.z, b.z, c.z}};
    }
    static constexpr Mat3 diagonal(Vec3 d) noexcept { return {{d.x, 0, 0, 0, d.y, 0, 0, 0, d.z}}; }
    friend constexpr bool operator==(const Mat3&, const Mat3&) = default;
};

constexpr Vec3 operator*(const Mat3& m, Vec3 v) noexcept {
    return {dot(m.row(0), v), dot(m.row(1), v), dot(m.row(2), v)};
}
constexpr Mat3 operator*(const Mat3& a, const Mat3& b) noexcept {
    Mat3 r;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) r(i, j) = dot(a.row(i), b.column(j));
    return r;
}
constexpr Mat3 transpose(const Mat3& m) noexcept {
    return Mat3::from_columns(m.row(0), m.row(1), m.row(2));
}
constexpr double determinant(const Mat3& m) noexcept {
    return dot(m.row(0), cross(m.row(1), m.row(2)));
}
/// Inverse by the adjugate; nullopt when |det| is below `eps` times the product of row norms.
std::optional<Mat3> inverse(const Mat3& m, double eps = 1e-12) noexcept;

/// x ↦ linear·x + translation. Used for index→patient (mm) and its inverse.
struct Affine {
    Mat3 linear;
    Vec3 translation;

    constexpr Vec3 apply(Vec3 p) const noexcept { return linear * p + translation; }
    constexpr Vec3 apply_vector(Vec3 v) const noexcept { return linear * v; }
};
/// a∘b: first b, then a.
constexpr Affine compose(const Affine& a, const Affine& b) noexcept {
    return {a.linear * b.linear, a.linear * b.translation + a.translation};
}
std::optional<Affine> inverse(const Affine& a) noexcept;

/// A ray o + t·d; t is the distance along d in the units of o (mm in LPS when d is unit).
struct Ray {
    Vec3 origin;
    Vec3 direction;

    constexpr Vec3 at(double t) const noexcept { return origin + t * direction; }
};
constexpr Ray transform(const Affine& a, const Ray& r) noexcept {
    return {a.apply(r.origin), a.apply_vector(r.direction)};
}

}  // namespace planecast::core
