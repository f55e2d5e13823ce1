// SPDX-License-Identifier: Apache-2.0 — planecast/phantom/phantom.hpp: analytic CT phantoms in HU,
// evaluated at any LPS point. This function is the ground truth of every accuracy test.
#pragma once

#include <optional>
#include <string_view>

#include <planecast/core/geometry.hpp>
#include <planecast/core/volume.hpp>

namespace planecast::phantom {

enum class Anatomy { Head, Heart };
std::optional<Anatomy> parse_anatomy(std::string_view name) noexcept;  ///< "head", "heart"
const char* to_string(Anatomy a) noexcept;

/// HU of the phantom at LPS point `p` (mm). The phantom is centred at the LPS origin; shapes
/// have smooth (band-limited) edges. Air outside is -1000 HU.
double hu_at(Anatomy a, core::Vec3 p) noexcept;

/// The phantom sampled at every voxel centre of `g` (no noise, no partial volume): float32.
core::Volume sample(Anatomy a, const core::Geometry& g);

}  // namespace planecast::phantom
