// SPDX-License-Identifier: Apache-2.0 — libs/render/src/render_crossings.cpp: instantiates the
// image loop for the plane sampler's `crossings` step mode (one sample per plane crossing).
#include "render_impl.hpp"

namespace planecast::render::detail {
void render_crossings(const Job& job) {
    if (job.s->plane_interp == PlaneInterp::Paper)
        dispatch<CrossingsPaper>(job);
    else
        dispatch<CrossingsBilinear>(job);
}
}  // namespace planecast::render::detail
