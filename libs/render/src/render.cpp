// SPDX-License-Identifier: Apache-2.0 — libs/render/src/render.cpp: settings, volume preparation
// (NaN/Inf containment, macro cells, pre-classification), the per-image job and trace().
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "render_impl.hpp"

#include <planecast/core/check.hpp>
#include <planecast/core/error.hpp>
#include <planecast/core/parallel.hpp>
#include <planecast/render/render.hpp>

namespace planecast::render {

// ---- names --------------------------------------------------------------------------------

std::optional<SamplerKind> parse_sampler(std::string_view s) noexcept {
    if (s == "trilinear") return SamplerKind::Trilinear;
    if (s == "plane") return SamplerKind::Plane;
    return std::nullopt;
}
std::optional<PlaneInterp> parse_plane_interp(std::string_view s) noexcept {
    if (s == "bilinear") return PlaneInterp::Bilinear;
    if (s == "paper") return PlaneInterp::Paper;
    return std::nullopt;
}
std::optional<PlaneFamily> parse_plane_family(std::string_view s) noexcept {
    if (s == "most") return PlaneFamily::Most;
    if (s == "fewest") return PlaneFamily::Fewest;
    if (s == "x") return PlaneFamily::X;
    if (s == "y") return PlaneFamily::Y;
    if (s == "z") return PlaneFamily::Z;
    return std::nullopt;
}
std::optional<Classification> parse_classification(std::string_view s) noexcept {
    if (s == "post") return Classification::Post;
    if (s == "pre") return Classification::Pre;
    if (s == "preintegrated") return Classification::Preintegrated;
    return std::nullopt;
}
std::optional<Mode> parse_mode(std::string_view s) noexcept {
    if (s == "composite") return Mode::Composite;
    if (s == "mip") return Mode::Mip;
    if (s == "minip") return Mode::Minip;
    if (s == "average") return Mode::Average;
    return std::nullopt;
}
const char* to_string(SamplerKind v) noexcept {
    return v == SamplerKind::Trilinear ? "trilinear" : "plane";
}
const char* to_string(PlaneInterp v) noexcept {
    return v == PlaneInterp::Bilinear ? "bilinear" : "paper";
}
const char* to_string(PlaneFamily v) noexcept {
    constexpr const char* n[] = {"most", "fewest", "x", "y", "z"};
    return n[static_cast<int>(v)];
}
const char* to_string(Classification v) noexcept {
    constexpr const char* n[] = {"post", "pre", "preintegrated"};
    return n[static_cast<int>(v)];
}
const char* to_string(Mode v) noexcept {
    constexpr const char* n[] = {"composite", "mip", "minip", "average"};
    return n[static_cast<int>(v)];
}

void validate(const RenderSettings& s) {
    if (s.width < 1 || s.height < 1) throw Error(Errc::Usage, "image size must be at least 1x1");
    if (s.width > kMaxImageSide || s.height > kMaxImageSide ||
        static_cast<std::int64_t>(s.width) * s.height > kMaxImagePixels)
        throw Error(Errc::LimitExceeded, "image " + std::to_string(s.width) + "x" +
                                             std::to_string(s.height) +
                                             " exceeds the limit (16384 per side, 2^28 pixels)");
    if (s.step_knots && s.step_crossings)
        throw Error(Errc::Usage, "step is either \"knots\" or \"crossings\"");
    if (s.step_knots && s.sampler != SamplerKind::Plane)
        throw Error(Errc::Usage, "step \"knots\" needs the plane sampler");
    // Composite over knots is the exact integral of the piecewise-linear reconstruction: only
    // pre-integrated segments give it (a post-classified point per knot would not)
    if (s.step_knots && s.mode == Mode::Composite &&
        s.classification != Classification::Preintegrated)
        throw Error(Errc::Usage,
                    "step \"knots\" composites pre-integrated segments: it needs classification "
                    "\"preintegrated\" (or mode mip, minip, average)");
    if (s.step_crossings && s.mode == Mode::Composite &&
        s.classification == Classification::Preintegrated)
        throw Error(Errc::Usage,
                    "classification \"preintegrated\" with the plane sampler takes step \"knots\" "
                    "(segments knot to knot) or a step in mm, not \"crossings\"");
    if (!s.step_crossings && !s.step_knots && !(s.step_mm >= 1e-4 && std::isfinite(s.step_mm)))
        throw Error(Errc::Usage,
                    "step must be a finite number >= 0.0001 mm, got " + std::to_string(s.step_mm));
    if (!(s.plane_stride >= 1 && s.plane_stride <= kMaxPlaneStride))
        throw Error(Errc::Usage, "plane_stride must be in 1 .. " + std::to_string(kMaxPlaneStride) +
                                     ", got " + std::to_string(s.plane_stride));
    if (s.step_crossings && s.sampler != SamplerKind::Plane)
        throw Error(Errc::Usage, "step \"crossings\" needs the plane sampler");
    if (s.effects.early_termination &&
        !(*s.effects.early_termination > 0.0 && *s.effects.early_termination <= 1.0))
        throw Error(Errc::Usage, "early_termination threshold must be in (0, 1]");
    if (s.threads < 0) throw Error(Errc::Usage, "threads must be >= 0");
    for (double b : s.background)
        if (!(b >= 0.0 && b <= 1.0)) throw Error(Errc::Usage, "background must be in [0, 1]");
    for (const ClipPlane& p : s.effects.clip_planes)
        if (!(core::norm(p.normal) > 0.0))
            throw Error(Errc::Usage, "clip plane normal must be non-zero");
}

// ---- prepared volume ----------------------------------------------------------------------

struct Renderer::State {
    const core::Volume* volume = nullptr;
    core::Volume sanitized;  // only when the input had NaN/Inf
    std::int64_t replaced = 0;
    detail::Grid grid{};
    core::Affine p2i;
    float grad_m[9]{};
    // Macro cells (min/max HU over each cell's vertices), built on first use
    static constexpr int kCell = 8;
    bool cells_built = false;
    int nc[3]{1, 1, 1};
    std::vector<float> cmin, cmax;
    std::vector<std::uint8_t> occ;
    // MIP/MinIP skipping bounds (Job::blo/bhi), keyed by the reach they were widened for
    std::vector<float> blo, bhi;
    std::vector<float> dlo[4], dhi[4];  // dilated (Job::dlo/dhi)
    float bound_reach = -1.0f;
    // Pre-classified RGBA8, keyed by the LUT it was built from
    std::vector<std::array<std::uint8_t, 4>> rgba;
    std::vector<float> rgba_key;
    // Pre-integration table, keyed by the LUT (and its grid and unit distance) it was built from
    detail::PreintTable preint;
    std::vector<float> preint_key;

    const void* voxels() const noexcept {
        return volume->type() == core::VoxelType::Int16
                   ? static_cast<const void*>(volume->int16().data())
                   : static_cast<const void*>(volume->float32().data());
    }
    float value(std::size_t i) const noexcept {
        return volume->type() == core::VoxelType::Int16 ? volume->int16()[i] : volume->float32()[i];
    }
    void build_cells();
};

namespace {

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

void Renderer::State::build_cells() {
    if (cells_built) return;
    const auto& e = grid.ext;
    for (int a = 0; a < 3; ++a) nc[a] = std::max(1, (e[a] - 1 + kCell - 1) / kCell);
    const std::size_t n = static_cast<std::size_t>(nc[0]) * nc[1] * nc[2];
    cmin.assign(n, 0.0f);
    cmax.assign(n, 0.0f);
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
                cmin[ci] = lo, cmax[ci] = hi;
            }
    });
    cells_built = true;
}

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
    return st.sanitized.bytes() + (st.cmin.size() + 5 * st.blo.size()) * 8 + st.occ.size() +
           st.rgba.size() * 4 + st.preint.bytes();
}

namespace {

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

}  // namespace

RenderResult Renderer::render(const Camera& camera, const window::TransferFunction& tf,
                              const RenderSettings& s) {
    validate(s);
    if (!(tf.unit_distance_mm > 0.0))
        throw Error(Errc::Usage, "transfer function unit distance must be positive");
    if (tf.opacity.empty() || tf.color.empty())
        throw Error(Errc::Usage, "transfer function \"" + tf.name +
                                     "\" needs at least one scalar opacity and one colour node");
    State& st = *m_state;
    const RayGenerator rays(camera, s.width, s.height);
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
    std::vector<std::string> warnings;
    build_luts(tf, s.step_mm, s.step_crossings || s.step_knots || gop, job, warnings);

    const auto t_prep = std::chrono::steady_clock::now();
    // Pre-classification: one RGBA8 copy of opacity-weighted colour per voxel, cached per LUT
    if (composite && s.classification == Classification::Pre) {
        if (st.rgba.size() != st.volume->size() || st.rgba_key != job.lut_raw.rgba) {
            st.rgba.resize(st.volume->size());
            const std::int64_t plane = st.grid.stride[2];
            core::parallel_for(st.grid.ext[2], s.threads, [&](std::int64_t k) {
                for (std::int64_t i = k * plane; i < (k + 1) * plane; ++i) {
                    float e[4];
                    job.lut_raw.at(st.value(static_cast<std::size_t>(i)), e);
                    auto& q = st.rgba[static_cast<std::size_t>(i)];
                    for (int c = 0; c < 3; ++c)
                        q[c] = static_cast<std::uint8_t>(std::lround(255.0f * e[c] * e[3]));
                    q[3] = static_cast<std::uint8_t>(std::lround(255.0f * e[3]));
                }
            });
            st.rgba_key = job.lut_raw.rgba;
        }
        job.rgba = st.rgba.data();
    }
    // Pre-integrated classification: the table, built once per TF (cached while it is the same)
    double preint_s = 0.0;
    if (composite && s.classification == Classification::Preintegrated) {
        std::vector<float> key = job.lut_raw.rgba;
        key.insert(key.end(), {job.lut_raw.hu_min, job.lut_raw.inv_step, job.unit_inv});
        if (st.preint.v.empty() || st.preint_key != key) {
            const auto t_pi = std::chrono::steady_clock::now();
            st.preint =
                detail::build_preint_table(job.lut_raw.rgba, job.lut_raw.n, job.lut_raw.hu_min,
                                           job.lut_raw.inv_step, 1.0 / tf.unit_distance_mm);
            st.preint_key = std::move(key);
            preint_s =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t_pi).count();
        }
        job.preint = &st.preint;
    }
    // Empty-space skipping. Composite: a cell is empty when the TF is transparent over every
    // value its interpolation can reach. MIP/MinIP: a cell whose max ≤ the ray's running max
    // (MinIP: min ≥ running min) is skipped, whatever the TF (exact). Average: every sample.
    const bool extremum = s.mode == Mode::Mip || s.mode == Mode::Minip;
    job.ess = s.effects.empty_space_skipping && (composite || extremum);
    // The paper's 3-vertex formula reaches [2·min − max, 2·max − min] of its cell (fu + fv <= 2);
    // pre-classified RGBA is clamped to valid colours, so its opacity stays within the cell's
    const bool paper = s.sampler == SamplerKind::Plane && s.plane_interp == PlaneInterp::Paper;
    const float reach =
        paper && !(composite && s.classification == Classification::Pre) ? 1.0f : 0.0f;
    if (job.ess) {
        st.build_cells();
        std::copy(std::begin(st.nc), std::end(st.nc), job.nc);
        job.cell = State::kCell;
    }
    if (job.ess && extremum) {
        // Every value a sample in the cell can take lies in [blo, bhi]: its voxels' range,
        // widened by the interpolation's reach, and at least by kBoundMargin of it (a sample
        // a float rounding puts a hair outside the domain extrapolates by that much)
        const float k = std::max(reach, detail::kBoundMargin);
        if (st.bound_reach != k || st.blo.size() != st.cmin.size()) {
            st.blo.resize(st.cmin.size());
            st.bhi.resize(st.cmin.size());
            for (std::size_t c = 0; c < st.cmin.size(); ++c) {
                const float w = k * (st.cmax[c] - st.cmin[c]);
                st.blo[c] = st.cmin[c] - w, st.bhi[c] = st.cmax[c] + w;
            }
            for (int t = 0; t < 4; ++t) {
                dilate_cells(st.blo, st.nc, t, false, st.dlo[t]);
                dilate_cells(st.bhi, st.nc, t, true, st.dhi[t]);
            }
            st.bound_reach = k;
        }
        job.blo = st.blo.data();
        job.bhi = st.bhi.data();
        for (int t = 0; t < 4; ++t) job.dlo[t] = st.dlo[t].data(), job.dhi[t] = st.dhi[t].data();
    }
    if (job.ess && composite) {
        const auto& lut = job.lut_raw;
        std::vector<int> prefix(static_cast<std::size_t>(lut.n) + 1, 0);
        for (int i = 0; i < lut.n; ++i) prefix[i + 1] = prefix[i] + (lut.rgba[4 * i + 3] > 0.0f);
        st.occ.resize(st.cmin.size());
        for (std::size_t c = 0; c < st.cmin.size(); ++c) {
            // Entries floor(x(min)) .. ceil(x(max)) hold every value the lerp can reach
            auto pos = [&](float hu) {
                return std::clamp((hu - lut.hu_min) * lut.inv_step, 0.0f,
                                  static_cast<float>(lut.n - 1));
            };
            const float w = reach * (st.cmax[c] - st.cmin[c]);
            const int i0 = static_cast<int>(std::floor(pos(st.cmin[c] - w)));
            const int i1 = static_cast<int>(std::ceil(pos(st.cmax[c] + w)));
            st.occ[c] = prefix[i1 + 1] - prefix[i0] > 0;
        }
        job.occ = &st.occ;
    }
    const double prep_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_prep).count();

    RenderResult res;
    res.width = s.width;
    res.height = s.height;
    res.rgba.assign(4 * static_cast<std::size_t>(s.width) * s.height, 0.0f);
    job.out = res.rgba.data();
    job.width = s.width;
    job.height = s.height;
    job.tile = 16;
    job.tiles_x = (s.width + job.tile - 1) / job.tile;
    job.tiles_y = (s.height + job.tile - 1) / job.tile;
    std::vector<std::int64_t> ts(static_cast<std::size_t>(job.tiles_x) * job.tiles_y, 0);
    std::vector<std::int64_t> th(ts.size(), 0);
    job.tile_samples = &ts;
    job.tile_hits = &th;

    const auto t0 = std::chrono::steady_clock::now();
    if (job.preint)
        detail::render_preintegrated(job);
    else if (s.sampler == SamplerKind::Trilinear)
        detail::render_trilinear(job);
    else if (s.step_crossings)
        detail::render_crossings(job);
    else if (s.step_knots)
        detail::render_knots(job);
    else
        detail::render_plane(job);
    res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    res.prepare_seconds = prep_s;
    res.preint_table_bytes = job.preint ? job.preint->bytes() : 0;
    res.preint_build_seconds = preint_s;
    res.warnings = std::move(warnings);
    for (std::size_t i = 0; i < ts.size(); ++i) res.samples += ts[i], res.rays_hit += th[i];
    res.threads = s.threads > 0 ? s.threads : core::default_thread_count();
    return res;
}

// ---- trace (tests and tools) --------------------------------------------------------------

namespace {

struct Recorder {
    const detail::RayFrame& fr;
    double t_in;
    std::vector<TracedSample>& out;
    bool operator()(float tau, float dt, float v) {
        out.push_back(
            {t_in + tau,
             {fr.p0[0] + tau * fr.d[0], fr.p0[1] + tau * fr.d[1], fr.p0[2] + tau * fr.d[2]},
             v,
             dt});
        return true;
    }
};

template <class Cursor, class F>
void trace_with(const detail::Grid& g, const F& f, const detail::RaySetup& rs,
                const detail::RayFrame& fr, const RenderSettings& s,
                std::vector<TracedSample>& out) {
    Cursor cur(f, g, rs, fr, static_cast<float>(s.step_mm), s.plane_family);
    Recorder rec{fr, rs.t_in, out};
    cur.run(0.0f, fr.tau_end, rec);
}

template <class F>
void trace_field(const detail::Grid& g, const F& f, const detail::RaySetup& rs,
                 const detail::RayFrame& fr, const RenderSettings& s,
                 std::vector<TracedSample>& out) {
    using namespace detail;
    const bool paper = s.plane_interp == PlaneInterp::Paper;
    if (s.sampler == SamplerKind::Trilinear)
        trace_with<TrilinearCursor<F>>(g, f, rs, fr, s, out);
    else if (s.step_knots && paper)
        trace_with<KnotCursor<F, true>>(g, f, rs, fr, s, out);
    else if (s.step_knots)
        trace_with<KnotCursor<F, false>>(g, f, rs, fr, s, out);
    else if (s.step_crossings && paper)
        trace_with<CrossingCursor<F, true>>(g, f, rs, fr, s, out);
    else if (s.step_crossings)
        trace_with<CrossingCursor<F, false>>(g, f, rs, fr, s, out);
    else if (paper)
        trace_with<PlaneCursor<F, true>>(g, f, rs, fr, s, out);
    else
        trace_with<PlaneCursor<F, false>>(g, f, rs, fr, s, out);
}

}  // namespace

std::vector<TracedSample> Renderer::trace(const core::Ray& ray, const RenderSettings& s) const {
    RenderSettings v = s;
    v.width = v.height = 1;
    if (v.step_knots) v.mode = Mode::Mip;  // the mode does not matter to the samples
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
    if (st.volume->type() == core::VoxelType::Int16)
        trace_field(grid, detail::ScalarField<std::int16_t>{st.volume->int16().data()}, rs, fr, s,
                    out);
    else
        trace_field(grid, detail::ScalarField<float>{st.volume->float32().data()}, rs, fr, s, out);
    return out;
}

}  // namespace planecast::render
