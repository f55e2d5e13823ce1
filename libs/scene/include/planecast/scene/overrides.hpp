// SPDX-License-Identifier: Apache-2.0 — planecast/scene/overrides.hpp: the command-line overrides
// of a scene's render settings (planecast-render's flags, the Python module's keywords).
#pragma once

#include <string>

#include <planecast/render/render.hpp>

namespace planecast::scene {

/// Each field as typed on planecast-render's command line; empty (or !threads_given) keeps the
/// scene's value.
struct RenderOverrides {
    std::string sampler;       ///< --sampler trilinear|plane
    std::string plane_interp;  ///< --plane-interp bilinear|paper
    std::string plane_family;  ///< --plane-family most|fewest|x|y|z
    std::string step;          ///< --step MM | crossings | knots
    int plane_stride = 1;      ///< --plane-stride N (1 .. 64), used when plane_stride_given
    bool plane_stride_given = false;
    std::string classification;  ///< --classification post|pre|preintegrated
    std::string mode;            ///< --mode composite|mip|minip|average
    std::string size;            ///< --size WxH
    int threads = 0;             ///< --threads (0 = all cores), used when threads_given
    bool threads_given = false;  ///< --threads was given (then checked in [0, 1024])
    int repeat = 1;              ///< --repeat (checked >= 1 here, used by the caller)
};

/// Applies `o` to `s` in planecast-render's order, then render::validate(s). Throws
/// Error{Usage} naming the flag ("--sampler: unknown value \"x\" (trilinear, plane)") or
/// Error{LimitExceeded} for a --size beyond the render limits.
void apply_overrides(render::RenderSettings& s, const RenderOverrides& o);

}  // namespace planecast::scene
