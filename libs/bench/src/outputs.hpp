// SPDX-License-Identifier: Apache-2.0 — libs/bench/src/outputs.hpp: results.csv, results.json,
// gnuplot plots and heat maps of a finished (or partial) sweep.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "cache.hpp"

#include <planecast/bench/sweep.hpp>

namespace planecast::bench::detail {

/// A difference map to draw: per-pixel max |RGB error| against the reference.
struct HeatMap {
    std::string label;           ///< curve label and step, e.g. "plane/most/post @ 0.3 mm"
    std::string file_stem;       ///< "heat-plane-most-post-0.3"
    std::filesystem::path data;  ///< cached single-channel float image
};

std::string results_csv(const SweepResult& r);
/// A Markdown summary: reference, points, equal-error table (docs/results.md is built from it).
std::string results_md(const SweepResult& r);
std::string results_json(const SweepConfig& c, const SweepResult& r);

/// Whether `gnuplot` is on PATH.
bool gnuplot_available();

/// Writes plots/*.gp, *.dat and (with gnuplot) *.png and *.svg; returns files relative to out.
std::vector<std::filesystem::path> write_plots(const SweepConfig& c, const SweepResult& r,
                                               const std::vector<HeatMap>& heat_maps);

}  // namespace planecast::bench::detail
