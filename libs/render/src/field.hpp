// SPDX-License-Identifier: Apache-2.0 — libs/render/src/field.hpp: the voxel fields a sampler reads
// (int16/float HU, pre-classified RGBA8), the grid layout and the reconstruction primitives
// every sampler is built from (trilinear, in-plane bilinear or the paper's eq. 10).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>

#include "simd.hpp"

namespace planecast::render::detail {

/// False only in the benchmark's "effects do not exist" build (PLANECAST_RENDER_NO_EFFECTS):
/// there the ray loop has no code for clipping, jitter, empty-space skipping, shading,
/// gradient opacity or early termination at all, the baseline that shows an undeclared effect
/// costs nothing in the normal build (docs/render.md).
#ifdef PLANECAST_RENDER_NO_EFFECTS
inline constexpr bool kEffectsBuilt = false;
#else
inline constexpr bool kEffectsBuilt = true;
#endif

// ---- values -------------------------------------------------------------------------------

/// Opacity-weighted RGBA of the pre-classified field (raw 0..255 units until the compositor).
struct Vec4 {
    float r, g, b, a;
};
inline Vec4 operator+(Vec4 x, Vec4 y) noexcept {
    return {x.r + y.r, x.g + y.g, x.b + y.b, x.a + y.a};
}
inline Vec4 operator-(Vec4 x, Vec4 y) noexcept {
    return {x.r - y.r, x.g - y.g, x.b - y.b, x.a - y.a};
}
inline Vec4 operator*(float w, Vec4 x) noexcept { return {w * x.r, w * x.g, w * x.b, w * x.a}; }
inline float lerp(float a, float b, float w) noexcept { return a + w * (b - a); }
inline Vec4 lerp(Vec4 a, Vec4 b, float w) noexcept { return a + w * (b - a); }

/// Index-space layout: x fastest. `off` is the neighbour offset along an axis (0 when the
/// extent is 1, so every tap reads a valid voxel); `cmax` the largest cell index.
struct Grid {
    int ext[3];
    std::int64_t stride[3];
    std::int64_t off[3];
    int cmax[3];
    float lo[3], hi[3];  ///< domain [0, E-1], or [-0.5, 0.5] for an extent of 1
    /// The AVX2 int16 kernels may be used: CPU support, x extent >= 2 (the x neighbour is the
    /// next voxel of the row), fewer than 2^31 voxels (int32 indices), not disabled.
    bool simd = false;
    /// Plane sampler: knots on every N-th plane of the family (j = 0, N, 2N, ...), set per render.
    int plane_stride = 1;
};

template <class F>
inline constexpr bool kIsInt16Field = false;

template <class T>
struct ScalarField {
    using Value = float;
    const T* p;
    float load(std::int64_t i) const noexcept { return static_cast<float>(p[i]); }
    void prefetch(std::int64_t i) const noexcept { __builtin_prefetch(p + i); }
};
template <>
inline constexpr bool kIsInt16Field<ScalarField<std::int16_t>> = true;

struct RgbaField {
    using Value = Vec4;
    const std::array<std::uint8_t, 4>* p;
    Vec4 load(std::int64_t i) const noexcept {
        const auto& q = p[i];
        return {static_cast<float>(q[0]), static_cast<float>(q[1]), static_cast<float>(q[2]),
                static_cast<float>(q[3])};
    }
    void prefetch(std::int64_t i) const noexcept { __builtin_prefetch(p + i); }
};

inline int cell_of(float x, int cmax) noexcept {
    return std::clamp(static_cast<int>(x), 0, cmax);  // x >= -0.5 here: truncation = floor
}

/// 8-tap trilinear interpolation at a continuous index (clamped to the grid's cells).
template <class F>
inline typename F::Value trilinear(const F& f, const Grid& g, float x, float y, float z) noexcept {
    const int i = cell_of(x, g.cmax[0]), j = cell_of(y, g.cmax[1]), k = cell_of(z, g.cmax[2]);
    const float fx = x - static_cast<float>(i), fy = y - static_cast<float>(j),
                fz = z - static_cast<float>(k);
    const std::int64_t b = i + j * g.stride[1] + k * g.stride[2];
    const std::int64_t ox = g.off[0], oy = g.off[1], oz = g.off[2];
    const auto c00 = lerp(f.load(b), f.load(b + ox), fx);
    const auto c10 = lerp(f.load(b + oy), f.load(b + oy + ox), fx);
    const auto c01 = lerp(f.load(b + oz), f.load(b + oz + ox), fx);
    const auto c11 = lerp(f.load(b + oz + oy), f.load(b + oz + oy + ox), fx);
    return lerp(lerp(c00, c10, fy), lerp(c01, c11, fy), fz);
}

/// One plane family: `a` the normal axis, (u, v) the in-plane axes in cyclic order.
struct PlaneAxes {
    int a, u, v;
    std::int64_t st_a, st_u, st_v, off_u, off_v;
    int cmax_u, cmax_v;
};
inline PlaneAxes plane_axes(const Grid& g, int a) noexcept {
    const int u = (a + 1) % 3, v = (a + 2) % 3;
    return {a,           u,        v,        g.stride[a], g.stride[u],
            g.stride[v], g.off[u], g.off[v], g.cmax[u],   g.cmax[v]};
}

/// The paper's formula extrapolates (fu + fv can reach 2): HU may do so, but opacity-weighted
/// RGBA is clamped to a valid premultiplied colour (0 <= alpha <= 255, 0 <= rgb <= alpha).
inline float valid(float v) noexcept { return v; }
inline Vec4 valid(Vec4 v) noexcept {
    const float a = std::clamp(v.a, 0.0f, 255.0f);
    return {std::clamp(v.r, 0.0f, a), std::clamp(v.g, 0.0f, a), std::clamp(v.b, 0.0f, a), a};
}

/// Value at in-plane position (u, v) on plane `j` of the family: bilinear (4 taps) or the
/// paper's eq. 10, I0 + (I1 - I0)·fu + (I3 - I0)·fv (3 taps, exact on linear fields only).
template <bool kPaper, class F>
inline typename F::Value in_plane(const F& f, const PlaneAxes& pa, int j, float u,
                                  float v) noexcept {
    const int iu = cell_of(u, pa.cmax_u), iv = cell_of(v, pa.cmax_v);
    const float fu = u - static_cast<float>(iu), fv = v - static_cast<float>(iv);
    const std::int64_t b = j * pa.st_a + iu * pa.st_u + iv * pa.st_v;
    const auto i0 = f.load(b);
    const auto i1 = f.load(b + pa.off_u);
    const auto i3 = f.load(b + pa.off_v);
    if constexpr (kPaper) {
        return valid(i0 + fu * (i1 - i0) + fv * (i3 - i0));
    } else {
        const auto i2 = f.load(b + pa.off_u + pa.off_v);
        return lerp(lerp(i0, i1, fu), lerp(i3, i2, fu), fv);
    }
}

}  // namespace planecast::render::detail
