// SPDX-License-Identifier: Apache-2.0 — libs/render/src/image.hpp: the image loop: tiles in
// parallel, one ray per pixel (or 8 per packet), the interval iterator feeding the sampler, the
// sampler feeding the integrator, the integrator's result composited over the background.
#pragma once

#include <algorithm>
#include <type_traits>

#include "intervals.hpp"
#include "packets.hpp"
#include "sampler_plane.hpp"
#include "sampler_trilinear.hpp"

#include <planecast/core/parallel.hpp>

namespace planecast::render::detail {

/// The image loop: tiles in parallel, each pixel independent of the others and of the thread
/// that renders it (bit-identical for any thread count). MIP/MinIP of int16 volumes (AVX2) go
/// in packets, with skipping when the scene declares it (docs/render.md, "MIP skipping").
template <class Cursor, class Comp, class F, class GF>
void cast_image(const Job& job, const F& field, const GF& gfield) {
    const bool ess = kEffectsBuilt && job.ess;
#if PLANECAST_RENDER_X86
    if constexpr (std::is_same_v<Cursor, TrilinearCursor<F>> && fold_kind<Comp>() >= 0 &&
                  kIsInt16Field<F>) {
        if (job.grid.simd) {
            if (job.packets) *job.packets = true;
            cast_tri_packets<F, Comp>(job, field, gfield, ess);
            return;
        }
    }
    if constexpr (kPacketed<Cursor, Comp, F>) {
        if (job.grid.simd) {
            if (job.packets) *job.packets = true;
            cast_packets<Cursor, Comp>(job, field, gfield, ess);
            return;
        }
    }
#endif
    const RenderSettings& s = *job.s;
    const std::int64_t tiles = static_cast<std::int64_t>(job.tiles_x) * job.tiles_y;
    core::parallel_for(tiles, s.threads, [&](std::int64_t t) {
        const int tx = static_cast<int>(t % job.tiles_x), ty = static_cast<int>(t / job.tiles_x);
        const int x0 = tx * job.tile, y0 = ty * job.tile;
        const int x1 = std::min(x0 + job.tile, job.width), y1 = std::min(y0 + job.tile, job.height);
        std::int64_t samples = 0, hits = 0;
        for (int y = y0; y < y1; ++y) {
            for (int x = x0; x < x1; ++x) {
                float px[4] = {0, 0, 0, 0};
                if (const auto lr = lane_ray(job, x, y)) {
                    ++hits;
                    const RaySetup& rs = lr->rs;
                    const RayFrame& fr = lr->fr;
                    Cursor cur(field, job.grid, rs, fr, job.step, s.plane_family);
                    Comp comp(job, gfield, fr, lr->r);
                    auto sample = [&](float a, float b) { return cur.run(a, b, comp); };
                    if constexpr (Comp::kExtremum) {
                        if (ess) {
                            const float* lo = job.blo;
                            const float* hi = job.bhi;
                            occupied_runs<true>(
                                job, rs, fr, cur.margin(),
                                [&](std::int64_t c) { return comp.needs(lo[c], hi[c]); }, sample);
                        } else {
                            cur.run(0.0f, fr.tau_end, comp);
                        }
                    } else if (ess) {
                        const std::uint8_t* occ = job.occ->data();
                        occupied_runs(
                            job, rs, fr, cur.margin() + comp.segment_reach(),
                            [occ](std::int64_t c) { return occ[c] != 0; }, sample);
                    } else
                        cur.run(0.0f, fr.tau_end, comp);
                    comp.finish(px);
                    samples += comp.count;
                }
                put_pixel(job, x, y, px);  // background composited last
            }
        }
        (*job.tile_samples)[static_cast<std::size_t>(t)] = samples;
        (*job.tile_hits)[static_cast<std::size_t>(t)] = hits;
    });
}

}  // namespace planecast::render::detail
