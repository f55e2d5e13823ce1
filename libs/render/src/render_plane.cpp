// SPDX-License-Identifier: Apache-2.0 — libs/render/src/render_plane.cpp: instantiates the image
// loop for the plane sampler at the regular step, bilinear or the paper's in-plane formula.
#include "render_impl.hpp"

namespace planecast::render::detail {
void render_plane(const Job& job) {
    if (job.s->plane_interp == PlaneInterp::Paper)
        dispatch<PlanePaper>(job);
    else
        dispatch<PlaneBilinear>(job);
}
}  // namespace planecast::render::detail
