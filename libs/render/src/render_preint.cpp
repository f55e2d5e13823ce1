// SPDX-License-Identifier: Apache-2.0 — libs/render/src/render_preint.cpp: instantiates the image
// loop for pre-integrated classification (composite only): trilinear and plane samplers at the
// regular step, and the plane sampler's `knots` step mode (segments knot to knot).
#include "render_impl.hpp"

namespace planecast::render::detail {
namespace {

/// A regular-step cursor whose skipping margin is one step wider: a segment reaches to the next
/// sample, so the sample just beyond an occupied stretch must be emitted too (else the segment
/// into the stretch would be lost and the image would differ from the unskipped one).
template <template <class> class CursorT>
struct Widened {
    template <class F>
    struct T : CursorT<F> {
        T(const F& f, const Grid& g, const RaySetup& rs, const RayFrame& fr, float step,
          PlaneFamily policy)
            : CursorT<F>(f, g, rs, fr, step, policy), m_extra(step) {}
        float margin() const noexcept { return CursorT<F>::margin() + m_extra; }
        float m_extra;
    };
};

template <template <class> class CursorT, bool kKnots>
void dispatch_preint(const Job& job) {
    auto run = [&](auto tag) {
        using V = decltype(tag);
        const ScalarField<V> f{static_cast<const V*>(job.voxels)};
        using Cur = CursorT<ScalarField<V>>;
        using GF = ScalarField<V>;
        if constexpr (!kEffectsBuilt)
            cast_image<Cur, PreintComp<GF, false, false, kKnots>>(job, f, f);
        else if ((job.flags & (kFlagShade | kFlagGop)) != 0)
            cast_image<Cur, PreintComp<GF, false, true, kKnots>>(job, f, f);
        else if ((job.flags & kFlagEt) != 0)
            cast_image<Cur, PreintComp<GF, true, false, kKnots>>(job, f, f);
        else
            cast_image<Cur, PreintComp<GF, false, false, kKnots>>(job, f, f);
    };
    if (job.type == core::VoxelType::Int16)
        run(std::int16_t{});
    else
        run(float{});
}

}  // namespace

void render_preintegrated(const Job& job) {
    const RenderSettings& s = *job.s;
    const bool paper = s.plane_interp == PlaneInterp::Paper;
    if (s.sampler == SamplerKind::Trilinear)
        dispatch_preint<Widened<TrilinearCursor>::T, false>(job);
    else if (s.step_knots && paper)
        dispatch_preint<KnotsPaper, true>(job);
    else if (s.step_knots)
        dispatch_preint<KnotsBilinear, true>(job);
    else if (paper)
        dispatch_preint<Widened<PlanePaper>::T, false>(job);
    else
        dispatch_preint<Widened<PlaneBilinear>::T, false>(job);
}

}  // namespace planecast::render::detail
