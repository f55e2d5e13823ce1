// SPDX-License-Identifier: Apache-2.0 — libs/render/src/render.cpp: the Renderer (NaN/Inf
// containment), render() as a short sequence of steps (validate, job, tables, prepared resources,
// tiles, the dispatch table's row) and trace().
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "dispatch.hpp"
#include "state.hpp"

#include <planecast/core/check.hpp>
#include <planecast/core/error.hpp>
#include <planecast/core/parallel.hpp>
#include <planecast/render/render.hpp>

namespace planecast::render {

// ---- prepared volume ----------------------------------------------------------------------

Renderer::Renderer(const core::Volume& volume) : m_state(std::make_unique<State>()) {
    State& st = *m_state;
    core::validate(volume.geometry(), "volume");
    st.volume = &volume;
    // NaN/Inf never reach the ray loop: replaced by the lowest/highest finite value
    if (volume.type() == core::VoxelType::Float32) {
        const auto v = volume.float32();
        float lo = std::numeric_limits<float>::infinity(), hi = -lo;
        std::int64_t bad = 0;
        for (float x : v) {
            if (std::isfinite(x))
                lo = std::min(lo, x), hi = std::max(hi, x);
            else
                ++bad;
        }
        if (bad > 0) {
            if (!(lo <= hi)) lo = hi = 0.0f;  // nothing finite at all
            st.sanitized = volume;
            for (float& x : st.sanitized.float32())
                if (!std::isfinite(x)) x = (x == std::numeric_limits<float>::infinity()) ? hi : lo;
            st.volume = &st.sanitized;
            st.replaced = bad;
        }
    }
    st.grid = make_grid(volume.geometry());
    st.p2i = volume.geometry().patient_to_index();
    // grad_lps = (index_to_patient linear)^-T · grad_index = p2i.linear^T · grad_index
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) st.grad_m[3 * r + c] = static_cast<float>(st.p2i.linear(c, r));
}

Renderer::~Renderer() = default;

std::int64_t Renderer::nonfinite_replaced() const noexcept { return m_state->replaced; }

std::size_t Renderer::extra_bytes() const noexcept {
    const State& st = *m_state;
    return st.sanitized.bytes() +
           (st.cells.value.cmin.size() + 5 * st.bounds.value.blo.size()) * 8 + st.occ.size() +
           st.rgba.value.size() * 4 + st.preint.value.bytes();
}

namespace {

void validate_tf(const window::TransferFunction& tf) {
    if (!(tf.unit_distance_mm > 0.0))
        throw Error(Errc::Usage, "transfer function unit distance must be positive");
    if (tf.opacity.empty() || tf.color.empty())
        throw Error(Errc::Usage, "transfer function \"" + tf.name +
                                     "\" needs at least one scalar opacity and one colour node");
}

/// The image's job without its prepared resources: grid, rays, shading, effect set.
detail::Job make_job(const Renderer::State& st, const RayGenerator& rays,
                     const window::TransferFunction& tf, const RenderSettings& s) {
    detail::Job job;
    job.grid = st.grid;
    job.grid.simd = st.grid.simd && s.simd;
    job.grid.plane_stride = s.plane_stride;
    job.p2i = st.p2i;
    job.rays = &rays;
    job.s = &s;
    job.type = st.volume->type();
    job.voxels = st.voxels();
    job.step = static_cast<float>(s.step_mm);
    job.unit_inv = static_cast<float>(1.0 / tf.unit_distance_mm);
    std::copy(std::begin(st.grad_m), std::end(st.grad_m), job.grad_m);
    job.ka = static_cast<float>(tf.shading.ambient);
    job.kd = static_cast<float>(tf.shading.diffuse);
    job.ks = static_cast<float>(tf.shading.specular);
    job.power = static_cast<float>(tf.shading.power);
    // Effect set of this image; a constant gradient opacity needs no gradient at all
    const bool composite = s.mode == Mode::Composite;
    const bool gop = composite && s.effects.gradient_opacity && !tf.gradient_opacity_is_constant();
    job.flags = composite
                    ? ((s.effects.shading ? detail::kFlagShade : 0) | (gop ? detail::kFlagGop : 0) |
                       (s.effects.early_termination ? detail::kFlagEt : 0))
                    : 0;
    job.et = static_cast<float>(s.effects.early_termination.value_or(1.0));
    return job;
}

/// Tiles of the image and their sample and hit counts.
struct Tiles {
    std::vector<std::int64_t> samples, hits;
    Tiles(detail::Job& job, RenderResult& res, const RenderSettings& s) {
        res.width = s.width;
        res.height = s.height;
        res.rgba.assign(4 * static_cast<std::size_t>(s.width) * s.height, 0.0f);
        job.out = res.rgba.data();
        job.width = s.width;
        job.height = s.height;
        job.tile = 16;
        job.tiles_x = (s.width + job.tile - 1) / job.tile;
        job.tiles_y = (s.height + job.tile - 1) / job.tile;
        samples.assign(static_cast<std::size_t>(job.tiles_x) * job.tiles_y, 0);
        hits.assign(samples.size(), 0);
        job.tile_samples = &samples;
        job.tile_hits = &hits;
    }
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

RenderResult Renderer::render(const Camera& camera, const window::TransferFunction& tf,
                              const RenderSettings& s) {
    validate(s);
    validate_tf(tf);
    State& st = *m_state;
    const RayGenerator rays(camera, s.width, s.height);
    detail::Job job = make_job(st, rays, tf, s);
    RenderResult res;
    res.simd = job.grid.simd;
    job.packets = &res.packets;
    const bool composite = s.mode == Mode::Composite;
    build_luts(tf, s.step_mm,
               s.step_mode != StepMode::Millimetres || (job.flags & detail::kFlagGop) != 0, job,
               res.warnings);
    // The prepared resources this image needs
    const auto t_prep = std::chrono::steady_clock::now();
    if (composite && s.classification == Classification::Pre)
        st.prepare_preclassified(job, s.threads);
    if (composite && s.classification == Classification::Preintegrated)
        res.preint_build_seconds = st.prepare_preintegration(job, tf);
    st.prepare_skipping(job, s);
    res.prepare_seconds = seconds_since(t_prep);
    // Rays → intervals → sampler → integrator → pixels, through the row of the dispatch table
    Tiles tiles(job, res, s);
    const auto t0 = std::chrono::steady_clock::now();
    const detail::RowFns& row = detail::row_of(s);
    (job.preint ? row.preint : row.render)(job);
    res.seconds = seconds_since(t0);
    res.preint_table_bytes = job.preint ? job.preint->bytes() : 0;
    for (std::size_t i = 0; i < tiles.samples.size(); ++i)
        res.samples += tiles.samples[i], res.rays_hit += tiles.hits[i];
    res.threads = s.threads > 0 ? s.threads : core::default_thread_count();
    return res;
}

// ---- trace (tests and tools) --------------------------------------------------------------

std::vector<TracedSample> Renderer::trace(const core::Ray& ray, const RenderSettings& s) const {
    RenderSettings v = s;
    v.width = v.height = 1;
    if (v.step_mode == StepMode::Knots)
        v.mode = Mode::Mip;  // the mode does not matter to the samples
    validate(v);
    const State& st = *m_state;
    std::vector<TracedSample> out;
    const core::Ray r{ray.origin, core::normalized(ray.direction)};
    detail::Grid grid = st.grid;
    grid.simd = st.grid.simd && s.simd;
    grid.plane_stride = s.plane_stride;
    const detail::RaySetup rs = detail::setup_ray(grid, st.p2i, r, s.effects);
    if (!rs.hit) return out;
    const float off = s.effects.jitter_seed ? detail::jitter01(*s.effects.jitter_seed, 0, 0) *
                                                  static_cast<float>(s.step_mm)
                                            : 0.0f;
    const detail::RayFrame fr = detail::make_frame(grid, rs, off);
    const detail::TraceArgs args{
        grid,          rs, fr, st.voxels(), st.volume->type(), static_cast<float>(s.step_mm),
        s.plane_family};
    detail::row_of(s).trace(args, out);
    return out;
}

}  // namespace planecast::render
