// SPDX-License-Identifier: Apache-2.0 — libs/render/src/render_trilinear.cpp: instantiates the
// image loop for the trilinear sampler (its own translation unit to build in parallel).
#include "render_impl.hpp"

namespace planecast::render::detail {
void render_trilinear(const Job& job) { dispatch<TrilinearCursor>(job); }
}  // namespace planecast::render::detail
