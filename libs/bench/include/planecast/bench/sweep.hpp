// SPDX-License-Identifier: Apache-2.0 — planecast/bench/sweep.hpp: the benchmark sweep of
// planecast-bench (docs/bench.md): samplers × plane families × plane strides × steps (incl. the
// plane sampler's knot-exact mode) × classification × threads, timed and compared against the
// SPEC §7 reference and the analytic truth, cached per point so a sweep resumes.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <planecast/bench/speedup.hpp>
#include <planecast/core/volume.hpp>
#include <planecast/metrics/metrics.hpp>
#include <planecast/phantom/phantom.hpp>
#include <planecast/render/render.hpp>

namespace planecast::bench {

/// A sampler configuration of the sweep (docs/bench.md).
enum class Variant {
    Trilinear,       ///< "trilinear"
    Plane,           ///< "plane": plane sampler, bilinear in-plane interpolation
    PlanePaper,      ///< "plane-paper": plane sampler, eq. 10's 3-vertex formula
    PlaneCrossings,  ///< "plane-crossings": one bilinear sample per plane crossing (no step)
};
std::optional<Variant> parse_variant(std::string_view name) noexcept;
const char* to_string(Variant v) noexcept;
inline bool is_plane(Variant v) noexcept { return v != Variant::Trilinear; }

/// 8-bit output cannot show an error whose max is below half a code value.
inline constexpr double kEightBitMaxError = 0.5 / 255.0;

/// Exit code of planecast-bench when --max-points stopped the sweep early (resumable).
inline constexpr int kExitIncomplete = 75;

struct SweepConfig {
    std::filesystem::path scene;  ///< render scene JSON (docs/scene.md); in memory: its name
    std::filesystem::path out;    ///< output folder
    std::filesystem::path cache;  ///< cache folder; empty = out/cache (may be shared by runs)
    std::vector<Variant> variants{Variant::Trilinear, Variant::Plane};
    std::vector<render::PlaneFamily> families{render::PlaneFamily::Most};
    std::vector<double> steps{1.0, 0.5, 0.3, 0.15, 0.075};  ///< mm, each > 0; at least one
    /// "knots" in --steps: the plane samplers' knot-exact mode, one point per family and stride
    bool step_knots = false;
    std::vector<int> plane_strides{1};  ///< plane samplers: knots on every N-th plane (N >= 1)
    std::vector<render::Classification> classifications{render::Classification::Post};
    std::vector<int> threads{1, 0};         ///< 0 = all cores
    int repeat = 5;                         ///< timed renders after one warm-up
    int reference_divisor = 16;             ///< reference step = smallest step / divisor (SPEC §7)
    std::optional<phantom::Anatomy> truth;  ///< analytic phantom the volume was made from
    /// Truth grid spacing / N; 0 = 2 when the refined grid has at most kMaxTruthVoxels voxels,
    /// else 1 (then the truth shares the scan grid: results say so)
    int truth_refine = 0;
    double heatmap_step = 0.3;     ///< difference maps at the listed step nearest this
    std::int64_t max_points = -1;  ///< stop after computing N points (>= 0); testing
    bool plots = true;             ///< run gnuplot when it is installed
};

/// Largest truth grid refine 0 picks 2 for (2^30 voxels: 2 GiB as int16, see docs/bench.md).
inline constexpr std::int64_t kMaxTruthVoxels = std::int64_t{1} << 30;
/// Truth grids above this many voxels are stored as int16 (HU rounded), below as float32.
inline constexpr std::int64_t kMaxFloatTruthVoxels = std::int64_t{1} << 27;

/// Throws Error{Usage} naming the flag: empty lists, steps <= 0 or not finite, repeat < 1, a
/// smallest step whose reference (and its check at half the reference step) would fall below the
/// renderer's 0.0001 mm minimum, ...
void validate(const SweepConfig& c);

/// The smallest step a sweep accepts with `reference_divisor`: its check render at
/// step / divisor / 2 must still be >= 0.0001 mm, the renderer's minimum.
double smallest_step(int reference_divisor) noexcept;

/// Thread counts in first-seen order with repeats removed ("0,0" and "N,0" are one entry).
std::vector<int> unique_threads(const std::vector<int>& threads);

struct Timing {
    double median = 0.0, min = 0.0, max = 0.0;  ///< seconds of ray casting (RenderResult)
};

/// One measured configuration.
struct Point {
    Variant variant = Variant::Trilinear;
    render::PlaneFamily family = render::PlaneFamily::Most;  ///< plane variants only
    /// The step mode (plane-crossings: Crossings; plane variants: Knots for knot-exact)
    render::StepMode step_mode = render::StepMode::Millimetres;
    std::optional<double> step_mm;  ///< StepMode::Millimetres only
    int plane_stride = 1;           ///< plane variants: knots on every N-th plane
    render::Classification classification = render::Classification::Post;
    int threads = 0;       ///< as requested (0 = all)
    int threads_used = 1;  ///< as reported by the renderer
    Timing seconds;
    double prepare_seconds = 0.0;  ///< per-call setup of the warm-up (macro cells, pre-class)
    std::int64_t samples = 0;
    double samples_per_second = 0.0;
    metrics::ErrorStats error;        ///< against the reference (step / divisor)
    metrics::ErrorStats error_check;  ///< against the check reference (step / 2·divisor)
    std::optional<metrics::ErrorStats> truth_error;  ///< against the analytic-truth render
    bool cached = false;  ///< loaded from the cache, not computed in this run
    std::string key;      ///< cache key (hex)

    /// "trilinear/post", "plane/most/post", "plane/most/s2/post" (stride 2),
    /// "plane/most/knots/pre" (knot-exact), "plane-crossings/fewest/s4/pre", ...
    std::string curve_label() const;
    std::string step_label() const;  ///< "0.3", "crossings" or "knots"
};

/// The reference renders and their convergence check (acceptance 3).
struct ReferenceInfo {
    double step_mm = 0.0;
    double check_step_mm = 0.0;
    double seconds = 0.0, check_seconds = 0.0;
    metrics::ErrorStats check;         ///< reference against the check reference
    bool double_accumulation = false;  ///< the renderer accumulates in float (docs/bench.md)
    /// Analytic truth: the phantom sampled on a grid `truth_refine` times finer, rendered
    /// like the reference; `vs_truth` is the reference against it (voxelisation error alone).
    std::optional<phantom::Anatomy> truth;
    int truth_refine = 0;
    std::array<std::int64_t, 3> truth_extent{0, 0, 0};
    std::optional<metrics::ErrorStats> vs_truth;
};

/// Equal-error speed-up and the 8-bit level for one thread count: the fastest plane
/// configuration over the fastest trilinear one, over one classification or all of them.
struct SpeedupTable {
    /// nullopt: every classification (the best configuration of each sampler, any
    /// classification, stride and step, both against the same reference)
    std::optional<render::Classification> classification;
    /// "reference" (SPEC §7) or "truth" (the analytic truth render): what the errors are against
    std::string against = "reference";
    int threads = 0;
    std::vector<SpeedupRow> rows;                                     ///< on RMSE
    std::optional<TimeAtError> eight_bit_trilinear, eight_bit_plane;  ///< max error < 0.5/255
};

struct SweepResult {
    std::string scene_name;  ///< the scene file's stem
    std::string build_id;
    std::int64_t width = 0, height = 0, volume_voxels = 0;
    ReferenceInfo reference;
    std::vector<Point> points;
    std::vector<SpeedupTable> speedup;
    /// Configurations the renderer refused (e.g. knots with a mode it lacks): "label step: why"
    std::vector<std::string> skipped;
    bool complete = true;  ///< false when --max-points stopped the sweep
    std::int64_t computed = 0, from_cache = 0;
    std::vector<std::filesystem::path> outputs;  ///< files written, relative to out
};

/// Runs (or resumes) the sweep and writes results.csv, results.json, plots and heat maps under
/// c.out. Progress on stderr (core::Progress). Throws Error (WriteFailed for an unwritable out).
SweepResult run_sweep(const SweepConfig& c);

/// The same sweep of a scene and a volume held in memory (no file is read): `scene_text` is the
/// scene JSON (parsed like a file's; its "volume" key is not read, and the text keys the cache),
/// `volume` the gridded volume it renders. `c.scene` only names the scene (its stem titles the
/// results, as a file's would). A rerun on the scene's file and that volume hits the same cache.
SweepResult run_sweep(const SweepConfig& c, const core::Volume& volume,
                      std::string_view scene_text);

/// The build identity cached points are keyed by (version, compiler, build type, git describe).
std::string build_id();

}  // namespace planecast::bench
