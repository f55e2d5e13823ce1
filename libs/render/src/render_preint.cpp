// SPDX-License-Identifier: Apache-2.0 — libs/render/src/render_preint.cpp: the dispatch table's
// pre-integrated image loops (composite, classification "preintegrated"; the crossings rows have
// none), one translation unit as on main: the rows' units stay the size GCC inlines them at.
#include "dispatch.hpp"

namespace planecast::render::detail {
template void preint_row<SamplerId::Trilinear>(const Job&);
template void preint_row<SamplerId::PlaneBilinear>(const Job&);
template void preint_row<SamplerId::PlanePaper>(const Job&);
template void preint_row<SamplerId::CrossingsBilinear>(const Job&);
template void preint_row<SamplerId::CrossingsPaper>(const Job&);
template void preint_row<SamplerId::KnotsBilinear>(const Job&);
template void preint_row<SamplerId::KnotsPaper>(const Job&);
template void preint_row<SamplerId::Tricubic>(const Job&);
}  // namespace planecast::render::detail
