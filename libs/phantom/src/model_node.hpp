// SPDX-License-Identifier: Apache-2.0 — libs/phantom/src/model_node.hpp: the private node and
// spline records of planecast::phantom::Model (model.cpp, model_tube.cpp, model_bvh.cpp).
#pragma once

#include <vector>

#include <planecast/phantom/model.hpp>

namespace planecast::phantom {

enum class Op : std::uint8_t {
    Ellipsoid,
    Superquadric,
    Box,
    Torus,
    Cylinder,
    Tube,
    Union,
    Intersection,
    Difference,
    Blend,
    Fold
};

struct Model::Node {
    Op op = Op::Ellipsoid;
    bool aligned = true;  // rot is the identity: local = p − centre
    core::Vec3 centre;
    core::Mat3 rot;      // rows: local axes (world → local)
    core::Vec3 size;     // semi-axes, half extents, (major, minor) or (sx, sy, hz)
    core::Vec3 inv;      // 1 / semi-axes; fold: (1 / wavelength, 0, 0)
    double param = 0.0;  // superquadric exponent, blend radius, fold amplitude
    Id a = -1, b = -1;   // children; tube: a = spline index
    Aabb box;            // where distance < kEdgeHalfWidthMm can hold
};

// One span of a Catmull–Rom tube as a cubic c0 + c1 u + c2 u² + c3 u³ (u in [0, 1]) with a
// linear radius, and the box where it lies within the spline's band of the surface.
struct TubeSpan {
    core::Vec3 c0, c1, c2, c3;
    double r0 = 0.0, r1 = 0.0;
    Aabb hull;  // of the Bézier points
    Aabb box;   // hull grown by max(r0, r1) + band
};

struct Model::Spline {
    std::vector<TubeSpan> spans;
    double band = 0.0;
    void set_band(double b) noexcept;
};

double tube_distance(const Model::Spline& s, core::Vec3 p) noexcept;

}  // namespace planecast::phantom
