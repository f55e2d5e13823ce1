// SPDX-License-Identifier: Apache-2.0 — libs/bench/src/sweep.cpp: the benchmark sweep: reference
// renders, the timed points (each cached atomically), equal-error tables and the outputs.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "cache.hpp"
#include "outputs.hpp"
#include <unistd.h>

#include <planecast/bench/sweep.hpp>
#include <planecast/core/error.hpp>
#include <planecast/core/parallel.hpp>
#include <planecast/core/progress.hpp>
#include <planecast/core/statistics.hpp>
#include <planecast/imageio/image.hpp>
#include <planecast/imageio/render_image.hpp>
#include <planecast/scene/scene.hpp>
#include <planecast/volume/source.hpp>

#ifndef PLANECAST_BENCH_BUILD_ID
#define PLANECAST_BENCH_BUILD_ID "unknown"
#endif

namespace planecast::bench {

namespace fs = std::filesystem;
using detail::FloatImage;

std::optional<Variant> parse_variant(std::string_view name) noexcept {
    if (name == "trilinear") return Variant::Trilinear;
    if (name == "plane") return Variant::Plane;
    if (name == "plane-paper") return Variant::PlanePaper;
    if (name == "plane-crossings") return Variant::PlaneCrossings;
    return std::nullopt;
}

const char* to_string(Variant v) noexcept {
    switch (v) {
        case Variant::Trilinear:
            return "trilinear";
        case Variant::Plane:
            return "plane";
        case Variant::PlanePaper:
            return "plane-paper";
        case Variant::PlaneCrossings:
            return "plane-crossings";
    }
    return "?";
}

std::string build_id() { return PLANECAST_BENCH_BUILD_ID; }

std::string Point::curve_label() const {
    std::string s = to_string(variant);
    if (is_plane(variant)) {
        s += std::string("/") + render::to_string(family);
        if (plane_stride != 1) s += "/s" + std::to_string(plane_stride);
        if (step_mode == render::StepMode::Knots) s += "/knots";
    }
    return s + "/" + render::to_string(classification);
}

std::string Point::step_label() const {
    if (step_mm) return detail::format_number(*step_mm);
    return render::to_string(step_mode == render::StepMode::Knots ? render::StepMode::Knots
                                                                  : render::StepMode::Crossings);
}

void validate(const SweepConfig& c) {
    auto bad = [](const std::string& m) { throw Error(Errc::Usage, m); };
    if (c.variants.empty()) bad("--samplers: the sampler set is empty");
    if (c.families.empty()) bad("--plane-families: the plane-family set is empty");
    if (c.steps.empty())
        bad(c.step_knots ? "--steps: \"knots\" alone gives the reference no step: list at least "
                           "one step in mm too"
                         : "--steps: the step list is empty");
    if (c.plane_strides.empty()) bad("--plane-strides: the stride list is empty");
    for (const int n : c.plane_strides)
        if (n < 1 || n > render::kMaxPlaneStride)
            bad("--plane-strides: each stride must be in 1 .. " +
                std::to_string(render::kMaxPlaneStride) + ", got " + std::to_string(n));
    for (const double s : c.steps)
        if (!(s > 0.0) || !std::isfinite(s))
            bad("--steps: every step must be a positive number of mm, got " +
                detail::format_number(s));
    if (c.classifications.empty()) bad("--classification: the set is empty");
    if (c.threads.empty()) bad("--threads: the thread list is empty");
    for (const int t : c.threads)
        if (t < 0 || t > 1024) bad("--threads: each count must be in [0, 1024] (0 = all cores)");
    if (c.repeat < 1) bad("--repeat must be >= 1");
    if (c.reference_divisor < 2) bad("--reference-divisor must be >= 2");
    if (c.truth_refine < 0 || c.truth_refine > 4) bad("--truth-refine must be in [0, 4]");
    if (!(c.heatmap_step > 0.0)) bad("--heatmap-step must be > 0");
    const double min_step = *std::min_element(c.steps.begin(), c.steps.end());
    if (min_step < smallest_step(c.reference_divisor))
        bad("--steps: the smallest step " + detail::format_number(min_step) +
            " mm gives a reference step of " +
            detail::format_number(min_step / c.reference_divisor) + " mm (smallest step / " +
            "--reference-divisor " + std::to_string(c.reference_divisor) +
            ") and a check at half that, below the renderer's 0.0001 mm minimum: use steps >= " +
            detail::format_number(smallest_step(c.reference_divisor)) +
            " mm or a smaller --reference-divisor");
    if (c.scene.empty()) bad("--scene is required");
    if (c.out.empty()) bad("--out is required");
}

double smallest_step(int reference_divisor) noexcept {
    return 2.0 * 1e-4 * std::max(1, reference_divisor);
}

std::vector<int> unique_threads(const std::vector<int>& threads) {
    std::vector<int> out;
    for (const int t : threads)
        if (std::find(out.begin(), out.end(), t) == out.end()) out.push_back(t);
    return out;
}

namespace {

// The output folder must exist (created) and accept files before any work starts
void prepare_out(const fs::path& out, const fs::path& cache) {
    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec)
        throw Error(Errc::WriteFailed,
                    out.string() + ": cannot create the output folder (" + ec.message() + ")");
    fs::create_directories(cache / "points", ec);
    if (!ec) fs::create_directories(cache / "diff", ec);
    if (ec)
        throw Error(Errc::WriteFailed,
                    cache.string() + ": cannot create the cache folder (" + ec.message() + ")");
    const fs::path probe = out / (".write-probe-" + std::to_string(::getpid()));
    {
        std::ofstream f(probe);
        f << "probe";
        if (!f) throw Error(Errc::WriteFailed, out.string() + ": output folder is not writable");
    }
    fs::remove(probe, ec);
}

FloatImage to_image(const render::RenderResult& r) { return {r.width, r.height, 4, r.rgba}; }

metrics::ImageView view(const FloatImage& im) {
    return {im.data, im.width, im.height, im.channels};
}

// Per-pixel max |RGB difference|: the data of one heat map
FloatImage diff_map(const FloatImage& ref, const FloatImage& test) {
    FloatImage d{ref.width, ref.height, 1, {}};
    d.data.resize(static_cast<std::size_t>(ref.width) * ref.height);
    for (std::size_t i = 0; i < d.data.size(); ++i) {
        float m = 0.0f;
        for (int ch = 0; ch < 3; ++ch)
            m = std::max(m, std::abs(ref.data[4 * i + ch] - test.data[4 * i + ch]));
        d.data[i] = m;
    }
    return d;
}

// Reference-style render (trilinear, post-classified) at `step`, cached under `key`
FloatImage cached_render(render::Renderer& renderer, const render::Camera& camera,
                         const scene::Scene& sc, double step, const fs::path& file,
                         double& seconds) {
    if (auto im = detail::read_float_image(file)) {
        seconds = 0.0;
        return std::move(*im);
    }
    render::RenderSettings s = sc.settings;
    s.sampler = render::SamplerKind::Trilinear;
    s.classification = render::Classification::Post;
    s.step_mm = step;
    s.step_mode = render::StepMode::Millimetres;
    s.plane_stride = 1;
    s.threads = 0;
    const render::RenderResult r = renderer.render(camera, sc.tf, s);
    seconds = r.seconds;
    FloatImage im = to_image(r);
    detail::write_float_image(file, im);
    return im;
}

std::string stem_safe(std::string s) {
    for (char& ch : s)
        if (ch == '/' || ch == ' ') ch = '-';
    return s;
}

// The point list in sweep order: classification, sampler, family, stride, step (coarse first,
// then knots), threads
std::vector<Point> enumerate(const SweepConfig& c) {
    std::vector<double> steps = c.steps;
    std::sort(steps.begin(), steps.end(), std::greater<>());
    steps.erase(std::unique(steps.begin(), steps.end()), steps.end());
    std::vector<Point> pts;
    for (const auto cls : c.classifications)
        for (const auto v : c.variants) {
            const std::vector<render::PlaneFamily> fams =
                is_plane(v) ? c.families
                            : std::vector<render::PlaneFamily>{render::PlaneFamily::Most};
            const std::vector<int> strides = is_plane(v) ? c.plane_strides : std::vector<int>{1};
            for (const auto fam : fams)
                for (const int stride : strides) {
                    // A step setting: a step in mm, crossings or knots
                    using M = render::StepMode;
                    std::vector<std::pair<std::optional<double>, M>> ss;
                    if (v == Variant::PlaneCrossings) {
                        ss.emplace_back(std::nullopt, M::Crossings);
                    } else {
                        for (const double s : steps) ss.emplace_back(s, M::Millimetres);
                        if (is_plane(v) && c.step_knots) ss.emplace_back(std::nullopt, M::Knots);
                    }
                    for (const auto& [s, mode] : ss)
                        for (const int t : c.threads) {
                            Point p;
                            p.variant = v;
                            p.family = fam;
                            p.plane_stride = stride;
                            p.step_mm = s;
                            p.step_mode = mode;
                            p.classification = cls;
                            p.threads = t;
                            pts.push_back(p);
                        }
                }
        }
    // Duplicated list entries collapse to one point
    std::vector<Point> unique;
    for (const Point& p : pts) {
        const bool dup = std::any_of(unique.begin(), unique.end(), [&](const Point& q) {
            return q.curve_label() == p.curve_label() && q.step_label() == p.step_label() &&
                   q.threads == p.threads;
        });
        if (!dup) unique.push_back(p);
    }
    return unique;
}

render::RenderSettings settings_for(const scene::Scene& sc, const Point& p) {
    render::RenderSettings s = sc.settings;
    s.sampler = is_plane(p.variant) ? render::SamplerKind::Plane : render::SamplerKind::Trilinear;
    s.plane_interp = p.variant == Variant::PlanePaper ? render::PlaneInterp::Paper
                                                      : render::PlaneInterp::Bilinear;
    s.plane_family = p.family;
    s.plane_stride = is_plane(p.variant) ? p.plane_stride : 1;
    s.step_mode = p.step_mode;
    if (p.step_mm) s.step_mm = *p.step_mm;
    s.classification = p.classification;
    s.threads = p.threads;
    return s;
}

// One equal-error table: trilinear curves against plane curves over the points `use` keeps,
// with the error `metric` picks (RMSE for the rows, max error for the 8-bit level)
template <class Use, class Err>
std::optional<SpeedupTable> speedup_table(const std::vector<Point>& pts, Use use, Err metric) {
    // One curve per configuration, in sweep order (coarse step first)
    std::map<std::string, Curve> rmse_curves, max_curves;
    std::vector<std::string> order;
    for (const Point& p : pts) {
        if (!use(p)) continue;
        const metrics::ErrorStats* e = metric(p);
        if (!e) continue;
        const std::string l = p.curve_label();
        if (!rmse_curves.count(l)) order.push_back(l);
        rmse_curves[l].label = l;
        rmse_curves[l].points.push_back({p.seconds.median, e->rmse, p.step_label()});
        max_curves[l].label = l;
        max_curves[l].points.push_back({p.seconds.median, e->max_abs, p.step_label()});
    }
    std::vector<Curve> tri, plane, tri_max, plane_max;
    for (const std::string& l : order) {
        const bool is_tri = l.rfind("trilinear", 0) == 0;
        (is_tri ? tri : plane).push_back(rmse_curves[l]);
        (is_tri ? tri_max : plane_max).push_back(max_curves[l]);
    }
    if (tri.empty() || plane.empty()) return std::nullopt;
    SpeedupTable tab;
    tab.rows = equal_error_speedup(tri, plane, common_error_levels(tri, plane, 6));
    tab.eight_bit_trilinear = time_at_error(tri_max, kEightBitMaxError);
    tab.eight_bit_plane = time_at_error(plane_max, kEightBitMaxError);
    return tab;
}

// Per thread count: the best plane over the best trilinear configuration of any classification
// (first), then per classification when the sweep has several; against the reference, and
// against the analytic truth when there is one
std::vector<SpeedupTable> speedup_tables(const SweepConfig& c, const std::vector<Point>& pts,
                                         bool have_truth) {
    std::vector<SpeedupTable> tables;
    std::vector<std::optional<render::Classification>> classes{std::nullopt};
    if (c.classifications.size() > 1)
        for (const auto cls : c.classifications) classes.emplace_back(cls);
    for (const std::string against : {"reference", "truth"}) {
        if (against == "truth" && !have_truth) continue;
        auto metric = [&](const Point& p) -> const metrics::ErrorStats* {
            if (against == "reference") return &p.error;
            return p.truth_error ? &*p.truth_error : nullptr;
        };
        for (const int t : c.threads)
            for (const auto& cls : classes) {
                auto use = [&](const Point& p) {
                    return p.threads == t && (!cls || p.classification == *cls);
                };
                if (auto tab = speedup_table(pts, use, metric)) {
                    tab->classification = cls;
                    tab->against = against;
                    tab->threads = t;
                    tables.push_back(std::move(*tab));
                }
            }
    }
    return tables;
}

void write_png(const fs::path& p, const FloatImage& im) {
    imageio::write_image(
        p, imageio::render_to_image(im.data, im.width, im.height, imageio::PixelType::U8));
}

// Heat maps an earlier run wrote (plots/heat-*.{png,svg,gp,f32}) for steps or curves this run
// does not draw: removed, so no map claims to be current when it is not
void remove_stale_heat_maps(const fs::path& plots, const std::vector<detail::HeatMap>& current) {
    std::error_code ec;
    if (!fs::is_directory(plots, ec)) return;
    std::vector<fs::path> stale;
    for (const auto& e : fs::directory_iterator(plots, ec)) {
        const std::string stem = e.path().stem().string(), ext = e.path().extension().string();
        if (!e.is_regular_file() || stem.rfind("heat-", 0) != 0) continue;
        if (ext != ".png" && ext != ".svg" && ext != ".gp" && ext != ".f32") continue;
        const bool keep =
            std::any_of(current.begin(), current.end(),
                        [&](const detail::HeatMap& h) { return h.file_stem == stem; });
        if (!keep) stale.push_back(e.path());
    }
    for (const auto& p : stale) fs::remove(p, ec);
}

// What every step of a sweep shares: the settings, the scene and its renderer, the cache
struct Run {
    const SweepConfig& c;
    const scene::Scene& sc;
    const render::Camera& camera;
    render::Renderer& renderer;
    fs::path cache;
    std::string base;  ///< cache-key prefix: build, scene text, volume content
};

struct References {
    FloatImage ref, check;
    std::optional<FloatImage> truth;
    std::string truth_tag = "no truth";
};

// Reference (SPEC §7) and its convergence check at half its step (acceptance 3)
void render_references(const Run& run, SweepResult& res, References& out) {
    const SweepConfig& c = run.c;
    const double min_step = *std::min_element(c.steps.begin(), c.steps.end());
    ReferenceInfo& ref = res.reference;
    ref.step_mm = min_step / c.reference_divisor;
    ref.check_step_mm = ref.step_mm / 2.0;
    const std::string ref_key =
        detail::key_of(run.base + "reference " + detail::format_number(ref.step_mm));
    const std::string check_key =
        detail::key_of(run.base + "reference " + detail::format_number(ref.check_step_mm));
    std::fprintf(stderr, "planecast-bench: %s: reference (trilinear, post) at %s mm\n",
                 res.scene_name.c_str(), detail::format_number(ref.step_mm).c_str());
    out.ref = cached_render(run.renderer, run.camera, run.sc, ref.step_mm,
                            run.cache / (ref_key + ".ref"), ref.seconds);
    out.check = cached_render(run.renderer, run.camera, run.sc, ref.check_step_mm,
                              run.cache / (check_key + ".ref"), ref.check_seconds);
    ref.check = metrics::compare(view(out.check), view(out.ref));
}

// The analytic phantom on `g`: float32 when small enough, otherwise int16 (HU rounded, as the
// scan stores it), sampled in slabs of slices so no float copy of a large grid is ever held
core::Volume sample_truth(phantom::Anatomy a, const core::Geometry& g) {
    if (g.voxel_count() <= kMaxFloatTruthVoxels) return phantom::sample(a, g);
    core::Volume tv = core::Volume::make_int16(g);
    const std::span<std::int16_t> dst = tv.int16();
    const std::int64_t slice = g.extent[0] * g.extent[1];
    const std::int64_t slab = std::max<std::int64_t>(1, (std::int64_t{1} << 24) / slice);
    const core::Affine to_lps = g.index_to_patient();
    for (std::int64_t k0 = 0; k0 < g.extent[2]; k0 += slab) {
        core::Geometry sg = g;
        sg.extent[2] = std::min(slab, g.extent[2] - k0);
        sg.origin = to_lps.apply({0.0, 0.0, static_cast<double>(k0)});
        const core::Volume part = phantom::sample(a, sg);
        const std::span<const float> src = part.float32();
        for (std::size_t i = 0; i < src.size(); ++i)
            dst[static_cast<std::size_t>(k0 * slice) + i] =
                static_cast<std::int16_t>(std::clamp(std::lround(src[i]), -32768L, 32767L));
    }
    return tv;
}

// Analytic truth: the phantom sampled on a finer grid over the same domain, rendered alike
void render_truth(const Run& run, const core::Geometry& scan, SweepResult& res, References& out) {
    const SweepConfig& c = run.c;
    if (!c.truth) return;
    ReferenceInfo& ref = res.reference;
    core::Geometry g = scan;
    auto refined = [&](int n) {
        std::int64_t v = 1;
        for (int a = 0; a < 3; ++a) v *= scan.extent[a] > 1 ? (scan.extent[a] - 1) * n + 1 : 1;
        return v;
    };
    int refine = c.truth_refine;
    if (refine == 0) refine = refined(2) <= kMaxTruthVoxels ? 2 : 1;
    for (int a = 0; a < 3; ++a)
        if (g.extent[a] > 1) g.extent[a] = (g.extent[a] - 1) * refine + 1;
    g.spacing = {g.spacing.x / refine, g.spacing.y / refine, g.spacing.z / refine};
    ref.truth = c.truth;
    ref.truth_refine = refine;
    ref.truth_extent = g.extent;
    const bool as_int16 = g.voxel_count() > kMaxFloatTruthVoxels;
    // "v2": grids above kMaxFloatTruthVoxels are int16 now, so older truth images are not reused
    out.truth_tag = std::string("truth v2 ") + phantom::to_string(*c.truth) + " refine " +
                    std::to_string(refine) + (as_int16 ? " int16" : " float");
    const fs::path file =
        run.cache /
        (detail::key_of(run.base + out.truth_tag + " " + detail::format_number(ref.step_mm)) +
         ".ref");
    out.truth = detail::read_float_image(file);
    if (!out.truth) {
        std::fprintf(stderr, "planecast-bench: %s: analytic %s truth on %lldx%lldx%lld (%s)\n",
                     res.scene_name.c_str(), phantom::to_string(*c.truth),
                     static_cast<long long>(g.extent[0]), static_cast<long long>(g.extent[1]),
                     static_cast<long long>(g.extent[2]), as_int16 ? "int16" : "float32");
        const core::Volume tv = sample_truth(*c.truth, g);
        render::Renderer truth_renderer(tv);
        double secs = 0.0;
        out.truth = cached_render(truth_renderer, run.camera, run.sc, ref.step_mm, file, secs);
    }
    ref.vs_truth = metrics::compare(view(*out.truth), view(out.ref));
}

// One point: warm-up, then the timed renders, compared with the references; its difference map
// goes to `heat` when given. False when the renderer refuses the configuration (a usage error:
// e.g. a step mode a compositing mode lacks); `why` says so
bool measure_point(const Run& run, const References& refs, Point& p, const fs::path* heat,
                   std::string& why) {
    const render::RenderSettings s = settings_for(run.sc, p);
    render::RenderResult r;
    try {
        render::validate(s);
        r = run.renderer.render(run.camera, run.sc.tf, s);
    } catch (const Error& e) {
        if (e.code() != Errc::Usage) throw;
        why = e.what();
        return false;
    }
    p.prepare_seconds = r.prepare_seconds;
    std::vector<double> times;
    for (int i = 0; i < run.c.repeat; ++i) {
        r = run.renderer.render(run.camera, run.sc.tf, s);
        times.push_back(r.seconds);
    }
    p.seconds = {core::median(times), *std::min_element(times.begin(), times.end()),
                 *std::max_element(times.begin(), times.end())};
    p.samples = r.samples;
    p.threads_used = r.threads;
    p.samples_per_second = p.seconds.median > 0 ? r.samples / p.seconds.median : 0.0;
    const FloatImage img = to_image(r);
    p.error = metrics::compare(view(refs.ref), view(img));
    p.error_check = metrics::compare(view(refs.check), view(img));
    if (refs.truth) p.truth_error = metrics::compare(view(*refs.truth), view(img));
    if (heat) detail::write_float_image(*heat, diff_map(refs.ref, img));
    return true;
}

// The sweep: each point is timed, compared and cached on its own; returns the heat maps wanted
std::vector<detail::HeatMap> run_points(const Run& run, const References& refs, SweepResult& res) {
    const SweepConfig& c = run.c;
    // "points v2": keys name the stride and the step mode (v1 points are never reused)
    const std::string point_base = run.base + "points v2\nreference " +
                                   detail::format_number(res.reference.step_mm) + "\n" +
                                   refs.truth_tag + "\nrepeat " + std::to_string(c.repeat) + "\n";
    const double heat_step =
        *std::min_element(c.steps.begin(), c.steps.end(), [&](double a, double b) {
            return std::abs(std::log(a / c.heatmap_step)) < std::abs(std::log(b / c.heatmap_step));
        });
    std::vector<Point> todo = enumerate(c);
    std::vector<detail::HeatMap> heat_maps;
    core::Progress progress("planecast-bench " + res.scene_name,
                            static_cast<std::int64_t>(todo.size()));
    for (Point& p : todo) {
        // The key names every axis of the point: sampler, family, stride, step mode, class, threads
        const std::string id = p.curve_label() + " stride " + std::to_string(p.plane_stride) +
                               " step " + p.step_label() + " threads " + std::to_string(p.threads);
        p.key = detail::key_of(point_base + id);
        const fs::path pfile = run.cache / "points" / (p.key + ".json");
        const fs::path dfile = run.cache / "diff" / (p.key + ".bin");
        const bool want_heat =
            p.threads == c.threads.front() && (!p.step_mm || *p.step_mm == heat_step);
        if (want_heat)
            heat_maps.push_back(
                {p.curve_label() + " @ " + (p.step_mm ? p.step_label() + " mm" : p.step_label()),
                 "heat-" + stem_safe(p.curve_label()) + "-" + p.step_label(), dfile});
        // Cached: a complete point file was renamed into place after its diff map. A point
        // cached by a run with another --heatmap-step has no map: computed again for it.
        std::error_code hec;
        const bool heat_missing = want_heat && !fs::exists(dfile, hec);
        if (std::ifstream in(pfile); in && !heat_missing) {
            try {
                Point q = detail::point_from_json(nlohmann::json::parse(in));
                q.cached = true;
                res.points.push_back(q);
                ++res.from_cache;
                progress.advance();
                continue;
            } catch (const std::exception&) {
                // unreadable cache entry: recompute it
            }
        }
        if (c.max_points >= 0 && res.computed >= c.max_points) {
            res.complete = false;
            break;
        }
        std::string why;
        if (!measure_point(run, refs, p, want_heat ? &dfile : nullptr, why)) {
            const std::string note = p.curve_label() + " step " + p.step_label() + " threads " +
                                     std::to_string(p.threads) + ": " + why;
            std::fprintf(stderr, "planecast-bench: note: skipped %s\n", note.c_str());
            if (std::find(res.skipped.begin(), res.skipped.end(), note) == res.skipped.end())
                res.skipped.push_back(note);
            progress.advance();
            continue;
        }
        detail::write_text(pfile, detail::to_json(p).dump(1));
        res.points.push_back(p);
        ++res.computed;
        progress.advance();
    }
    return heat_maps;
}

// Tables and outputs (also for a partial sweep, marked incomplete)
void write_outputs(const SweepConfig& c, SweepResult& res, const References& refs,
                   const std::vector<detail::HeatMap>& heat_maps) {
    res.speedup = speedup_tables(c, res.points, refs.truth.has_value());
    std::vector<detail::HeatMap> ready;
    for (const auto& h : heat_maps)
        if (fs::exists(h.data)) ready.push_back(h);
    remove_stale_heat_maps(c.out / "plots", ready);
    fs::create_directories(c.out / "images");
    write_png(c.out / "images" / "reference.png", refs.ref);
    res.outputs.push_back("images/reference.png");
    if (refs.truth) {
        write_png(c.out / "images" / "truth.png", *refs.truth);
        res.outputs.push_back("images/truth.png");
    }
    if (c.plots) {
        const auto plots = detail::write_plots(c, res, ready);
        res.outputs.insert(res.outputs.end(), plots.begin(), plots.end());
    }
    res.outputs.push_back("results.csv");
    res.outputs.push_back("results.json");
    res.outputs.push_back("results.md");
    detail::write_text(c.out / "results.md", detail::results_md(res));
    detail::write_text(c.out / "results.csv", detail::results_csv(res));
    detail::write_text(c.out / "results.json", detail::results_json(c, res));
}

}  // namespace

SweepResult run_sweep(const SweepConfig& config) {
    validate(config);
    prepare_out(config.out, config.cache.empty() ? config.out / "cache" : config.cache);
    // The scene file and the volume it names: a gridded volume file, or a DICOM folder imported
    // and resampled as planecast-render does (volume::load_volume_source)
    const std::string text = scene::read_scene_file(config.scene);
    const scene::Scene sc =
        scene::parse_scene(text, config.scene.string(), config.scene.parent_path());
    const volume::VolumeSource src = volume::load_volume_source(sc.volume);
    for (const auto& note : src.provenance.notes)
        std::fprintf(stderr, "planecast-bench: note: %s\n", note.c_str());
    return run_sweep(config, src.volume, text);
}

SweepResult run_sweep(const SweepConfig& config, const core::Volume& vol,
                      std::string_view scene_text) {
    validate(config);
    SweepConfig c = config;
    c.threads = unique_threads(c.threads);  // "--threads 0,0": one set of points and tables
    const fs::path cache = c.cache.empty() ? c.out / "cache" : c.cache;
    prepare_out(c.out, cache);
    SweepResult res;
    res.build_id = build_id();
    res.scene_name = c.scene.stem().string();

    // Scene and camera; the cache key starts from the scene text, the volume and the build
    const std::string text(scene_text);
    const scene::Scene sc = scene::parse_scene(text, c.scene.string(), c.scene.parent_path());
    const render::Camera camera = scene::resolve_camera(sc.camera, vol.geometry());
    res.width = sc.settings.width;
    res.height = sc.settings.height;
    res.volume_voxels = vol.geometry().voxel_count();
    const std::string base = "planecast-bench cache v1\nbuild " + res.build_id + "\nscene\n" +
                             text + "\nvolume " + detail::volume_hash(vol) + "\n";
    render::Renderer renderer(vol);

    // Reference and its check, the analytic truth, the points, then tables and outputs
    const Run run{c, sc, camera, renderer, cache, base};
    References refs;
    render_references(run, res, refs);
    render_truth(run, vol.geometry(), res, refs);
    const std::vector<detail::HeatMap> heat_maps = run_points(run, refs, res);
    write_outputs(c, res, refs, heat_maps);
    return res;
}

}  // namespace planecast::bench
