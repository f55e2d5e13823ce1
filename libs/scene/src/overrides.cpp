// SPDX-License-Identifier: Apache-2.0 — libs/scene/src/overrides.cpp: planecast-render's flag
// overrides (moved from apps/render so that the Python module applies the very same rules).
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <planecast/core/error.hpp>
#include <planecast/scene/overrides.hpp>

namespace planecast::scene {

void apply_overrides(render::RenderSettings& s, const RenderOverrides& o) {
    auto bad = [](const std::string& m) { throw Error(Errc::Usage, m); };
    if (!o.sampler.empty()) {
        const auto v = render::parse_sampler(o.sampler);
        if (!v) bad("--sampler: unknown value \"" + o.sampler + "\" (trilinear, plane, tricubic)");
        s.sampler = *v;
    }
    if (!o.plane_interp.empty()) {
        const auto v = render::parse_plane_interp(o.plane_interp);
        if (!v) bad("--plane-interp: unknown value \"" + o.plane_interp + "\" (bilinear, paper)");
        s.plane_interp = *v;
    }
    if (!o.plane_family.empty()) {
        const auto v = render::parse_plane_family(o.plane_family);
        if (!v)
            bad("--plane-family: unknown value \"" + o.plane_family + "\" (most, fewest, x, y, z)");
        s.plane_family = *v;
    }
    if (!o.classification.empty()) {
        const auto v = render::parse_classification(o.classification);
        if (!v)
            bad("--classification: unknown value \"" + o.classification +
                "\" (post, pre, preintegrated)");
        s.classification = *v;
    }
    if (!o.mode.empty()) {
        const auto v = render::parse_mode(o.mode);
        if (!v) bad("--mode: unknown value \"" + o.mode + "\"");
        s.mode = *v;
    }
    if (!o.step.empty()) {
        const auto mode = render::parse_step_mode(o.step);
        if (mode && *mode != render::StepMode::Millimetres) {
            s.step_mode = *mode;
        } else {
            char* end = nullptr;
            const double v = std::strtod(o.step.c_str(), &end);
            if (end == o.step.c_str() || *end != '\0' || !(v > 0.0) || !std::isfinite(v))
                bad("--step: must be a positive number of mm, \"crossings\" or \"knots\", got \"" +
                    o.step + "\"");
            s.step_mm = v;
            s.step_mode = render::StepMode::Millimetres;
        }
    }
    if (o.plane_stride_given) {
        if (o.plane_stride < 1 || o.plane_stride > render::kMaxPlaneStride)
            bad("--plane-stride: must be in 1 .. " + std::to_string(render::kMaxPlaneStride) +
                ", got " + std::to_string(o.plane_stride));
        s.plane_stride = o.plane_stride;
    }
    if (o.threads_given) {
        // The same range as the scene's "threads" key
        if (o.threads < 0 || o.threads > 1024)
            bad("--threads: must be in [0, 1024] (0 = all cores), got " +
                std::to_string(o.threads));
        s.threads = o.threads;
    }
    if (o.repeat < 1) bad("--repeat must be >= 1");
    if (!o.size.empty()) {
        long w = 0, h = 0;
        char x = 0, extra = 0;
        if (std::sscanf(o.size.c_str(), "%ld%c%ld%c", &w, &x, &h, &extra) != 3 || x != 'x' ||
            w < 1 || h < 1)
            bad("--size: expected WxH with positive integers, got \"" + o.size + "\"");
        if (w > render::kMaxImageSide || h > render::kMaxImageSide ||
            w * h > render::kMaxImagePixels)
            throw Error(Errc::LimitExceeded, "--size " + o.size +
                                                 " exceeds the limit (16384 per side, 2^28 "
                                                 "pixels)");
        s.width = static_cast<int>(w);
        s.height = static_cast<int>(h);
    }
    render::validate(s);
}

}  // namespace planecast::scene
