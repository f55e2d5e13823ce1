// SPDX-License-Identifier: Apache-2.0 — libs/render/src/render_knots.cpp: instantiates the
// image loop for the plane sampler's `knots` step mode (MIP/MinIP/average over knots).
#include "render_impl.hpp"

namespace planecast::render::detail {
void render_knots(const Job& job) {
    if (job.s->plane_interp == PlaneInterp::Paper)
        dispatch_scalar<KnotsPaper>(job);
    else
        dispatch_scalar<KnotsBilinear>(job);
}
}  // namespace planecast::render::detail
