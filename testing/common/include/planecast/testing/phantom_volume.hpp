// SPDX-License-Identifier: Apache-2.0 — planecast/testing/phantom_volume.hpp (planecast_testing):
// small analytic phantom volumes for the tests.
#pragma once

#include <array>
#include <cstdint>

#include <planecast/core/volume.hpp>
#include <planecast/phantom/phantom.hpp>

namespace planecast::testing {

/// The phantom sampled on an `ext` grid of spacing `sp`, centred on the origin, axis-aligned.
inline core::Volume small_phantom(phantom::Anatomy a, std::array<std::int64_t, 3> ext,
                                  core::Vec3 sp) {
    core::Geometry g;
    g.extent = ext;
    g.spacing = sp;
    g.origin = {-0.5 * (ext[0] - 1) * sp.x, -0.5 * (ext[1] - 1) * sp.y, -0.5 * (ext[2] - 1) * sp.z};
    return phantom::sample(a, g);
}

}  // namespace planecast::testing
