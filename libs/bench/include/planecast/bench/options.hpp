// SPDX-License-Identifier: Apache-2.0 — planecast/bench/options.hpp: a SweepConfig from the
// textual lists planecast-bench's flags (and the Python module's bench()) give, every item
// checked with a one-line error naming the flag and the value (docs/bench.md).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <planecast/bench/sweep.hpp>
#include <planecast/phantom/phantom.hpp>
#include <planecast/render/render.hpp>

namespace planecast::bench {

/// planecast-bench's lists as its flags spell them: comma lists (empty items are skipped).
struct SweepLists {
    std::string samplers = "trilinear,plane";    ///< --samplers
    std::string families = "most";               ///< --plane-families
    std::string strides = "1";                   ///< --plane-strides
    std::string steps = "1,0.5,0.3,0.15,0.075";  ///< --steps (mm, or "knots")
    std::string classifications = "post";        ///< --classification
    std::string threads = "1,0";                 ///< --threads (0, N or all = all cores)
    std::string truth;                           ///< --truth (empty: none)
};

/// Sets c's variants, families, plane strides, steps (and step_knots), classifications, threads
/// and truth from `lists`; throws Error{Usage} naming the flag and the item.
void set_lists(SweepConfig& c, const SweepLists& lists);

/// "a,b,,c" → {"a", "b", "c"}.
std::vector<std::string> split_list(const std::string& text);

/// Each throws Error{Usage} "--FLAG: unknown value "ITEM" (the allowed values)".
std::vector<Variant> parse_samplers(const std::vector<std::string>& items);
std::vector<render::PlaneFamily> parse_plane_families(const std::vector<std::string>& items);
std::vector<render::Classification> parse_classifications(const std::vector<std::string>& items);

/// Strides in [1, render::kMaxPlaneStride]; Error{Usage} naming --plane-strides otherwise.
std::vector<int> parse_plane_strides(const std::vector<std::string>& items);
/// Positive finite mm; "knots" sets `knots` (the plane samplers' knot-exact mode) instead.
std::vector<double> parse_steps(const std::vector<std::string>& items, bool& knots);
/// Counts in [0, 1024], "N" or "all" meaning 0 (all cores).
std::vector<int> parse_threads(const std::vector<std::string>& items);
/// "" → nullopt; "head", "heart" → the phantom; anything else Error{Usage} naming --truth.
std::optional<phantom::Anatomy> parse_truth(const std::string& name);

/// The numeric lists as the Python module gives them: Error{Usage} naming --steps for a step
/// that is not a positive finite number, --threads for a count outside [0, 1024].
std::vector<double> check_steps(const std::vector<double>& mm);
std::vector<int> check_threads(const std::vector<int>& threads);

/// planecast-bench's summary on stdout (without --json): the points, the reference, the
/// equal-error speed-up and where the results are (`out`, as given).
std::string summary_text(const SweepResult& r, const std::string& out);

}  // namespace planecast::bench
