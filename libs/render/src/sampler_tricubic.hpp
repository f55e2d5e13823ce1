// SPDX-License-Identifier: Apache-2.0 — libs/render/src/sampler_tricubic.hpp: the tricubic
// sampler at the regular step: Catmull–Rom (Keys' cubic convolution, a = −1/2) over the 4×4×4
// voxels around a sample; the higher-order reference the accuracy work compares the trilinear
// and plane samplers against. Scalar only (no AVX2 kernel), so SIMD ≡ scalar holds trivially.
#pragma once

#include <algorithm>

#include "sampler_trilinear.hpp"

namespace planecast::render::detail {

/// The weights of one axis onto the voxels c − 1 .. c + 2 (index i[n], weight w[n]) at fraction
/// t of cell c. Catmull–Rom, E. Catmull and R. Rom, "A class of local interpolating splines"
/// (1974), in the cubic-convolution form of R. Keys, "Cubic convolution interpolation for
/// digital image processing", IEEE Trans. ASSP 29(6), 1981, a = −1/2: interpolating, exact on
/// quadratics. Taps beyond the grid are linear extrapolations of the last two voxels (Keys'
/// boundary condition, so linear fields stay exact up to the faces); an extent of 1 is one
/// voxel with weight 1.
struct CubicTaps {
    int i[4];
    float w[4];
};
inline CubicTaps cubic_taps(float x, int ext, int cmax) noexcept {
    CubicTaps t{};
    if (ext < 2) {
        t.w[1] = 1.0f;
        return t;  // every index 0
    }
    const int c = cell_of(x, cmax);
    const float f = x - static_cast<float>(c), f2 = f * f, f3 = f2 * f;
    t.w[0] = 0.5f * (2.0f * f2 - f3 - f);
    t.w[1] = 0.5f * (3.0f * f3 - 5.0f * f2 + 2.0f);
    t.w[2] = 0.5f * (4.0f * f2 - 3.0f * f3 + f);
    t.w[3] = 0.5f * (f3 - f2);
    for (int n = 0; n < 4; ++n) t.i[n] = c - 1 + n;
    if (c == 0) {  // voxel −1 = 2·v(0) − v(1)
        t.w[1] += 2.0f * t.w[0], t.w[2] -= t.w[0], t.w[0] = 0.0f, t.i[0] = 0;
    }
    if (c + 2 > ext - 1) {  // voxel E = 2·v(E − 1) − v(E − 2)
        t.w[2] += 2.0f * t.w[3], t.w[1] -= t.w[3], t.w[3] = 0.0f, t.i[3] = ext - 1;
    }
    return t;
}

/// Σ w[n]·v[n] as v[1] + Σ w[n]·(v[n] − v[1]) (the weights sum to 1): a constant stays exact.
template <class V>
inline V cubic1(const V v[4], const float w[4]) noexcept {
    return v[1] + (w[0] * (v[0] - v[1]) + w[2] * (v[2] - v[1]) + w[3] * (v[3] - v[1]));
}

/// Tricubic value at a continuous index (64 taps, separable: x, then y, then z).
template <class F>
inline typename F::Value tricubic(const F& f, const Grid& g, float x, float y, float z) noexcept {
    using Value = typename F::Value;
    const CubicTaps tx = cubic_taps(x, g.ext[0], g.cmax[0]);
    const CubicTaps ty = cubic_taps(y, g.ext[1], g.cmax[1]);
    const CubicTaps tz = cubic_taps(z, g.ext[2], g.cmax[2]);
    Value vz[4];
    for (int c = 0; c < 4; ++c) {
        Value vy[4];
        for (int b = 0; b < 4; ++b) {
            const std::int64_t row = ty.i[b] * g.stride[1] + tz.i[c] * g.stride[2];
            Value vx[4];
            for (int a = 0; a < 4; ++a) vx[a] = f.load(row + tx.i[a]);
            vy[b] = cubic1(vx, tx.w);
        }
        vz[c] = cubic1(vy, ty.w);
    }
    return valid(
        cubic1(vz, tz.w));  // pre-classified RGBA: Catmull–Rom overshoots, clamped to valid colours
}

/// The tricubic sampler: samples at tau = offset + s·step, as TrilinearCursor, one at a time.
template <class F>
class TricubicCursor : public RegularSampler<F> {
    using Base = RegularSampler<F>;

public:
    TricubicCursor(const F& f, const Grid& g, const RaySetup&, const RayFrame& fr, float step,
                   PlaneFamily)
        : Base(f, g, fr, step) {}
    template <class C>
    bool run(float ta, float tb, C& consume) noexcept {
        const float end = this->m_steps.end(tb);
        return this->samples(
            this->m_steps.first(ta), end, consume,
            [this](float x, float y, float z) { return tricubic(this->m_f, this->m_g, x, y, z); });
    }
};

}  // namespace planecast::render::detail
