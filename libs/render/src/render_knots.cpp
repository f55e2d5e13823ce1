// SPDX-License-Identifier: Apache-2.0 — libs/render/src/render_knots.cpp: the dispatch table's rows
// of the plane sampler's `knots` step mode (own translation unit, to build in parallel).
#include "dispatch.hpp"

namespace planecast::render::detail {
template void render_row<SamplerId::KnotsBilinear>(const Job&);
template void trace_row<SamplerId::KnotsBilinear>(const TraceArgs&, std::vector<TracedSample>&);
template void render_row<SamplerId::KnotsPaper>(const Job&);
template void trace_row<SamplerId::KnotsPaper>(const TraceArgs&, std::vector<TracedSample>&);
}  // namespace planecast::render::detail
