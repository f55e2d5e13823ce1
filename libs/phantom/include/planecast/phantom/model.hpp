// SPDX-License-Identifier: Apache-2.0 — planecast/phantom/model.hpp: the analytic primitives
// (ellipsoids, superquadrics, boxes, tori, elliptic cylinders, tubes along cubic splines),
// CSG and smooth blends, painted in order and found through a bounding-volume hierarchy.
// The anatomical phantoms are built from these; docs/phantom.md describes the rules.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <planecast/core/geometry.hpp>

namespace planecast::phantom {

/// An axis-aligned box (LPS mm).
struct Aabb {
    core::Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    bool contains(core::Vec3 p) const noexcept {
        return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z &&
               p.z <= hi.z;
    }
    bool overlaps(const Aabb& b) const noexcept {
        return lo.x <= b.hi.x && hi.x >= b.lo.x && lo.y <= b.hi.y && hi.y >= b.lo.y &&
               lo.z <= b.hi.z && hi.z >= b.lo.z;
    }
    void add(core::Vec3 p) noexcept;
    void add(const Aabb& b) noexcept;
    Aabb grown(double mm) const noexcept;
};

/// The smooth-edge rule shared by every phantom: weight = edge(d), a C2 quintic step from 1 at
/// d = −kEdgeHalfWidthMm to 0 at d = +kEdgeHalfWidthMm (d: signed distance, negative inside).
double edge_weight(double signed_distance_mm) noexcept;

/// Largest smooth-blend radius a Model accepts (mm). A tube evaluates its distance exactly within
/// its band of the surface and reports the band farther away: the band is kEdgeHalfWidthMm, plus
/// 1.25·radius for every blend and |amplitude| for every fold above it (enough for the blend or
/// fold to be exact wherever the final weight is not 0).
inline constexpr double kMaxBlendMm = 4.0;

/// A rotation from Euler angles in degrees (about z, then y, then x), as the rows of the
/// world → local matrix the primitives take.
core::Mat3 rotation_zyx(double z_deg, double y_deg = 0.0, double x_deg = 0.0) noexcept;

/// A painted analytic model. Build shapes (each returns a handle), combine them with CSG, paint
/// the roots in order (later structures cover earlier ones), then call finish(). Evaluation is
/// thread-safe once finished.
///
/// Distances: ellipsoid d = (f − 1)·f / |∇f| with f = |q / semi| (exact for spheres, the rule of
/// the simple phantoms); superquadric f = (Σ|q_i / s_i|^e)^(1/e), d = (f − 1) / |∇f|; box, torus
/// and elliptic-cylinder caps exact; tube: |p − C(u*)| − r(u*) with C a Catmull–Rom spline, u*
/// the nearest centre-line point (Newton from the best of 8 samples per span) and r linear in u.
/// CSG: union min, intersection max, difference max(a, −b), blend the polynomial smooth-min.
class Model {
public:
    using Id = std::int32_t;

    Id ellipsoid(core::Vec3 centre, core::Vec3 semi, const core::Mat3& rot = {});
    Id superquadric(core::Vec3 centre, core::Vec3 semi, double exponent,
                    const core::Mat3& rot = {});
    Id box(core::Vec3 centre, core::Vec3 half, const core::Mat3& rot = {});
    /// Torus about the local z axis: ring radius `major`, tube radius `minor`.
    Id torus(core::Vec3 centre, double major, double minor, const core::Mat3& rot = {});
    /// Elliptic cylinder along local z with semi-axes (sx, sy) and half length hz (flat caps).
    Id cylinder(core::Vec3 centre, double sx, double sy, double hz, const core::Mat3& rot = {});
    /// Tube along the Catmull–Rom spline through `points` (≥ 2), radius per point (mm, > 0).
    Id tube(std::vector<core::Vec3> points, std::vector<double> radii);
    Id unite(Id a, Id b);
    Id intersect(Id a, Id b);
    Id subtract(Id a, Id b);                 ///< a without b
    Id blend(Id a, Id b, double radius_mm);  ///< smooth union, radius ≤ kMaxBlendMm
    /// Adds amplitude·s(x/λ)·s(y/λ)·s(z/λ) (world coordinates) to a's distance, s the parabolic
    /// sine 4v(1 − |v|), v = t/π wrapped to [−1, 1) (C1, within 0.06 of sin): procedural folds.
    Id fold(Id a, double amplitude_mm, double wavelength_mm);

    /// Paints `root` with value `hu` on top of everything painted before; returns its index.
    std::size_t paint(Id root, double hu, std::string name);
    /// Replaces the root of every structure from `first` on by its intersection with `with`.
    void clip(std::size_t first, Id with);
    /// Declares that every painted structure lies inside `envelope` (its distance below
    /// kEdgeHalfWidthMm only there): hu_at returns the background at once outside it. The
    /// hierarchy test against brute force (which ignores the envelope) checks the claim.
    /// Outside means distance ≥ kEdgeHalfWidthMm + slack_mm. Points inside `core` (distance < 0;
    /// −1 = none) are inside the envelope without testing it.
    void set_envelope(Id envelope, double slack_mm = 0.0, Id core = -1);
    /// Builds the bounding-volume hierarchy; painting after finish() is an error.
    void finish();

    double distance(Id node, core::Vec3 p) const noexcept;  ///< signed, mm
    /// A lower bound of distance(node, p) over the box (rigorous; −1e300 when unknown): aligned
    /// ellipsoids, cylinders and boxes, and CSG, blends and folds of them.
    double lower_bound(Id node, const Aabb& box) const noexcept;
    /// An upper bound of distance(node, p) over the box when the box lies inside the node
    /// (aligned ellipsoids and cylinders and their unions), else +1e300.
    double upper_bound(Id node, const Aabb& box) const noexcept;
    Aabb bounds(Id node) const noexcept;  ///< where distance < kEdgeHalfWidthMm can hold
    std::size_t structures() const noexcept { return paints_.size(); }
    const std::string& name(std::size_t structure) const { return paints_[structure].name; }
    double value(std::size_t structure) const { return paints_[structure].hu; }
    /// Smooth-edge weight of one structure alone at p.
    double weight(std::size_t structure, core::Vec3 p) const noexcept;

    /// The HU at p through the hierarchy, front to back; `background` where nothing is painted.
    double hu_at(core::Vec3 p, double background) const noexcept;
    /// The same over every structure without boxes or hierarchy (the reference; bit-identical).
    double hu_at_brute_force(core::Vec3 p, double background) const noexcept;
    /// As hu_at, skipping structure `skip` (to measure one structure inside the composite).
    double hu_at_without(core::Vec3 p, double background, std::size_t skip) const noexcept;
    /// hu_at for many points (bit-identical), culled per chunk of nearby points.
    void hu_at(std::span<const core::Vec3> points, double background, std::span<double> out) const;

    struct Node;
    struct Spline;
    struct Paint {
        Id root = -1;
        double hu = 0.0;
        std::string name;
        Aabb box;
    };
    struct BvhNode {
        Aabb box;
        std::int32_t left = -1, right = -1;  // children; leaf when left < 0
        std::uint32_t first = 0, count = 0;  // leaf: range in order_
    };

    Model();
    ~Model();
    Model(Model&&) noexcept;
    Model& operator=(Model&&) noexcept;

private:
    Id add(Node n);
    void require_band(Id node, double band);
    void query(core::Vec3 p, std::vector<std::uint32_t>& out) const;
    void query(const Aabb& box, std::vector<std::uint32_t>& out) const;
    bool outside_envelope(core::Vec3 p) const noexcept;
    double linear(core::Vec3 p, double bg, std::size_t skip, bool boxes) const noexcept;
    Node pair(std::uint8_t op, Id a, Id b) const;
    double composite(const std::uint32_t* idx, std::size_t n, core::Vec3 p, double bg) const;

    std::vector<Node> nodes_;
    std::vector<Spline> splines_;
    std::vector<Paint> paints_;
    std::vector<BvhNode> bvh_;
    std::vector<Aabb> boxes_;           // paints_[i].box, contiguous
    std::vector<std::uint32_t> order_;  // structure indices, grouped by BVH leaf
    Id envelope_ = -1, core_ = -1;
    double envelope_limit_ = 0.0;
    // Cells of kCellMm over the envelope's box: 1 where lower_bound says "outside" for the whole
    // cell, 2 where upper_bound says "inside", 0 where the point must be tested.
    Aabb grid_box_;
    std::int64_t grid_n_[3] = {0, 0, 0};
    std::vector<std::uint8_t> grid_outside_;
    void build_envelope_grid();
    bool finished_ = false;
};

}  // namespace planecast::phantom
