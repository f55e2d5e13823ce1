// SPDX-License-Identifier: Apache-2.0 — planecast/scene/render_stats.hpp: the statistics of a
// timed render as the one-line JSON planecast-render --json prints (docs/render.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <planecast/render/render.hpp>

namespace planecast::scene {

/// `repeat` timed renders of one view, after one warm-up render when repeat > 1 (the median
/// of `seconds_all` is what planecast-render reports).
struct TimedRender {
    render::RenderResult last;          ///< the last timed render
    std::vector<double> seconds_all;    ///< each timed render's RenderResult::seconds
    double preint_build_seconds = 0.0;  ///< the pre-integration table (built by the first render)
};
TimedRender timed_render(render::Renderer& renderer, const render::Camera& camera,
                         const window::TransferFunction& tf, const render::RenderSettings& settings,
                         int repeat);

/// What the renders cost: `seconds_all` the timed renders (the median is "seconds"),
/// `res` the last of them. Every string (the output path too) is escaped by the JSON library,
/// invalid UTF-8 replaced by U+FFFD: the line is always valid JSON.
struct RenderStats {
    std::string out;
    std::vector<double> seconds_all;
    std::size_t volume_bytes = 0, extra_bytes = 0;
    std::int64_t nonfinite_replaced = 0;
    double preint_build_seconds = 0.0;  ///< building the pre-integration table (first render)
};
std::string render_stats_json(const RenderStats& stats, const render::RenderSettings& settings,
                              const render::RenderResult& res);

/// The text metadata of a rendered image file, as planecast-render and the Python module write
/// it: planecast:sampler, and planecast:step, what was rendered: "crossings", "knots" or the
/// step in mm.
std::vector<std::pair<std::string, std::string>> render_image_metadata(
    const render::RenderSettings& settings);

}  // namespace planecast::scene
