// SPDX-License-Identifier: Apache-2.0 — libs/render/src/dispatch.hpp: the one dispatch table.
// A row per sampler (SamplerId, Row); per row, voxel type × classification × mode × effect set
// (render_row) and trace (trace_row). render(), pre-integrated render() and trace() all go
// through it (kRows, render.cpp). A new sampler is its cursor file plus one row.
#pragma once

#include <cstdint>
#include <type_traits>
#include <vector>

#include "image.hpp"
#include "sampler_tricubic.hpp"

namespace planecast::render::detail {

/// The effect code a compositor is built with: none when the image declares no effect, else
/// all of it (CompositeComp picks the declared set at run time).
inline constexpr int kFlagsAll = kFlagShade | kFlagGop | kFlagEt;
template <class Fn>
void with_flags(int flags, Fn&& fn) {
    if constexpr (!kEffectsBuilt) {
        (void)flags;
        fn(std::integral_constant<int, 0>{});
    } else if ((flags & kFlagsAll) == 0) {
        fn(std::integral_constant<int, 0>{});
    } else {
        fn(std::integral_constant<int, kFlagsAll>{});
    }
}

/// The rows of the dispatch table: the samplers (and in-plane formulas) the image loop runs.
enum class SamplerId : int {
    Trilinear,
    PlaneBilinear,
    PlanePaper,
    CrossingsBilinear,
    CrossingsPaper,
    KnotsBilinear,
    KnotsPaper,
    Tricubic,
};
inline constexpr int kSamplerRows = 8;

/// The row of an image's settings (validate() has refused the combinations no row has).
inline SamplerId sampler_id(const RenderSettings& s) noexcept {
    const bool paper = s.plane_interp == PlaneInterp::Paper;
    if (s.sampler == SamplerKind::Trilinear) return SamplerId::Trilinear;
    if (s.sampler == SamplerKind::Tricubic) return SamplerId::Tricubic;
    if (s.step_mode == StepMode::Knots)
        return paper ? SamplerId::KnotsPaper : SamplerId::KnotsBilinear;
    if (s.step_mode == StepMode::Crossings)
        return paper ? SamplerId::CrossingsPaper : SamplerId::CrossingsBilinear;
    return paper ? SamplerId::PlanePaper : SamplerId::PlaneBilinear;
}

template <class F>
using PlaneBilinear = PlaneCursor<F, false>;
template <class F>
using PlanePaper = PlaneCursor<F, true>;
template <class F>
using KnotsBilinear = KnotCursor<F, false>;
template <class F>
using KnotsPaper = KnotCursor<F, true>;
template <class F>
using CrossingsBilinear = CrossingCursor<F, false>;
template <class F>
using CrossingsPaper = CrossingCursor<F, true>;

/// A row: its cursor, and which integrators it feeds. kPoints: composite of post/pre-classified
/// points (not knots: a point per knot is not the integral of the reconstruction); kSegments:
/// pre-integrated segments, sample to sample (kKnotSegments: knot to knot).
template <template <class> class CursorT, bool kPointsV, bool kSegmentsV, bool kKnotSegmentsV>
struct RowDef {
    template <class F>
    using Cursor = CursorT<F>;
    static constexpr bool kPoints = kPointsV, kSegments = kSegmentsV;
    static constexpr bool kKnotSegments = kKnotSegmentsV;
};
template <SamplerId>
struct Row;
template <>
struct Row<SamplerId::Trilinear> : RowDef<TrilinearCursor, true, true, false> {};
template <>
struct Row<SamplerId::PlaneBilinear> : RowDef<PlaneBilinear, true, true, false> {};
template <>
struct Row<SamplerId::PlanePaper> : RowDef<PlanePaper, true, true, false> {};
template <>
struct Row<SamplerId::CrossingsBilinear> : RowDef<CrossingsBilinear, true, false, false> {};
template <>
struct Row<SamplerId::CrossingsPaper> : RowDef<CrossingsPaper, true, false, false> {};
template <>
struct Row<SamplerId::KnotsBilinear> : RowDef<KnotsBilinear, false, true, true> {};
template <>
struct Row<SamplerId::KnotsPaper> : RowDef<KnotsPaper, false, true, true> {};
template <>
struct Row<SamplerId::Tricubic> : RowDef<TricubicCursor, true, true, false> {};

/// Pre-integrated composite with the effect code the image needs (PreintComp).
template <class Cur, class GF, bool kKnots>
void cast_preintegrated(const Job& job, const GF& f) {
    if constexpr (!kEffectsBuilt)
        cast_image<Cur, PreintComp<GF, false, false, kKnots>>(job, f, f);
    else if ((job.flags & (kFlagShade | kFlagGop)) != 0)
        cast_image<Cur, PreintComp<GF, false, true, kKnots>>(job, f, f);
    else if ((job.flags & kFlagEt) != 0)
        cast_image<Cur, PreintComp<GF, true, false, kKnots>>(job, f, f);
    else
        cast_image<Cur, PreintComp<GF, false, false, kKnots>>(job, f, f);
}

/// One dispatch per image for row R: voxel type × classification × mode × effect set.
template <SamplerId R>
void render_row(const Job& job) {
    using RowR = Row<R>;
    auto typed = [&](auto tag) {
        using T = decltype(tag);
        using GF = ScalarField<T>;
        const GF f{static_cast<const T*>(job.voxels)};
        using Cur = typename RowR::template Cursor<GF>;
        switch (job.s->mode) {
            case Mode::Composite:  // pre-integrated: preint_row
                if constexpr (RowR::kPoints) {
                    if (job.s->classification == Classification::Pre) {
                        const RgbaField rf{job.rgba};
                        using CurP = typename RowR::template Cursor<RgbaField>;
                        return with_flags(job.flags, [&](auto fl) {
                            cast_image<CurP, CompositeComp<Vec4, GF, decltype(fl)::value,
                                                           CurP::kVariableStep, true>>(job, rf, f);
                        });
                    }
                    return with_flags(job.flags, [&](auto fl) {
                        cast_image<Cur, CompositeComp<float, GF, decltype(fl)::value,
                                                      Cur::kVariableStep, false>>(job, f, f);
                    });
                }
                return;  // refused by validate()
            case Mode::Mip:
                return cast_image<Cur, ScalarComp<0>>(job, f, f);
            case Mode::Minip:
                return cast_image<Cur, ScalarComp<1>>(job, f, f);
            case Mode::Average:
                return cast_image<Cur, ScalarComp<2>>(job, f, f);
        }
    };
    if (job.type == core::VoxelType::Int16)
        typed(std::int16_t{});
    else
        typed(float{});
}

/// Pre-integrated composite for row R (its own translation unit, render_preint.cpp, as the
/// point integrators' code would otherwise crowd one unit and change GCC's inlining there).
template <SamplerId R>
void preint_row(const Job& job) {
    if constexpr (Row<R>::kSegments) {
        auto typed = [&](auto tag) {
            using T = decltype(tag);
            using GF = ScalarField<T>;
            const GF f{static_cast<const T*>(job.voxels)};
            cast_preintegrated<typename Row<R>::template Cursor<GF>, GF, Row<R>::kKnotSegments>(job,
                                                                                                f);
        };
        if (job.type == core::VoxelType::Int16)
            typed(std::int16_t{});
        else
            typed(float{});
    }
}

/// What trace() hands a row: the ray, its frame and the volume.
struct TraceArgs {
    const Grid& grid;
    const RaySetup& rs;
    const RayFrame& fr;
    const void* voxels;
    core::VoxelType type;
    float step;
    PlaneFamily family;
};

/// Every sample row R reconstructs along one ray, in order, into out.
template <SamplerId R>
void trace_row(const TraceArgs& a, std::vector<TracedSample>& out) {
    auto typed = [&](auto tag) {
        using T = decltype(tag);
        using GF = ScalarField<T>;
        typename Row<R>::template Cursor<GF> cur(GF{static_cast<const T*>(a.voxels)}, a.grid, a.rs,
                                                 a.fr, a.step, a.family);
        const RayFrame& fr = a.fr;
        auto record = [&](float tau, float dt, float v) {
            out.push_back(
                {a.rs.t_in + tau,
                 {fr.p0[0] + tau * fr.d[0], fr.p0[1] + tau * fr.d[1], fr.p0[2] + tau * fr.d[2]},
                 v,
                 dt});
            return true;
        };
        cur.run(0.0f, fr.tau_end, record);
    };
    if (a.type == core::VoxelType::Int16)
        typed(std::int16_t{});
    else
        typed(float{});
}

/// A row of the table: its image loop, its pre-integrated image loop and its trace.
struct RowFns {
    void (*render)(const Job&);
    void (*preint)(const Job&);
    void (*trace)(const TraceArgs&, std::vector<TracedSample>&);
};
/// Instantiated in the rows' own translation units (render_<sampler>.cpp, built in parallel).
#define PLANECAST_RENDER_ROW(R)                                \
    extern template void render_row<SamplerId::R>(const Job&); \
    extern template void preint_row<SamplerId::R>(const Job&); \
    extern template void trace_row<SamplerId::R>(const TraceArgs&, std::vector<TracedSample>&)
PLANECAST_RENDER_ROW(Trilinear);
PLANECAST_RENDER_ROW(PlaneBilinear);
PLANECAST_RENDER_ROW(PlanePaper);
PLANECAST_RENDER_ROW(CrossingsBilinear);
PLANECAST_RENDER_ROW(CrossingsPaper);
PLANECAST_RENDER_ROW(KnotsBilinear);
PLANECAST_RENDER_ROW(KnotsPaper);
PLANECAST_RENDER_ROW(Tricubic);
#undef PLANECAST_RENDER_ROW

/// The table, in SamplerId order.
inline constexpr RowFns kRows[kSamplerRows] = {
    {render_row<SamplerId::Trilinear>, preint_row<SamplerId::Trilinear>,
     trace_row<SamplerId::Trilinear>},
    {render_row<SamplerId::PlaneBilinear>, preint_row<SamplerId::PlaneBilinear>,
     trace_row<SamplerId::PlaneBilinear>},
    {render_row<SamplerId::PlanePaper>, preint_row<SamplerId::PlanePaper>,
     trace_row<SamplerId::PlanePaper>},
    {render_row<SamplerId::CrossingsBilinear>, preint_row<SamplerId::CrossingsBilinear>,
     trace_row<SamplerId::CrossingsBilinear>},
    {render_row<SamplerId::CrossingsPaper>, preint_row<SamplerId::CrossingsPaper>,
     trace_row<SamplerId::CrossingsPaper>},
    {render_row<SamplerId::KnotsBilinear>, preint_row<SamplerId::KnotsBilinear>,
     trace_row<SamplerId::KnotsBilinear>},
    {render_row<SamplerId::KnotsPaper>, preint_row<SamplerId::KnotsPaper>,
     trace_row<SamplerId::KnotsPaper>},
    {render_row<SamplerId::Tricubic>, preint_row<SamplerId::Tricubic>,
     trace_row<SamplerId::Tricubic>},
};
inline const RowFns& row_of(const RenderSettings& s) noexcept {
    return kRows[static_cast<int>(sampler_id(s))];
}

}  // namespace planecast::render::detail
