// SPDX-License-Identifier: Apache-2.0 — planecast/phantom/phantom.hpp: analytic CT phantoms in HU,
// evaluated at any LPS point. This function is the ground truth of every accuracy test.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include <planecast/core/geometry.hpp>
#include <planecast/core/volume.hpp>

namespace planecast::phantom {

/// Head and Heart: the simple phantoms (ellipsoids, cylinders, capsules) that the goldens and
/// accuracy tests were built on. HeadCt, ChestCt and ChestCta: the anatomical phantoms
/// (docs/phantom.md) built from model.hpp's primitives; ChestCta has contrast-filled chambers,
/// aorta, pulmonary and coronary arteries, ChestCt none.
enum class Anatomy { Head, Heart, HeadCt, ChestCt, ChestCta };
/// "head", "heart", "head-ct", "chest-ct", "chest-cta"
std::optional<Anatomy> parse_anatomy(std::string_view name) noexcept;
const char* to_string(Anatomy a) noexcept;
/// True for the head phantoms (body part HEAD, brain window by default).
bool is_head(Anatomy a) noexcept;

/// Calcium mass per plaque volume and HU (mg / (mm³·HU)): the hydroxyapatite calibration the
/// declared calcium masses use, mass = kCalciumMgPerMm3Hu · HU · volume (an Agatston-style mass
/// score with c_HA = 0.8 mg/cm³ per HU).
inline constexpr double kCalciumMgPerMm3Hu = 0.0008;

/// A coronary plaque of the chest phantoms: a sphere painted on top of its vessel with the
/// smooth-edge rule. volume_mm3 is ∫ weight dV of that sphere (the smooth edge included), so the
/// truth holds exactly this volume; calcium_mass_mg = kCalciumMgPerMm3Hu · hu · volume_mm3 for
/// calcified plaques, 0 for soft ones. `structure` is its index in the phantom's model.
struct Plaque {
    std::string vessel;  ///< "left main", "LAD", "LCx", "RCA", ...
    bool calcified = true;
    core::Vec3 centre;  ///< LPS mm
    double radius_mm = 0.0, hu = 0.0, volume_mm3 = 0.0, calcium_mass_mg = 0.0;
    std::size_t structure = 0;
};
/// The plaques of a phantom (empty for all but ChestCt and ChestCta), identical in both.
std::span<const Plaque> plaques(Anatomy a);

class Model;
/// The painted model of an anatomical phantom (HeadCt, ChestCt, ChestCta); nullptr otherwise.
const Model* model(Anatomy a);

/// Half-width (mm) of every shape's smooth edge: the profile rises from 0 to 1 over
/// [-kEdgeHalfWidthMm, +kEdgeHalfWidthMm] across the surface (a C2 quintic smoothstep).
inline constexpr double kEdgeHalfWidthMm = 0.75;

/// HU of air, the value everywhere outside the phantom's body.
inline constexpr double kAirHu = -1000.0;

/// The heart phantom's exact test sphere (a lung nodule): a true sphere, so every plane
/// through it cuts a circle. Its value is kHeartSphereHu inside, lung (-850 HU) around it.
inline constexpr core::Vec3 kHeartSphereCentre{-60.0, 10.0, 10.0};
inline constexpr double kHeartSphereRadiusMm = 10.0;
inline constexpr double kHeartSphereHu = 100.0;

/// HU of the phantom at LPS point `p` (mm). The phantom is centred at the LPS origin; shapes
/// have smooth (band-limited) edges. Air outside is -1000 HU. Thread-safe and allocation-free.
double hu_at(Anatomy a, core::Vec3 p) noexcept;

/// Partial-volume HU: the mean of hu_at over a slab of `thickness_mm` centred on `p` along
/// the unit vector `normal`, by `points`-point Gauss–Legendre quadrature (1..8 points).
double hu_slab(Anatomy a, core::Vec3 p, core::Vec3 normal, double thickness_mm,
               int points) noexcept;

/// hu_at for many points at once (bit-identical results), faster for nearby points such as an
/// image row: shapes are culled once against the points' bounding box. out.size() == points.size().
void hu_at(Anatomy a, std::span<const core::Vec3> points, std::span<double> out);

/// hu_slab for many points at once (bit-identical results); out.size() == points.size().
void hu_slab(Anatomy a, std::span<const core::Vec3> points, core::Vec3 normal, double thickness_mm,
             int points_per_slab, std::span<double> out);

/// The phantom sampled at every voxel centre of `g` (no noise, no partial volume): float32.
/// Validates `g` before allocating; slices run in parallel (core::parallel_for).
core::Volume sample(Anatomy a, const core::Geometry& g);

/// As sample(), but each voxel is hu_slab() over `thickness_mm` along the third index axis.
core::Volume sample_partial_volume(Anatomy a, const core::Geometry& g, double thickness_mm,
                                   int points);

}  // namespace planecast::phantom
