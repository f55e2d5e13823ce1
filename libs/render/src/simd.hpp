// SPDX-License-Identifier: Apache-2.0 — libs/render/src/simd.hpp: AVX2 kernels for int16 volumes
// (8 trilinear samples, 8 plane crossings per call), chosen at run time by CPU detection; the
// scalar code in field.hpp and the samplers is the fallback and computes bit-identical values (same
// float operations in the same order, no FMA: the library builds with -ffp-contract=off).
#pragma once

#include <cstdint>

#if defined(__x86_64__) && defined(__GNUC__)
#define PLANECAST_RENDER_X86 1
#include <immintrin.h>
#define PLANECAST_AVX2 __attribute__((target("avx2")))
#else
#define PLANECAST_RENDER_X86 0
#endif

namespace planecast::render::detail::simd {

/// True when the CPU runs AVX2 (checked once). The kernels below need it.
inline bool cpu_has_avx2() noexcept {
#if PLANECAST_RENDER_X86
    static const bool has = __builtin_cpu_supports("avx2") != 0;
    return has;
#else
    return false;
#endif
}

/// Geometry of the int16 kernels, all indices in int32 (the volume has < 2^31 voxels).
struct TriParams {
    float p0[3], d[3];
    float off, step;
    int cmax[3];
    int st1, st2, oy, oz;  ///< strides of y and z; neighbour offsets (x's is 1)
};

/// One plane family's crossings: j = j0 + dj·lane; x_role: 0 = x is the normal axis, 1 = x is
/// the in-plane u axis, 2 = x is the in-plane v axis.
struct PlaneParams {
    float p0a, inv_da, p0u, du, p0v, dv;
    int st_a, st_u, st_v, off_u, off_v, cmax_u, cmax_v;
    int x_role;
};

#if PLANECAST_RENDER_X86

PLANECAST_AVX2 inline __m256 lerp8(__m256 a, __m256 b, __m256 w) noexcept {
    return _mm256_add_ps(a, _mm256_mul_ps(w, _mm256_sub_ps(b, a)));
}
PLANECAST_AVX2 inline __m256i cell8(__m256 x, int cmax) noexcept {
    const __m256i i = _mm256_cvttps_epi32(x);
    return _mm256_min_epi32(_mm256_max_epi32(i, _mm256_setzero_si256()), _mm256_set1_epi32(cmax));
}
/// The 32-bit words at int16 indices idx (voxels idx and idx + 1): eight plain 32-bit loads
/// inserted into a vector. Plain loads, not gathers: on the AMD EPYC (Zen 4 class) head MIP,
/// 1 thread, loaded machine, medians of 4-5 interleaved runs: knots 178 -> 213 M crossings/s,
/// trilinear 0.3 mm 160 -> 204 M samples/s (docs/render.md).
[[gnu::always_inline]] PLANECAST_AVX2 inline __m256i word8(const std::int16_t* p,
                                                           __m256i idx) noexcept {
    alignas(32) int ix[8];
    _mm256_store_si256(reinterpret_cast<__m256i*>(ix), idx);
    int w[8];
    for (int l = 0; l < 8; ++l) __builtin_memcpy(&w[l], p + ix[l], 4);
    return _mm256_setr_epi32(w[0], w[1], w[2], w[3], w[4], w[5], w[6], w[7]);
}
/// The two int16 of each 32-bit word (low = the lower index), as floats.
[[gnu::always_inline]] PLANECAST_AVX2 inline __m256 low8(__m256i w) noexcept {
    return _mm256_cvtepi32_ps(_mm256_srai_epi32(_mm256_slli_epi32(w, 16), 16));
}
[[gnu::always_inline]] PLANECAST_AVX2 inline __m256 high8(__m256i w) noexcept {
    return _mm256_cvtepi32_ps(_mm256_srai_epi32(w, 16));
}
/// Voxels idx and idx + 1 (one 32-bit load of two int16), as floats.
[[gnu::always_inline]] PLANECAST_AVX2 inline void pair8(const std::int16_t* p, __m256i idx,
                                                        __m256& lo, __m256& hi) noexcept {
    const __m256i w = word8(p, idx);
    lo = low8(w);
    hi = high8(w);
}
/// Voxel idx alone (the load reads idx + 1 too: callers guarantee it is inside the row).
[[gnu::always_inline]] PLANECAST_AVX2 inline __m256 single8(const std::int16_t* p,
                                                            __m256i idx) noexcept {
    return low8(word8(p, idx));
}

/// MIP (kKind 0: m = v > m ? v : m per lane) or MinIP (1: v < m) of 8 values into acc.
template <int kKind>
PLANECAST_AVX2 inline __m256 fold8(__m256 v, __m256 acc) noexcept {
    if constexpr (kKind == 0) return _mm256_max_ps(v, acc);  // v > acc ? v : acc
    return _mm256_min_ps(v, acc);                            // v < acc ? v : acc
}
/// Trilinear values at index positions (x, y, z) (as `trilinear` computes them). Needs an x
/// extent >= 2 (the x neighbour is the next int16 of the row).
[[gnu::always_inline]] PLANECAST_AVX2 inline __m256 trilinear_values8(const std::int16_t* p,
                                                                      const TriParams& q, __m256 x,
                                                                      __m256 y, __m256 z) noexcept {
    const __m256i i = cell8(x, q.cmax[0]), j = cell8(y, q.cmax[1]), k = cell8(z, q.cmax[2]);
    const __m256 fx = _mm256_sub_ps(x, _mm256_cvtepi32_ps(i));
    const __m256 fy = _mm256_sub_ps(y, _mm256_cvtepi32_ps(j));
    const __m256 fz = _mm256_sub_ps(z, _mm256_cvtepi32_ps(k));
    const __m256i b =
        _mm256_add_epi32(_mm256_add_epi32(i, _mm256_mullo_epi32(j, _mm256_set1_epi32(q.st1))),
                         _mm256_mullo_epi32(k, _mm256_set1_epi32(q.st2)));
    const __m256i oy = _mm256_set1_epi32(q.oy), oz = _mm256_set1_epi32(q.oz);
    __m256 a0, a1, b0, b1, c0, c1, d0, d1;
    pair8(p, b, a0, a1);
    pair8(p, _mm256_add_epi32(b, oy), b0, b1);
    pair8(p, _mm256_add_epi32(b, oz), c0, c1);
    pair8(p, _mm256_add_epi32(_mm256_add_epi32(b, oz), oy), d0, d1);
    const __m256 c00 = lerp8(a0, a1, fx), c10 = lerp8(b0, b1, fx);
    const __m256 c01 = lerp8(c0, c1, fx), c11 = lerp8(d0, d1, fx);
    return lerp8(lerp8(c00, c10, fy), lerp8(c01, c11, fy), fz);
}

/// Trilinear samples s0 .. s0 + 7 at tau = off + s·step (as TrilinearCursor computes them).
/// Needs an x extent >= 2 (the x neighbour is the next int16 of the row). Always inlined: GCC
/// kept it out of line in the build with effects (a call per 8 samples, +3.4 % on trilinear
/// MIP against the build without effects, issue 12's 2 % rule) but not in the other.
PLANECAST_AVX2 __attribute__((always_inline)) inline void trilinear8_i16(const std::int16_t* p,
                                                                         const TriParams& q, int s0,
                                                                         float* out) noexcept {
    const __m256i lanes = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    const __m256 s = _mm256_cvtepi32_ps(_mm256_add_epi32(_mm256_set1_epi32(s0), lanes));
    const __m256 tau =
        _mm256_add_ps(_mm256_set1_ps(q.off), _mm256_mul_ps(s, _mm256_set1_ps(q.step)));
    const __m256 x =
        _mm256_add_ps(_mm256_set1_ps(q.p0[0]), _mm256_mul_ps(tau, _mm256_set1_ps(q.d[0])));
    const __m256 y =
        _mm256_add_ps(_mm256_set1_ps(q.p0[1]), _mm256_mul_ps(tau, _mm256_set1_ps(q.d[1])));
    const __m256 z =
        _mm256_add_ps(_mm256_set1_ps(q.p0[2]), _mm256_mul_ps(tau, _mm256_set1_ps(q.d[2])));
    _mm256_storeu_ps(out, trilinear_values8(p, q, x, y, z));
}

/// Eight rays at the regular step, lane = ray (trilinear MIP/MinIP packets): sample s of lane l
/// at tau = off[l] + s·step, position p0[l] + tau·d[l], as that ray's TrilinearCursor; lane l
/// folds samples 0 .. count[l] − 1. `geo` holds the shared grid fields (cmax, strides, offsets).
struct TriPacket {
    alignas(32) float p0x[8]{}, p0y[8]{}, p0z[8]{}, dx[8]{}, dy[8]{}, dz[8]{}, off[8]{};
    alignas(32) int count[8]{};
    float step = 1;
    TriParams geo{};
};

/// MIP (kKind 0) / MinIP (1) of the packet's samples s0 .. s1 − 1 folded into m[lane]: the eight
/// rays' samples of one step lie side by side, so they share their cache lines, as the plane
/// packets (packet_fold_i16) do.
template <int kKind>
PLANECAST_AVX2 inline void tri_packet_fold_i16(const std::int16_t* p, const TriPacket& q, int s1,
                                               float* m, int s0 = 0) noexcept {
    const __m256i count = _mm256_load_si256(reinterpret_cast<const __m256i*>(q.count));
    const __m256 p0x = _mm256_load_ps(q.p0x), p0y = _mm256_load_ps(q.p0y),
                 p0z = _mm256_load_ps(q.p0z);
    const __m256 dx = _mm256_load_ps(q.dx), dy = _mm256_load_ps(q.dy), dz = _mm256_load_ps(q.dz);
    const __m256 off = _mm256_load_ps(q.off), step = _mm256_set1_ps(q.step);
    __m256 acc = _mm256_loadu_ps(m);
    for (int s = s0; s < s1; ++s) {
        const __m256i sv = _mm256_set1_epi32(s);
        const __m256 tau = _mm256_add_ps(off, _mm256_mul_ps(_mm256_cvtepi32_ps(sv), step));
        const __m256 x = _mm256_add_ps(p0x, _mm256_mul_ps(tau, dx));
        const __m256 y = _mm256_add_ps(p0y, _mm256_mul_ps(tau, dy));
        const __m256 z = _mm256_add_ps(p0z, _mm256_mul_ps(tau, dz));
        const __m256 val = trilinear_values8(p, q.geo, x, y, z);
        const __m256i in = _mm256_cmpgt_epi32(count, sv);
        acc = _mm256_blendv_ps(acc, fold8<kKind>(val, acc), _mm256_castsi256_ps(in));
    }
    _mm256_storeu_ps(m, acc);
}

/// Voxel index of the cell corner of crossings j0 + dj·lane, and the in-plane fractions.
[[gnu::always_inline]] PLANECAST_AVX2 inline __m256i plane_index8(const PlaneParams& q, int j0,
                                                                  int dj, __m256& fu,
                                                                  __m256& fv) noexcept {
    const __m256i lanes =
        _mm256_mullo_epi32(_mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7), _mm256_set1_epi32(dj));
    const __m256i j = _mm256_add_epi32(_mm256_set1_epi32(j0), lanes);
    const __m256 tau = _mm256_mul_ps(_mm256_sub_ps(_mm256_cvtepi32_ps(j), _mm256_set1_ps(q.p0a)),
                                     _mm256_set1_ps(q.inv_da));
    const __m256 u = _mm256_add_ps(_mm256_set1_ps(q.p0u), _mm256_mul_ps(tau, _mm256_set1_ps(q.du)));
    const __m256 v = _mm256_add_ps(_mm256_set1_ps(q.p0v), _mm256_mul_ps(tau, _mm256_set1_ps(q.dv)));
    const __m256i iu = cell8(u, q.cmax_u), iv = cell8(v, q.cmax_v);
    fu = _mm256_sub_ps(u, _mm256_cvtepi32_ps(iu));
    fv = _mm256_sub_ps(v, _mm256_cvtepi32_ps(iv));
    return _mm256_add_epi32(_mm256_add_epi32(_mm256_mullo_epi32(j, _mm256_set1_epi32(q.st_a)),
                                             _mm256_mullo_epi32(iu, _mm256_set1_epi32(q.st_u))),
                            _mm256_mullo_epi32(iv, _mm256_set1_epi32(q.st_v)));
}

/// Starts loading the voxels of crossings j0 + dj·lane (prefetches never fault, so lanes
/// beyond the ray's last crossing are harmless).
PLANECAST_AVX2 inline void plane_prefetch8_i16(const std::int16_t* p, const PlaneParams& q, int j0,
                                               int dj) noexcept {
    __m256 fu, fv;
    alignas(32) int idx[8];
    _mm256_store_si256(reinterpret_cast<__m256i*>(idx), plane_index8(q, j0, dj, fu, fv));
    const auto base = reinterpret_cast<std::uintptr_t>(p);
    const std::uintptr_t far = 2u * static_cast<std::uintptr_t>(q.off_u + q.off_v);
    for (int i = 0; i < 8; ++i) {
        const std::uintptr_t a = base + 2u * static_cast<std::uintptr_t>(idx[i]);
        _mm_prefetch(reinterpret_cast<const char*>(a), _MM_HINT_T0);
        _mm_prefetch(reinterpret_cast<const char*>(a + far), _MM_HINT_T0);
    }
}

/// The bilinear (or eq. 10) value at cell corners b with in-plane fractions (fu, fv).
template <bool kPaper>
[[gnu::always_inline]] PLANECAST_AVX2 inline __m256 plane_values8(const std::int16_t* p, __m256i b,
                                                                  __m256 fu, __m256 fv, int off_u,
                                                                  int off_v, int x_role) noexcept {
    const __m256i ou = _mm256_set1_epi32(off_u), ov = _mm256_set1_epi32(off_v);
    __m256 i0, i1, i2, i3;
    if (x_role == 1) {  // u = x: (i0, i1) and (i3, i2) are pairs
        pair8(p, b, i0, i1);
        if constexpr (kPaper)
            i3 = single8(p, _mm256_add_epi32(b, ov)), i2 = i3;
        else
            pair8(p, _mm256_add_epi32(b, ov), i3, i2);
    } else if (x_role == 2) {  // v = x: (i0, i3) and (i1, i2) are pairs
        pair8(p, b, i0, i3);
        if constexpr (kPaper)
            i1 = single8(p, _mm256_add_epi32(b, ou)), i2 = i1;
        else
            pair8(p, _mm256_add_epi32(b, ou), i1, i2);
    } else {
        i0 = single8(p, b);
        i1 = single8(p, _mm256_add_epi32(b, ou));
        i3 = single8(p, _mm256_add_epi32(b, ov));
        i2 = kPaper ? i3 : single8(p, _mm256_add_epi32(_mm256_add_epi32(b, ou), ov));
    }
    if constexpr (kPaper) {
        return _mm256_add_ps(_mm256_add_ps(i0, _mm256_mul_ps(fu, _mm256_sub_ps(i1, i0))),
                             _mm256_mul_ps(fv, _mm256_sub_ps(i3, i0)));
    } else {
        return lerp8(lerp8(i0, i1, fu), lerp8(i3, i2, fu), fv);
    }
}

/// In-plane values at crossings j0 + dj·lane (as PlaneLine computes them), bilinear or the
/// paper's eq. 10. Needs an x extent >= 2 and, when x is the normal axis, j <= E_x − 2.
template <bool kPaper>
[[gnu::always_inline]] PLANECAST_AVX2 inline __m256 plane8v_i16(const std::int16_t* p,
                                                                const PlaneParams& q, int j0,
                                                                int dj) noexcept {
    __m256 fu, fv;
    const __m256i b = plane_index8(q, j0, dj, fu, fv);
    return plane_values8<kPaper>(p, b, fu, fv, q.off_u, q.off_v, q.x_role);
}
template <bool kPaper>
PLANECAST_AVX2 inline void plane8_i16(const std::int16_t* p, const PlaneParams& q, int j0, int dj,
                                      float* out) noexcept {
    _mm256_storeu_ps(out, plane8v_i16<kPaper>(p, q, j0, dj));
}

/// The 8 lanes' extremum folded into m (the max/min of values without NaN or -0: any order).
template <int kKind>
PLANECAST_AVX2 inline float fold_lanes(__m256 acc, float m) noexcept {
    alignas(32) float l[8];
    _mm256_store_ps(l, acc);
    for (float x : l) m = kKind == 0 ? (x > m ? x : m) : (x < m ? x : m);
    return m;
}

/// Eight rays of one plane family, lane = ray (ray packets, knot MIP/MinIP): knot k of lane l
/// lies on plane N·k at tau = (N·k − p0a[l])·inv_da[l], in-plane at p0u[l] + tau·du[l],
/// p0v[l] + tau·dv[l], exactly as PlaneParams's crossings of that ray. Lane l folds knots
/// klo[l] .. khi[l] (none when klo > khi).
struct PacketParams {
    alignas(32) float p0a[8]{}, inv_da[8]{}, p0u[8]{}, du[8]{}, p0v[8]{}, dv[8]{};
    alignas(32) int klo[8]{}, khi[8]{};
    int n = 1;
    int st_a = 0, st_u = 0, st_v = 0, off_u = 0, off_v = 0, cmax_u = 0, cmax_v = 0, x_role = 0;
};

/// MIP (kKind 0) / MinIP (1) of the knots k0 .. k1 of the packet's lanes, folded into m[lane].
/// The lanes' crossings of one plane lie side by side, so one plane's cache lines serve all
/// eight rays at once (one ray at a time would read them eight times, each time from L2 or
/// further). Needs what plane8_i16 needs (x extent >= 2; N·k1 <= E_x − 2 when x_role = 0).
/// The cache lines of lanes 0 and 7 kAheadP knots on are prefetched (head MIP, 1 thread, 3
/// interleaved runs: none 265-274 M/s, 2 ahead 281-288, 4 ahead 306-320, 8 ahead 275-316;
/// gathers instead of plain loads 189-207).
template <bool kPaper, int kKind, int kAheadP = 4>
PLANECAST_AVX2 inline void packet_fold_i16(const std::int16_t* p, const PacketParams& q, int k0,
                                           int k1, float* m) noexcept {
    const __m256i klo = _mm256_load_si256(reinterpret_cast<const __m256i*>(q.klo));
    const __m256i khi = _mm256_load_si256(reinterpret_cast<const __m256i*>(q.khi));
    const __m256 p0a = _mm256_load_ps(q.p0a), inv_da = _mm256_load_ps(q.inv_da);
    const __m256 p0u = _mm256_load_ps(q.p0u), du = _mm256_load_ps(q.du);
    const __m256 p0v = _mm256_load_ps(q.p0v), dv = _mm256_load_ps(q.dv);
    const __m256i st_u = _mm256_set1_epi32(q.st_u), st_v = _mm256_set1_epi32(q.st_v);
    __m256 acc = _mm256_loadu_ps(m);
    for (int k = k0; k <= k1; ++k) {
        const int j = k * q.n;
        const __m256i kv = _mm256_set1_epi32(k);
        const __m256 tau =
            _mm256_mul_ps(_mm256_sub_ps(_mm256_cvtepi32_ps(_mm256_set1_epi32(j)), p0a), inv_da);
        const __m256 u = _mm256_add_ps(p0u, _mm256_mul_ps(tau, du));
        const __m256 v = _mm256_add_ps(p0v, _mm256_mul_ps(tau, dv));
        const __m256i iu = cell8(u, q.cmax_u), iv = cell8(v, q.cmax_v);
        const __m256 fu = _mm256_sub_ps(u, _mm256_cvtepi32_ps(iu));
        const __m256 fv = _mm256_sub_ps(v, _mm256_cvtepi32_ps(iv));
        const __m256i b = _mm256_add_epi32(
            _mm256_add_epi32(_mm256_set1_epi32(j * q.st_a), _mm256_mullo_epi32(iu, st_u)),
            _mm256_mullo_epi32(iv, st_v));
        const int b0 = _mm256_extract_epi32(b, 0), b7 = _mm256_extract_epi32(b, 7);
        if constexpr (kAheadP > 0) {
            const std::int64_t ahead = static_cast<std::int64_t>(kAheadP) * q.n * q.st_a;
            const std::int64_t pf = q.off_u + q.off_v;
            __builtin_prefetch(p + (b0 + ahead));
            __builtin_prefetch(p + (b0 + ahead + pf));
            __builtin_prefetch(p + (b7 + ahead));
            __builtin_prefetch(p + (b7 + ahead + pf));
        }
        const __m256 val = plane_values8<kPaper>(p, b, fu, fv, q.off_u, q.off_v, q.x_role);
        const __m256i out =
            _mm256_or_si256(_mm256_cmpgt_epi32(klo, kv), _mm256_cmpgt_epi32(kv, khi));
        acc = _mm256_blendv_ps(fold8<kKind>(val, acc), acc, _mm256_castsi256_ps(out));
    }
    _mm256_storeu_ps(m, acc);
}

/// The regular-step samples s0 .. s0 + 7 of the plane reconstruction (as PlaneCursor::sample
/// computes them), all between two interior planes: their knots are among the 8 consecutive
/// ring entries w, each lane's two picked by a permute (no gather).
struct RingParams {
    float off, step, pa0, da, alo, ahi;
    int dir, base;  ///< entry of w holding crossing k: dir·k + base (0 .. 7 for these samples)
};
PLANECAST_AVX2 inline __m256 plane_samples8(__m256 w, const RingParams& q, int s0) noexcept {
    const __m256i lanes = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    const __m256 s = _mm256_cvtepi32_ps(_mm256_add_epi32(_mm256_set1_epi32(s0), lanes));
    const __m256 tau =
        _mm256_add_ps(_mm256_set1_ps(q.off), _mm256_mul_ps(s, _mm256_set1_ps(q.step)));
    const __m256 xa =
        _mm256_add_ps(_mm256_set1_ps(q.pa0), _mm256_mul_ps(tau, _mm256_set1_ps(q.da)));
    const __m256 xc =
        _mm256_min_ps(_mm256_max_ps(xa, _mm256_set1_ps(q.alo)), _mm256_set1_ps(q.ahi));
    const __m256i k = _mm256_cvttps_epi32(xc);
    const __m256i dir = _mm256_set1_epi32(q.dir);
    const __m256i ik = _mm256_add_epi32(_mm256_mullo_epi32(k, dir), _mm256_set1_epi32(q.base));
    const __m256 vk = _mm256_permutevar8x32_ps(w, ik);
    const __m256 vk1 = _mm256_permutevar8x32_ps(w, _mm256_add_epi32(ik, dir));
    return lerp8(vk, vk1, _mm256_sub_ps(xa, _mm256_cvtepi32_ps(k)));
}

#endif  // PLANECAST_RENDER_X86

}  // namespace planecast::render::detail::simd
