// SPDX-License-Identifier: Apache-2.0 — libs/render/src/render_trilinear.cpp: the dispatch table's
// rows of the trilinear sampler (own translation unit, to build in parallel).
#include "dispatch.hpp"

namespace planecast::render::detail {
template void render_row<SamplerId::Trilinear>(const Job&);
template void trace_row<SamplerId::Trilinear>(const TraceArgs&, std::vector<TracedSample>&);
}  // namespace planecast::render::detail
