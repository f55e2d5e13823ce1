// SPDX-License-Identifier: Apache-2.0 — libs/render/src/packet_skip.hpp: MIP/MinIP skipping in the
// 8-ray packets: chunk bounds from the dilated macro cells, each lane's extreme chunk first, then
// the chunks some lane still needs.
#pragma once

#include <algorithm>
#include <limits>
#include <vector>

#include "job.hpp"
#include "sampler_trilinear.hpp"

#if PLANECAST_RENDER_X86

namespace planecast::render::detail {

/// MIP/MinIP skipping in packets (issue 12 point 5). A packet's samples are cut into chunks
/// (knots: those of one 8-plane layer of macro cells; trilinear: runs of steps that move at most
/// 7 voxels along any axis), each lane's chunk bounded by the cells its samples read
/// (`chunk_bound8`). Each lane's brightest chunk (MinIP: darkest) is folded first, so the running
/// extrema are high at once; then every other chunk only if some lane's bound exceeds its running
/// max (MinIP: is below its running min). A skipped sample is ≤ its cell's bound ≤ the lane's max:
/// the image is the brute-force one bit for bit (max/min do not depend on the order).
struct SkipChunks {
    std::vector<float> bound;  ///< 8 per chunk: lane l's bound, ±inf for a lane not in it
    std::vector<int> first, last;
    std::vector<std::uint8_t> done;
    void clear() { bound.clear(), first.clear(), last.clear(), done.clear(); }
};
inline SkipChunks& skip_chunks() {
    thread_local SkipChunks c;
    c.clear();
    return c;
}

/// The bound of each lane's chunk from the voxel cells its first and last sample read (ia0/ia1
/// along axis a, …, as clamp(trunc(position)); positions are monotone along a ray, so every
/// sample in between reads cells between them): one gather from the table that bounds 2 cells
/// along each axis it is dilated over (t: Job::dhi/dlo), from the chunk's lowest cell;
/// "must sample" (±inf) where the chunk spans more than that.
template <int kKind>
PLANECAST_AVX2 inline __m256 chunk_bound8(const float* t, const int cs[3], __m256i ia0, __m256i ia1,
                                          __m256i ib0, __m256i ib1, __m256i ic0, __m256i ic1,
                                          int span_a) noexcept {
    const __m256i lo_a = _mm256_srli_epi32(_mm256_min_epi32(ia0, ia1), 3);
    const __m256i hi_a = _mm256_srli_epi32(_mm256_max_epi32(ia0, ia1), 3);
    const __m256i lo_b = _mm256_srli_epi32(_mm256_min_epi32(ib0, ib1), 3);
    const __m256i hi_b = _mm256_srli_epi32(_mm256_max_epi32(ib0, ib1), 3);
    const __m256i lo_c = _mm256_srli_epi32(_mm256_min_epi32(ic0, ic1), 3);
    const __m256i hi_c = _mm256_srli_epi32(_mm256_max_epi32(ic0, ic1), 3);
    const __m256i one = _mm256_set1_epi32(1);
    const __m256i wide = _mm256_or_si256(
        _mm256_or_si256(_mm256_cmpgt_epi32(_mm256_sub_epi32(hi_a, lo_a), _mm256_set1_epi32(span_a)),
                        _mm256_cmpgt_epi32(_mm256_sub_epi32(hi_b, lo_b), one)),
        _mm256_cmpgt_epi32(_mm256_sub_epi32(hi_c, lo_c), one));
    const __m256i idx =
        _mm256_add_epi32(_mm256_add_epi32(_mm256_mullo_epi32(lo_a, _mm256_set1_epi32(cs[0])),
                                          _mm256_mullo_epi32(lo_b, _mm256_set1_epi32(cs[1]))),
                         _mm256_mullo_epi32(lo_c, _mm256_set1_epi32(cs[2])));
    const __m256 b = _mm256_i32gather_ps(t, idx, 4);
    const __m256 must = _mm256_set1_ps(kKind == 0 ? std::numeric_limits<float>::infinity()
                                                  : -std::numeric_limits<float>::infinity());
    return _mm256_blendv_ps(b, must, _mm256_castsi256_ps(wide));
}

/// Can chunk c change some lane's running value m?
template <int kKind>
PLANECAST_AVX2 inline bool chunk_gains(const SkipChunks& ch, int c, const float* m) noexcept {
    const __m256 b = _mm256_loadu_ps(ch.bound.data() + 8 * c);
    const __m256 mv = _mm256_loadu_ps(m);
    const __m256 gain =
        kKind == 0 ? _mm256_cmp_ps(b, mv, _CMP_GT_OQ) : _mm256_cmp_ps(b, mv, _CMP_LT_OQ);
    return _mm256_movemask_ps(gain) != 0;
}

/// The first chunk from `from` on that can change some lane's running value, and in e the
/// last chunk of its run of such chunks; n if none. (Runs through one unneeded chunk between
/// two needed ones measured the same on the head MIP.)
template <int kKind>
PLANECAST_AVX2 inline int next_needed_run(const SkipChunks& ch, int from, const float* m,
                                          int& e) noexcept {
    const int n = static_cast<int>(ch.first.size());
    for (int c = from; c < n; ++c) {
        if (ch.done[c] || !chunk_gains<kKind>(ch, c, m)) continue;
        e = c;
        while (e + 1 < n && !ch.done[e + 1] && chunk_gains<kKind>(ch, e + 1, m)) ++e;
        return c;
    }
    return n;
}

/// Folds the chunks (their bounds in ch) with fold(first, last): each lane's extreme chunk
/// first, then the others some lane's running value m can still gain from.
template <int kKind, class FoldChunk, class Prefetch>
PLANECAST_AVX2 inline void fold_needed_chunks(SkipChunks& ch, float* m, FoldChunk&& fold,
                                              Prefetch&& prefetch) {
    const int n = static_cast<int>(ch.first.size());
    if (n == 0) return;
    ch.done.assign(static_cast<std::size_t>(n), 0);
    // Each lane's extreme chunk
    __m256 best = _mm256_loadu_ps(ch.bound.data());
    __m256i arg = _mm256_setzero_si256();
    for (int c = 1; c < n; ++c) {
        const __m256 b = _mm256_loadu_ps(ch.bound.data() + 8 * c);
        const __m256 better =
            kKind == 0 ? _mm256_cmp_ps(b, best, _CMP_GT_OQ) : _mm256_cmp_ps(b, best, _CMP_LT_OQ);
        best = _mm256_blendv_ps(best, b, better);
        arg = _mm256_blendv_epi8(arg, _mm256_set1_epi32(c), _mm256_castps_si256(better));
    }
    alignas(32) int a8[8];
    _mm256_store_si256(reinterpret_cast<__m256i*>(a8), arg);
    for (int l = 0; l < 8; ++l) {
        const int c = a8[l];
        if (!ch.done[c] && chunk_gains<kKind>(ch, c, m)) fold(ch.first[c], ch.last[c]);
        ch.done[c] = 1;
    }
    // Then the others in order, consecutive needed chunks (by the running values before the
    // first of them) in one call, so the kernel's prefetch runs on through them; the next
    // run's start is prefetched before this one is folded (its latency overlaps the fold)
    int e = -1;
    int c = next_needed_run<kKind>(ch, 0, m, e);
    while (c < n) {
        int e2 = -1;
        const int c2 = next_needed_run<kKind>(ch, e + 1, m, e2);
        if (c2 < n) prefetch(ch.first[c2]);
        fold(ch.first[c], ch.last[e]);
        c = next_needed_run<kKind>(ch, c2, m, e);
    }
}

/// The in-plane cells (u, v) knot k of the packet's lanes reads, as packet_fold_i16 computes
/// its position.
PLANECAST_AVX2 inline void knot_cells8(const simd::PacketParams& q, __m256 p0a, __m256 inv_da,
                                       __m256 p0u, __m256 du, __m256 p0v, __m256 dv, int k,
                                       __m256i& iu, __m256i& iv) noexcept {
    const __m256 tau =
        _mm256_mul_ps(_mm256_sub_ps(_mm256_cvtepi32_ps(_mm256_set1_epi32(k * q.n)), p0a), inv_da);
    iu = simd::cell8(_mm256_add_ps(p0u, _mm256_mul_ps(tau, du)), q.cmax_u);
    iv = simd::cell8(_mm256_add_ps(p0v, _mm256_mul_ps(tau, dv)), q.cmax_v);
}

/// Starts loading the voxels of knots k0 .. k1 of the packet's first and last lane (the lines
/// between them are those of the other lanes), as packet_fold_i16 locates them.
inline void prefetch_knots(const std::int16_t* p, const simd::PacketParams& q, int k0,
                           int k1) noexcept {
    int l0 = 0, l1 = 7;
    while (l0 < 7 && q.klo[l0] > q.khi[l0]) ++l0;
    while (l1 > l0 && q.klo[l1] > q.khi[l1]) --l1;
    for (int k = k0; k <= k1; ++k) {
        const int j = k * q.n;
        for (int l : {l0, l1}) {
            const float tau = (static_cast<float>(j) - q.p0a[l]) * q.inv_da[l];
            const int iu = cell_of(q.p0u[l] + tau * q.du[l], q.cmax_u);
            const int iv = cell_of(q.p0v[l] + tau * q.dv[l], q.cmax_v);
            const std::int64_t b = static_cast<std::int64_t>(j) * q.st_a +
                                   static_cast<std::int64_t>(iu) * q.st_u +
                                   static_cast<std::int64_t>(iv) * q.st_v;
            __builtin_prefetch(p + b);
            __builtin_prefetch(p + b + q.off_u + q.off_v);
        }
    }
}

/// The same for steps s0 .. s1 of a trilinear packet.
inline void prefetch_steps(const std::int16_t* p, const simd::TriPacket& q, int s0,
                           int s1) noexcept {
    const simd::TriParams& g = q.geo;
    for (int s = s0; s <= s1; ++s)
        for (int l : {0, 7}) {
            if (q.count[l] <= s) continue;
            const float tau = q.off[l] + static_cast<float>(s) * q.step;
            const int i = cell_of(q.p0x[l] + tau * q.dx[l], g.cmax[0]);
            const int j = cell_of(q.p0y[l] + tau * q.dy[l], g.cmax[1]);
            const int k = cell_of(q.p0z[l] + tau * q.dz[l], g.cmax[2]);
            const std::int64_t b =
                i + static_cast<std::int64_t>(j) * g.st1 + static_cast<std::int64_t>(k) * g.st2;
            __builtin_prefetch(p + b);
            __builtin_prefetch(p + b + g.oy);
            __builtin_prefetch(p + b + g.oz);
            __builtin_prefetch(p + b + g.oy + g.oz);
        }
}

/// Knot packets with skipping: the chunks are the knots of one 8-plane layer of cells (one knot
/// each for a stride above 8); lane l folds its knots klo[l] .. khi[l] of each needed chunk.
template <bool kPaper, int kKind>
PLANECAST_AVX2 void skip_fold_knots(const Job& job, const std::int16_t* p,
                                    const simd::PacketParams& q, int family, int kmin, int kmax,
                                    float* m, std::int64_t* taken) {
    SkipChunks& ch = skip_chunks();
    const int a = family, u = (a + 1) % 3, v = (a + 2) % 3;
    const std::int64_t cst[3] = {1, job.nc[0], static_cast<std::int64_t>(job.nc[0]) * job.nc[1]};
    const int cs[3] = {static_cast<int>(cst[a]), static_cast<int>(cst[u]),
                       static_cast<int>(cst[v])};
    const int cmax_a = job.grid.cmax[a];
    const float* t = kKind == 0 ? job.dhi[a] : job.dlo[a];
    const __m256 p0a = _mm256_load_ps(q.p0a), inv_da = _mm256_load_ps(q.inv_da);
    const __m256 p0u = _mm256_load_ps(q.p0u), du = _mm256_load_ps(q.du);
    const __m256 p0v = _mm256_load_ps(q.p0v), dv = _mm256_load_ps(q.dv);
    const __m256i klo = _mm256_load_si256(reinterpret_cast<const __m256i*>(q.klo));
    const __m256i khi = _mm256_load_si256(reinterpret_cast<const __m256i*>(q.khi));
    const __m256 none = _mm256_set1_ps(kKind == 0 ? -std::numeric_limits<float>::infinity()
                                                  : std::numeric_limits<float>::infinity());
    for (int k = kmin; k <= kmax;) {
        const int layer = (k * q.n) >> 3;
        const int k1 = q.n <= 8 ? std::min(kmax, ((layer + 1) * 8 - 1) / q.n) : k;
        __m256i iu0, iv0, iu1, iv1;
        knot_cells8(q, p0a, inv_da, p0u, du, p0v, dv, k, iu0, iv0);
        knot_cells8(q, p0a, inv_da, p0u, du, p0v, dv, k1, iu1, iv1);
        const __m256i ia0 = _mm256_set1_epi32(std::clamp(k * q.n, 0, cmax_a));
        const __m256i ia1 = _mm256_set1_epi32(std::clamp(k1 * q.n, 0, cmax_a));
        __m256 b = chunk_bound8<kKind>(t, cs, ia0, ia1, iu0, iu1, iv0, iv1, 0);
        const __m256i out = _mm256_or_si256(_mm256_cmpgt_epi32(klo, _mm256_set1_epi32(k1)),
                                            _mm256_cmpgt_epi32(_mm256_set1_epi32(k), khi));
        b = _mm256_blendv_ps(b, none, _mm256_castsi256_ps(out));
        ch.bound.resize(ch.bound.size() + 8);
        _mm256_storeu_ps(ch.bound.data() + ch.bound.size() - 8, b);
        ch.first.push_back(k), ch.last.push_back(k1);
        k = k1 + 1;
    }
    fold_needed_chunks<kKind>(
        ch, m,
        [&](int k0, int k1) {
            simd::packet_fold_i16<kPaper, kKind>(p, q, k0, k1, m);
            for (int l = 0; l < 8; ++l)
                taken[l] += std::max(0, std::min(k1, q.khi[l]) - std::max(k0, q.klo[l]) + 1);
        },
        [&](int k0) { prefetch_knots(p, q, k0, std::min(kmax, k0 + 3)); });
}

/// The voxel cells step s of the packet's lanes reads, as tri_packet_fold_i16 computes its
/// position.
PLANECAST_AVX2 inline void tri_cells8(const simd::TriPacket& q, int s, __m256i& i, __m256i& j,
                                      __m256i& k) noexcept {
    const __m256 tau = _mm256_add_ps(
        _mm256_load_ps(q.off),
        _mm256_mul_ps(_mm256_cvtepi32_ps(_mm256_set1_epi32(s)), _mm256_set1_ps(q.step)));
    i = simd::cell8(_mm256_add_ps(_mm256_load_ps(q.p0x), _mm256_mul_ps(tau, _mm256_load_ps(q.dx))),
                    q.geo.cmax[0]);
    j = simd::cell8(_mm256_add_ps(_mm256_load_ps(q.p0y), _mm256_mul_ps(tau, _mm256_load_ps(q.dy))),
                    q.geo.cmax[1]);
    k = simd::cell8(_mm256_add_ps(_mm256_load_ps(q.p0z), _mm256_mul_ps(tau, _mm256_load_ps(q.dz))),
                    q.geo.cmax[2]);
}

/// Trilinear packets with skipping: chunks of steps that move at most 7 voxels along any axis
/// (so that a lane's chunk reads at most 2 cells per axis).
template <int kKind>
PLANECAST_AVX2 void skip_fold_tri(const Job& job, const std::int16_t* p, const simd::TriPacket& q,
                                  int smax, float* m, std::int64_t* taken) {
    SkipChunks& ch = skip_chunks();
    float dmax = 0.0f;
    for (int l = 0; l < 8; ++l)
        if (q.count[l] > 0)
            dmax = std::max({dmax, std::abs(q.dx[l]), std::abs(q.dy[l]), std::abs(q.dz[l])});
    const float span = 7.0f / (q.step * dmax);
    const int len = span < 1e6f ? std::max(1, 1 + static_cast<int>(span)) : 1000000;
    const int cs[3] = {1, job.nc[0], job.nc[0] * job.nc[1]};
    const float* t = kKind == 0 ? job.dhi[3] : job.dlo[3];
    const __m256i count = _mm256_load_si256(reinterpret_cast<const __m256i*>(q.count));
    const __m256 none = _mm256_set1_ps(kKind == 0 ? -std::numeric_limits<float>::infinity()
                                                  : std::numeric_limits<float>::infinity());
    for (int s = 0; s < smax; s += len) {
        const int s1 = std::min(smax, s + len);
        __m256i i0, j0, k0, i1, j1, k1;
        tri_cells8(q, s, i0, j0, k0);
        tri_cells8(q, s1 - 1, i1, j1, k1);
        __m256 b = chunk_bound8<kKind>(t, cs, i0, i1, j0, j1, k0, k1, 1);
        const __m256i in = _mm256_cmpgt_epi32(count, _mm256_set1_epi32(s));
        b = _mm256_blendv_ps(none, b, _mm256_castsi256_ps(in));
        ch.bound.resize(ch.bound.size() + 8);
        _mm256_storeu_ps(ch.bound.data() + ch.bound.size() - 8, b);
        ch.first.push_back(s), ch.last.push_back(s1 - 1);
    }
    fold_needed_chunks<kKind>(
        ch, m,
        [&](int s0, int s1) {
            simd::tri_packet_fold_i16<kKind>(p, q, s1 + 1, m, s0);
            for (int l = 0; l < 8; ++l) taken[l] += std::max(0, std::min(s1 + 1, q.count[l]) - s0);
        },
        [&](int s0) { prefetch_steps(p, q, s0, std::min(smax - 1, s0 + 3)); });
}

#endif

}  // namespace planecast::render::detail
