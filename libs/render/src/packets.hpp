// SPDX-License-Identifier: Apache-2.0 — libs/render/src/packets.hpp: the 8-lane MIP/MinIP
// integrator over ray packets of int16 volumes (AVX2): knots and crossings a plane at a time,
// trilinear a step at a time, with or without skipping.
#pragma once

#include <algorithm>
#include <limits>
#include <optional>
#include <type_traits>

#include "integrators.hpp"
#include "packet_skip.hpp"
#include "sampler_plane.hpp"

#include <planecast/core/parallel.hpp>

namespace planecast::render::detail {

/// Knot and crossing MIP/MinIP of an int16 volume with the AVX2 kernels: rays go in packets of
/// 8 neighbouring pixels of a row (with MIP skipping, by the chunks that can change a lane).
template <class Cursor, class Comp, class F>
inline constexpr bool kPacketed = [] {
    if constexpr (requires(Cursor & c, Comp & m) { c.packet_begin(m); })
        return fold_kind<Comp>() >= 0 && kIsInt16Field<F> && PLANECAST_RENDER_X86;
    else
        return false;
}();

#if PLANECAST_RENDER_X86
/// The packet loops' frame: tiles in parallel, each row of a tile in packets of up to 8 pixels;
/// per packet a fresh State st, `lane(st, l, ray, comp)` for each lane whose ray hits (its
/// compositor just made), then `fold(st, comp)`, then the pixels (a lane without a ray is
/// background). The tile's sample and hit counts go to the job.
template <class Comp, class State, class GF, class Lane, class Fold>
void for_each_packet(const Job& job, const GF& gfield, Lane&& lane, Fold&& fold) {
    const std::int64_t tiles = static_cast<std::int64_t>(job.tiles_x) * job.tiles_y;
    core::parallel_for(tiles, job.s->threads, [&](std::int64_t t) {
        const int tx = static_cast<int>(t % job.tiles_x), ty = static_cast<int>(t / job.tiles_x);
        const int x0 = tx * job.tile, y0 = ty * job.tile;
        const int x1 = std::min(x0 + job.tile, job.width), y1 = std::min(y0 + job.tile, job.height);
        std::int64_t samples = 0, hits = 0;
        for (int y = y0; y < y1; ++y)
            for (int xp = x0; xp < x1; xp += 8) {
                const int lanes = std::min(8, x1 - xp);
                State st;
                std::optional<Comp> comp[8];
                for (int l = 0; l < lanes; ++l) {
                    const auto lr = lane_ray(job, xp + l, y);
                    if (!lr) continue;
                    ++hits;
                    comp[l].emplace(job, gfield, lr->fr, lr->r);
                    lane(st, l, *lr, *comp[l]);
                }
                fold(st, comp);
                for (int l = 0; l < lanes; ++l) {
                    float px[4] = {0, 0, 0, 0};
                    if (comp[l]) {
                        comp[l]->finish(px);
                        samples += comp[l]->count;
                    }
                    put_pixel(job, xp + l, y, px);
                }
            }
        (*job.tile_samples)[static_cast<std::size_t>(t)] = samples;
        (*job.tile_hits)[static_cast<std::size_t>(t)] = hits;
    });
}

/// The image loop of kPacketed: per packet, each ray's segment ends (and any ray whose family
/// differs from the packet's first) one by one, the interior knots of the others by
/// packet_fold_i16, eight rays a plane at a time (with skipping: only the chunks some lane
/// needs). Every ray folds the same values as alone.
template <class Cursor, class Comp, class F, class GF>
void cast_packets(const Job& job, const F& field, const GF& gfield, bool skip) {
    const RenderSettings& s = *job.s;
    constexpr int kKind = fold_kind<Comp>();
    constexpr bool kPaper = !std::is_same_v<Cursor, KnotCursor<F, false>> &&
                            !std::is_same_v<Cursor, CrossingCursor<F, false>>;
    struct State {
        std::optional<Cursor> cur[8];
        simd::PacketParams q;
        int family = -1, kmin = std::numeric_limits<int>::max(), kmax = -1;
        State() {
            for (int l = 0; l < 8; ++l) q.klo[l] = 1, q.khi[l] = 0;
        }
    };
    auto lane = [&](State& st, int l, const LaneRay& lr, Comp& comp) {
        simd::PacketParams& q = st.q;
        Cursor& c = st.cur[l].emplace(field, job.grid, lr.rs, lr.fr, job.step, s.plane_family);
        int cnt = c.packet_begin(comp);
        if (cnt < 0) {
            c.run(0.0f, lr.fr.tau_end, comp);
            cnt = 0;
        }
        if (cnt == 0) return;
        const auto& line = c.line();
        const int k0 = c.first(), k1 = k0 + c.dir() * (cnt - 1);
        int lo = std::min(k0, k1), hi = std::max(k0, k1);
        comp.count += cnt;
        if (st.family < 0) st.family = line.axis();
        if (line.axis() != st.family) {  // another family than the packet's: alone
            comp.m = line.template fold<kKind>(lo, 1, hi - lo + 1, comp.m);
            return;
        }
        // x normal: the kernel reads voxel pairs (x, x + 1), so x <= E_x − 2
        const int cap = st.family == 0 ? (job.grid.ext[0] - 2) / line.plane_of(1) : hi;
        if (hi > cap) {
            const int from = std::max(lo, cap + 1);
            comp.m = line.template fold<kKind>(from, 1, hi - from + 1, comp.m);
            hi = cap;
        }
        if (lo <= hi) {
            line.lane(q, l);
            q.klo[l] = lo, q.khi[l] = hi;
            st.kmin = std::min(st.kmin, lo), st.kmax = std::max(st.kmax, hi);
            if (skip) comp.count -= hi - lo + 1;  // counted as they are folded
        }
    };
    auto fold = [&](State& st, std::optional<Comp>(&comp)[8]) {
        if (st.kmin > st.kmax) return;
        alignas(32) float m[8];
        for (int l = 0; l < 8; ++l) m[l] = comp[l] ? comp[l]->m : 0.0f;
        std::int64_t taken[8] = {0, 0, 0, 0, 0, 0, 0, 0};
        if (skip)
            skip_fold_knots<kPaper, kKind>(job, field.p, st.q, st.family, st.kmin, st.kmax, m,
                                           taken);
        else
            simd::packet_fold_i16<kPaper, kKind>(field.p, st.q, st.kmin, st.kmax, m);
        for (int l = 0; l < 8; ++l)
            if (comp[l] && st.q.klo[l] <= st.q.khi[l]) {
                comp[l]->m = m[l];
                comp[l]->count += taken[l];
            }
    };
    for_each_packet<Comp, State>(job, gfield, lane, fold);
}

/// Trilinear MIP/MinIP of an int16 volume, AVX2: packets of 8 neighbouring pixels of a row,
/// the 8 rays' samples of one step computed together (tri_packet_fold_i16; with skipping, the
/// needed chunks of steps); every ray folds the same samples, with the same values, as alone.
template <class F, class Comp, class GF>
void cast_tri_packets(const Job& job, const F& field, const GF& gfield, bool skip) {
    const RenderSettings& s = *job.s;
    constexpr int kKind = fold_kind<Comp>();
    struct State {
        simd::TriPacket q;
        int smax = 0;
    };
    auto lane = [&](State& st, int l, const LaneRay& lr, Comp& comp) {
        const TrilinearCursor<F> cur(field, job.grid, lr.rs, lr.fr, job.step, s.plane_family);
        st.q.count[l] = cur.packet_lane(st.q, l);
        if (!skip) comp.count += st.q.count[l];
        st.smax = std::max(st.smax, st.q.count[l]);
    };
    auto fold = [&](State& st, std::optional<Comp>(&comp)[8]) {
        if (st.smax <= 0) return;
        alignas(32) float m[8];
        for (int l = 0; l < 8; ++l) m[l] = comp[l] ? comp[l]->m : 0.0f;
        std::int64_t taken[8] = {0, 0, 0, 0, 0, 0, 0, 0};
        if (skip)
            skip_fold_tri<kKind>(job, field.p, st.q, st.smax, m, taken);
        else
            simd::tri_packet_fold_i16<kKind>(field.p, st.q, st.smax, m);
        for (int l = 0; l < 8; ++l)
            if (comp[l]) comp[l]->m = m[l], comp[l]->count += taken[l];
    };
    for_each_packet<Comp, State>(job, gfield, lane, fold);
}
#endif

}  // namespace planecast::render::detail
