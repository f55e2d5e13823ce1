// SPDX-License-Identifier: Apache-2.0 — libs/render/src/render_tricubic.cpp: the dispatch table's
// row of the tricubic sampler (own translation unit, to build in parallel).
#include "dispatch.hpp"

namespace planecast::render::detail {
template void render_row<SamplerId::Tricubic>(const Job&);
template void trace_row<SamplerId::Tricubic>(const TraceArgs&, std::vector<TracedSample>&);
}  // namespace planecast::render::detail
