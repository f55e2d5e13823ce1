// SPDX-License-Identifier: Apache-2.0 — libs/scene/src/render_stats.cpp: planecast-render's
// --json line, built with nlohmann_json (the keys in the documented order).
#include <algorithm>

#include <nlohmann/json.hpp>

#include <planecast/core/statistics.hpp>
#include <planecast/scene/render_stats.hpp>

namespace planecast::scene {

std::string render_stats_json(const RenderStats& st, const render::RenderSettings& s,
                              const render::RenderResult& res) {
    using json = nlohmann::ordered_json;
    const double median = core::median(st.seconds_all);
    json j{{"out", st.out},
           {"sampler", render::to_string(s.sampler)},
           {"plane_interp", render::to_string(s.plane_interp)},
           {"plane_family", render::to_string(s.plane_family)},
           {"plane_stride", s.plane_stride}};
    j["step"] = s.step_mode == render::StepMode::Millimetres ? json(s.step_mm)
                                                             : json(render::to_string(s.step_mode));
    j.update(json{
        {"classification", render::to_string(s.classification)},
        {"mode", render::to_string(s.mode)},
        {"width", s.width},
        {"height", s.height},
        {"threads", res.threads},
        {"seconds", median},
        {"seconds_all", st.seconds_all},
        {"prepare_seconds", res.prepare_seconds},
        {"samples", res.samples},
        {"rays_hit", res.rays_hit},
        {"samples_per_second", static_cast<double>(res.samples) / median},
        {"samples_per_second_per_thread", static_cast<double>(res.samples) / median / res.threads},
        {"volume_bytes", st.volume_bytes},
        {"extra_bytes", st.extra_bytes},
        {"nonfinite_replaced", st.nonfinite_replaced}});
    return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

TimedRender timed_render(render::Renderer& renderer, const render::Camera& camera,
                         const window::TransferFunction& tf, const render::RenderSettings& settings,
                         int repeat) {
    TimedRender t;
    if (repeat > 1)
        t.preint_build_seconds = renderer.render(camera, tf, settings).preint_build_seconds;
    for (int i = 0; i < repeat; ++i) {
        t.last = renderer.render(camera, tf, settings);
        t.seconds_all.push_back(t.last.seconds);
        t.preint_build_seconds = std::max(t.preint_build_seconds, t.last.preint_build_seconds);
    }
    return t;
}

std::vector<std::pair<std::string, std::string>> render_image_metadata(
    const render::RenderSettings& s) {
    return {{"planecast:sampler", render::to_string(s.sampler)},
            {"planecast:step", render::step_label(s)}};
}

}  // namespace planecast::scene
