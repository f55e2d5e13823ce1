// SPDX-License-Identifier: Apache-2.0 — libs/render/src/render_plane.cpp: the dispatch table's rows
// of the plane sampler at the regular step (bilinear and the paper's in-plane formula) (own
// translation unit, to build in parallel).
#include "dispatch.hpp"

namespace planecast::render::detail {
template void render_row<SamplerId::PlaneBilinear>(const Job&);
template void trace_row<SamplerId::PlaneBilinear>(const TraceArgs&, std::vector<TracedSample>&);
template void render_row<SamplerId::PlanePaper>(const Job&);
template void trace_row<SamplerId::PlanePaper>(const TraceArgs&, std::vector<TracedSample>&);
}  // namespace planecast::render::detail
