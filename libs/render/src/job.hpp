// SPDX-License-Identifier: Apache-2.0 — libs/render/src/job.hpp: what one image's kernels read
// (Job: lookup tables, prepared resources, the output), the per-pixel ray (lane_ray, jitter) and
// put_pixel.
#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>
#include <vector>

#include "preintegrate.hpp"
#include "ray.hpp"

namespace planecast::render::detail {

/// The TF on a regular HU grid, RGBA (opacity possibly corrected for the step), lerped.
struct Lut {
    std::vector<float> rgba;
    float hu_min = 0, inv_step = 1;
    int n = 1;
    [[gnu::always_inline]] void at(float hu, float out[4]) const noexcept {
        const float x = (hu - hu_min) * inv_step;
        const float last = static_cast<float>(n - 1);
        const float xc = x > 0.0f ? (x < last ? x : last) : 0.0f;
        const int i = static_cast<int>(xc);
        const int j = std::min(i + 1, n - 1);
        const float f = xc - static_cast<float>(i);
        const float* a = &rgba[4 * i];
        const float* b = &rgba[4 * j];
        for (int c = 0; c < 4; ++c) out[c] = a[c] + f * (b[c] - a[c]);
    }
};

/// A 1-D table over [0, x_max] (opacity correction of pre-classified alpha, gradient opacity).
struct Table {
    std::vector<float> v;
    float inv_step = 1;
    [[gnu::always_inline]] float at(float x) const noexcept {
        const float xs = x * inv_step;
        const float last = static_cast<float>(v.size() - 1);
        const float xc = xs > 0.0f ? (xs < last ? xs : last) : 0.0f;
        const auto i = static_cast<std::size_t>(xc);
        const std::size_t j = std::min(i + 1, v.size() - 1);
        return v[i] + (xc - static_cast<float>(i)) * (v[j] - v[i]);
    }
};

enum Flag : int { kFlagShade = 1, kFlagGop = 2, kFlagEt = 4 };

/// MIP/MinIP skipping: a cell's bounds are widened by at least this fraction of its value range
/// (render.cpp, Job::blo/bhi).
inline constexpr float kBoundMargin = 1e-3f;

struct Job {
    Grid grid{};
    core::Affine p2i;
    const RayGenerator* rays = nullptr;
    const RenderSettings* s = nullptr;
    core::VoxelType type = core::VoxelType::Int16;
    const void* voxels = nullptr;
    const std::array<std::uint8_t, 4>* rgba = nullptr;  // pre-classified copy
    Lut lut_corr, lut_raw;
    Table alpha_corr, gop;
    float step = 0.5f, unit_inv = 1.0f, et = 1.0f;
    float grad_m[9]{};  // index-space gradient -> LPS (inverse transpose of index_to_patient)
    float ka = 0.1f, kd = 0.9f, ks = 0.2f, power = 10.0f;
    int flags = 0;
    // Empty-space skipping: occupancy of B³ macro cells
    bool ess = false;
    const std::vector<std::uint8_t>* occ = nullptr;
    // MIP/MinIP skipping: bounds of every value a sample in a macro cell can take, the cell's
    // min/max HU widened by max(reach, kBoundMargin) · (max − min) (reach 1: the paper's 3-vertex
    // formula reaches 2·max − min; the margin covers a fraction a float rounding puts a hair
    // outside [0, 1] at the domain's faces)
    const float* blo = nullptr;
    const float* bhi = nullptr;
    // The same bounds over 2 cells along each of two axes (dlo/dhi[a]: the axes other than a,
    // the knots of family a) or all three (index 3, trilinear): the packets' one-gather bound
    const float* dlo[4]{};
    const float* dhi[4]{};
    int nc[3]{1, 1, 1};
    int cell = 8;
    // Output
    float* out = nullptr;
    int width = 0, height = 0, tile = 16, tiles_x = 1, tiles_y = 1;
    std::vector<std::int64_t>* tile_samples = nullptr;
    std::vector<std::int64_t>* tile_hits = nullptr;
    bool* packets = nullptr;  ///< set when the image goes in 8-lane packets (RenderResult)
    // Pre-integrated classification (composite, classification "preintegrated")
    const PreintTable* preint = nullptr;
};

inline float jitter01(std::uint64_t seed, int x, int y) noexcept {
    std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (static_cast<std::uint64_t>(y) * 65536u +
                                                      static_cast<std::uint64_t>(x) + 1u);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return static_cast<float>(z >> 40) * (1.0f / 16777216.0f);
}

/// Writes pixel (x, y): the ray's colour over the background, composited last.
inline void put_pixel(const Job& job, int x, int y, const float px[4]) noexcept {
    const auto& bg = job.s->background;
    const float rest = (1.0f - px[3]) * static_cast<float>(bg[3]);
    float* o = job.out + 4 * (static_cast<std::size_t>(y) * job.width + x);
    o[0] = px[0] + rest * static_cast<float>(bg[0]);
    o[1] = px[1] + rest * static_cast<float>(bg[1]);
    o[2] = px[2] + rest * static_cast<float>(bg[2]);
    o[3] = px[3] + rest;
}

/// A ray of the image (a packet's lane or a pixel): its setup and frame (jittered when the
/// scene asks), or none if it misses the volume.
struct LaneRay {
    core::Ray r;
    RaySetup rs;
    RayFrame fr;
};
inline std::optional<LaneRay> lane_ray(const Job& job, int x, int y) {
    const RenderSettings& s = *job.s;
    const core::Ray r = job.rays->ray(x, y);
    const RaySetup rs = setup_ray(job.grid, job.p2i, r, s.effects);
    if (!rs.hit) return std::nullopt;
    const float off = kEffectsBuilt && s.effects.jitter_seed
                          ? jitter01(*s.effects.jitter_seed, x, y) * job.step
                          : 0.0f;
    return LaneRay{r, rs, make_frame(job.grid, rs, off)};
}

}  // namespace planecast::render::detail
