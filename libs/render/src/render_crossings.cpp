// SPDX-License-Identifier: Apache-2.0 — libs/render/src/render_crossings.cpp: the dispatch table's
// rows of the plane sampler's `crossings` step mode (own translation unit, to build in parallel).
#include "dispatch.hpp"

namespace planecast::render::detail {
template void render_row<SamplerId::CrossingsBilinear>(const Job&);
template void trace_row<SamplerId::CrossingsBilinear>(const TraceArgs&, std::vector<TracedSample>&);
template void render_row<SamplerId::CrossingsPaper>(const Job&);
template void trace_row<SamplerId::CrossingsPaper>(const TraceArgs&, std::vector<TracedSample>&);
}  // namespace planecast::render::detail
