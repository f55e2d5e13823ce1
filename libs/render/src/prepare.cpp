// SPDX-License-Identifier: Apache-2.0 — libs/render/src/prepare.cpp: what an image needs before
// its rays: the grid, the lookup tables, and the prepared resources (macro cells, skip bounds and
// occupancy, the pre-classified RGBA8 copy, the pre-integration table), each built once per key.
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "state.hpp"

#include <planecast/core/check.hpp>
#include <planecast/core/parallel.hpp>

namespace planecast::render {

detail::Grid make_grid(const core::Geometry& g) {
    detail::Grid gr{};
    const std::int64_t st[3] = {1, g.extent[0], g.extent[0] * g.extent[1]};
    for (int a = 0; a < 3; ++a) {
        const int e = static_cast<int>(g.extent[a]);
        gr.ext[a] = e;
        gr.stride[a] = st[a];
        gr.off[a] = e >= 2 ? st[a] : 0;
        gr.cmax[a] = std::max(e - 2, 0);
        // An extent of 1 is a slab one spacing thick around its plane
        gr.lo[a] = e >= 2 ? 0.0f : -0.5f;
        gr.hi[a] = e >= 2 ? static_cast<float>(e - 1) : 0.5f;
    }
    const std::int64_t voxels = g.extent[0] * g.extent[1] * g.extent[2];
    gr.simd = detail::simd::cpu_has_avx2() && gr.ext[0] >= 2 &&
              voxels < std::numeric_limits<std::int32_t>::max();
    return gr;
}

namespace {

/// Cell bounds over 2 cells along each axis but `keep` (keep 3: along all three): out[c] is
/// the max (hi) or min of b over c + {0, 1} per dilated axis, clamped to the last cell.
void dilate_cells(const std::vector<float>& b, const int nc[3], int keep, bool hi,
                  std::vector<float>& out) {
    out.resize(b.size());
    const std::int64_t st[3] = {1, nc[0], static_cast<std::int64_t>(nc[0]) * nc[1]};
    for (int z = 0; z < nc[2]; ++z)
        for (int y = 0; y < nc[1]; ++y)
            for (int x = 0; x < nc[0]; ++x) {
                const int c[3] = {x, y, z};
                int d[3];
                for (int a = 0; a < 3; ++a) d[a] = a != keep && c[a] + 1 < nc[a] ? 1 : 0;
                const std::int64_t i = x + y * st[1] + z * st[2];
                float v = b[static_cast<std::size_t>(i)];
                for (int dz = 0; dz <= d[2]; ++dz)
                    for (int dy = 0; dy <= d[1]; ++dy)
                        for (int dx = 0; dx <= d[0]; ++dx) {
                            const float w =
                                b[static_cast<std::size_t>(i + dx + dy * st[1] + dz * st[2])];
                            v = hi ? std::max(v, w) : std::min(v, w);
                        }
                out[static_cast<std::size_t>(i)] = v;
            }
}

}  // namespace

const MacroCells& Renderer::State::build_cells() {
    cells.ensure(MacroCells::kCell, [&](MacroCells& mc) {
        const auto& e = grid.ext;
        constexpr int kCell = MacroCells::kCell;
        int* nc = mc.nc;
        for (int a = 0; a < 3; ++a) nc[a] = std::max(1, (e[a] - 1 + kCell - 1) / kCell);
        const std::size_t n = static_cast<std::size_t>(nc[0]) * nc[1] * nc[2];
        mc.cmin.assign(n, 0.0f);
        mc.cmax.assign(n, 0.0f);
        core::parallel_for(nc[2], 0, [&](std::int64_t cz) {
            for (int cy = 0; cy < nc[1]; ++cy)
                for (int cx = 0; cx < nc[0]; ++cx) {
                    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
                    const int c[3] = {cx, cy, static_cast<int>(cz)};
                    int v0[3], v1[3];
                    for (int a = 0; a < 3; ++a) {
                        v0[a] = c[a] * kCell;
                        v1[a] = std::min((c[a] + 1) * kCell, e[a] - 1);
                    }
                    for (int k = v0[2]; k <= v1[2]; ++k)
                        for (int j = v0[1]; j <= v1[1]; ++j) {
                            const std::size_t row = (static_cast<std::size_t>(k) * e[1] + j) * e[0];
                            for (int i = v0[0]; i <= v1[0]; ++i) {
                                const float v = value(row + i);
                                lo = std::min(lo, v), hi = std::max(hi, v);
                            }
                        }
                    const std::size_t ci = (static_cast<std::size_t>(cz) * nc[1] + cy) * nc[0] + cx;
                    mc.cmin[ci] = lo, mc.cmax[ci] = hi;
                }
        });
    });
    return cells.value;
}

// The render LUTs from the TF: raw (opacity per unit distance, clamped to [0, 1]) and
// corrected for the regular step.
void build_luts(const window::TransferFunction& tf, double step, bool per_sample, detail::Job& job,
                std::vector<std::string>& warnings) {
    const window::TransferLut lut = window::build_lut(tf);
    PLANECAST_CHECK(!lut.rgba.empty());
    if (lut.coarse)
        warnings.push_back("transfer function \"" + tf.name + "\" varies over too wide a range (" +
                           std::to_string(lut.rgba.size()) + " entries of " +
                           std::to_string(1.0 / lut.inv_step) +
                           " HU): its steepest ramps are blurred");
    const int n = static_cast<int>(lut.rgba.size());
    const double k = step / tf.unit_distance_mm;
    for (detail::Lut* l : {&job.lut_raw, &job.lut_corr}) {
        l->n = n;
        l->hu_min = static_cast<float>(lut.hu_min);
        l->inv_step = static_cast<float>(lut.inv_step);
        l->rgba.resize(4 * static_cast<std::size_t>(n));
    }
    for (int i = 0; i < n; ++i) {
        const double a = std::clamp(static_cast<double>(lut.rgba[i][3]), 0.0, 1.0);
        for (int c = 0; c < 3; ++c)
            job.lut_raw.rgba[4 * i + c] = job.lut_corr.rgba[4 * i + c] =
                std::clamp(lut.rgba[i][c], 0.0f, 1.0f);
        job.lut_raw.rgba[4 * i + 3] = static_cast<float>(a);
        job.lut_corr.rgba[4 * i + 3] =
            per_sample ? static_cast<float>(a) : static_cast<float>(1.0 - std::pow(1.0 - a, k));
    }
    // Pre-classified alpha correction over alpha in [0, 1]
    job.alpha_corr.v.resize(4097);
    job.alpha_corr.inv_step = 4096.0f;
    for (int i = 0; i <= 4096; ++i)
        job.alpha_corr.v[i] = static_cast<float>(1.0 - std::pow(1.0 - i / 4096.0, k));
    // Gradient opacity over |gradient| in HU/mm
    if (!tf.gradient_opacity.empty()) {
        const double gmax = std::max(tf.gradient_opacity.back().hu, 1.0);
        job.gop.v.resize(1025);
        job.gop.inv_step = static_cast<float>(1024.0 / gmax);
        for (int i = 0; i <= 1024; ++i)
            job.gop.v[i] =
                static_cast<float>(std::clamp(tf.gradient_opacity_at(i * gmax / 1024.0), 0.0, 1.0));
    }
}

void Renderer::State::prepare_preclassified(detail::Job& job, int threads) {
    rgba.ensure(job.lut_raw.rgba, [&](std::vector<std::array<std::uint8_t, 4>>& out) {
        out.resize(volume->size());
        const std::int64_t plane = grid.stride[2];
        core::parallel_for(grid.ext[2], threads, [&](std::int64_t k) {
            for (std::int64_t i = k * plane; i < (k + 1) * plane; ++i) {
                float e[4];
                job.lut_raw.at(value(static_cast<std::size_t>(i)), e);
                auto& q = out[static_cast<std::size_t>(i)];
                for (int c = 0; c < 3; ++c)
                    q[c] = static_cast<std::uint8_t>(std::lround(255.0f * e[c] * e[3]));
                q[3] = static_cast<std::uint8_t>(std::lround(255.0f * e[3]));
            }
        });
    });
    job.rgba = rgba.value.data();
}

double Renderer::State::prepare_preintegration(detail::Job& job,
                                               const window::TransferFunction& tf) {
    std::vector<float> key = job.lut_raw.rgba;
    key.insert(key.end(), {job.lut_raw.hu_min, job.lut_raw.inv_step, job.unit_inv});
    double seconds = 0.0;
    preint.ensure(key, [&](detail::PreintTable& t) {
        const auto t0 = std::chrono::steady_clock::now();
        t = detail::build_preint_table(job.lut_raw.rgba, job.lut_raw.n, job.lut_raw.hu_min,
                                       job.lut_raw.inv_step, 1.0 / tf.unit_distance_mm);
        seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    });
    job.preint = &preint.value;
    return seconds;
}

// Empty-space skipping. Composite: a cell is empty when the TF is transparent over every value
// its interpolation can reach. MIP/MinIP: a cell whose max <= the ray's running max (MinIP:
// min >= running min) is skipped, whatever the TF (exact). Average: every sample.
void Renderer::State::prepare_skipping(detail::Job& job, const RenderSettings& s) {
    const bool composite = s.mode == Mode::Composite;
    const bool extremum = s.mode == Mode::Mip || s.mode == Mode::Minip;
    // Tricubic reads a voxel beyond its macro cell and overshoots: it samples everything
    job.ess = s.effects.empty_space_skipping && (composite || extremum) &&
              s.sampler != SamplerKind::Tricubic;
    if (!job.ess) return;
    // The paper's 3-vertex formula reaches [2·min − max, 2·max − min] of its cell (fu + fv <= 2);
    // pre-classified RGBA is clamped to valid colours, so its opacity stays within the cell's
    const bool paper = s.sampler == SamplerKind::Plane && s.plane_interp == PlaneInterp::Paper;
    const float reach =
        paper && !(composite && s.classification == Classification::Pre) ? 1.0f : 0.0f;
    const MacroCells& mc = build_cells();
    std::copy(std::begin(mc.nc), std::end(mc.nc), job.nc);
    job.cell = MacroCells::kCell;
    if (extremum) {
        // Every value a sample in the cell can take lies in [blo, bhi]: its voxels' range,
        // widened by the interpolation's reach, and at least by kBoundMargin of it (a sample
        // a float rounding puts a hair outside the domain extrapolates by that much)
        bounds.ensure(std::max(reach, detail::kBoundMargin), [&](SkipBounds& b) {
            const float k = std::max(reach, detail::kBoundMargin);
            b.blo.resize(mc.cmin.size());
            b.bhi.resize(mc.cmin.size());
            for (std::size_t c = 0; c < mc.cmin.size(); ++c) {
                const float w = k * (mc.cmax[c] - mc.cmin[c]);
                b.blo[c] = mc.cmin[c] - w, b.bhi[c] = mc.cmax[c] + w;
            }
            for (int t = 0; t < 4; ++t) {
                dilate_cells(b.blo, mc.nc, t, false, b.dlo[t]);
                dilate_cells(b.bhi, mc.nc, t, true, b.dhi[t]);
            }
        });
        const SkipBounds& b = bounds.value;
        job.blo = b.blo.data();
        job.bhi = b.bhi.data();
        for (int t = 0; t < 4; ++t) job.dlo[t] = b.dlo[t].data(), job.dhi[t] = b.dhi[t].data();
        return;
    }
    const auto& lut = job.lut_raw;
    std::vector<int> prefix(static_cast<std::size_t>(lut.n) + 1, 0);
    for (int i = 0; i < lut.n; ++i) prefix[i + 1] = prefix[i] + (lut.rgba[4 * i + 3] > 0.0f);
    occ.resize(mc.cmin.size());
    for (std::size_t c = 0; c < mc.cmin.size(); ++c) {
        // Entries floor(x(min)) .. ceil(x(max)) hold every value the lerp can reach
        auto pos = [&](float hu) {
            return std::clamp((hu - lut.hu_min) * lut.inv_step, 0.0f,
                              static_cast<float>(lut.n - 1));
        };
        const float w = reach * (mc.cmax[c] - mc.cmin[c]);
        const int i0 = static_cast<int>(std::floor(pos(mc.cmin[c] - w)));
        const int i1 = static_cast<int>(std::ceil(pos(mc.cmax[c] + w)));
        occ[c] = prefix[i1 + 1] - prefix[i0] > 0;
    }
    job.occ = &occ;
}

}  // namespace planecast::render
