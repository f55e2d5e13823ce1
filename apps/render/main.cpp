// SPDX-License-Identifier: Apache-2.0 — apps/render/main.cpp: planecast-render, a scene file to a
// volume-rendered image. Flags override the scene; docs/render.md and docs/scene.md.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <planecast/app/app.hpp>
#include <planecast/core/error.hpp>
#include <planecast/imageio/image.hpp>
#include <planecast/render/render.hpp>
#include <planecast/scene/scene.hpp>

namespace {

using planecast::Errc;
using planecast::Error;
namespace fs = std::filesystem;
namespace render = planecast::render;

float srgb(float linear) {
    const float c = std::clamp(linear, 0.0f, 1.0f);
    return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

// PNG: un-premultiplied sRGB 8-bit RGBA; EXR: premultiplied linear float RGBA.
planecast::imageio::Image to_image(const render::RenderResult& r, bool png) {
    using planecast::imageio::Image;
    using planecast::imageio::PixelType;
    Image im = Image::make(r.width, r.height, 4, png ? PixelType::U8 : PixelType::F32);
    const std::size_t n = static_cast<std::size_t>(r.width) * r.height;
    for (std::size_t i = 0; i < n; ++i) {
        const float* p = &r.rgba[4 * i];
        if (!png) {
            std::copy(p, p + 4, &im.f32[4 * i]);
            continue;
        }
        const float a = p[3], inv = a > 0.0f ? 1.0f / a : 0.0f;
        for (int c = 0; c < 3; ++c)
            im.u8[4 * i + c] = static_cast<std::uint8_t>(std::lround(255.0f * srgb(p[c] * inv)));
        im.u8[4 * i + 3] =
            static_cast<std::uint8_t>(std::lround(255.0f * std::clamp(a, 0.0f, 1.0f)));
    }
    return im;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App cli{"Render a gridded CT volume from a scene file (docs/render.md, docs/scene.md)",
                 "planecast-render"};
    std::string scene_path, out_path, sampler, interp, family, step, classification, mode, size;
    int threads = -1, repeat = 1, plane_stride = 0;
    bool json = false;
    cli.add_option("--scene", scene_path, "scene JSON file (docs/scene.md)")->required();
    cli.add_option("--out", out_path, "output image: .png (sRGB 8-bit) or .exr (linear float)")
        ->required();
    cli.add_option("--sampler", sampler, "trilinear|plane");
    cli.add_option("--plane-interp", interp, "bilinear|paper (plane sampler in-plane formula)");
    cli.add_option("--plane-family", family, "most|fewest|x|y|z (plane family policy)");
    const auto* stride_opt =
        cli.add_option("--plane-stride", plane_stride,
                       "knots on every N-th plane (plane sampler, 1 .. 64, default 1)");
    cli.add_option("--step", step,
                   "sample spacing in mm, or 'crossings' / 'knots' (plane sampler)");
    cli.add_option("--classification", classification, "post|pre");
    cli.add_option("--mode", mode, "composite|mip|minip|average");
    cli.add_option("--threads", threads, "threads (0 = all cores)");
    cli.add_option("--size", size, "image size WxH");
    cli.add_option("--repeat", repeat, "timed renders after one warm-up (reports the median)");
    cli.add_flag("--json", json, "print render statistics as JSON on stdout");

    return planecast::app::run(cli, argc, argv, [&] {
        // Scene and overrides, all validated before the volume is read
        const fs::path sp(scene_path);
        planecast::scene::Scene sc = planecast::scene::parse_scene(
            planecast::scene::read_scene_file(sp), sp.string(), sp.parent_path());
        render::RenderSettings& s = sc.settings;
        auto bad = [](const std::string& m) { throw Error(Errc::Usage, m); };
        if (!sampler.empty()) {
            const auto v = render::parse_sampler(sampler);
            if (!v) bad("--sampler: unknown value \"" + sampler + "\" (trilinear, plane)");
            s.sampler = *v;
        }
        if (!interp.empty()) {
            const auto v = render::parse_plane_interp(interp);
            if (!v) bad("--plane-interp: unknown value \"" + interp + "\" (bilinear, paper)");
            s.plane_interp = *v;
        }
        if (!family.empty()) {
            const auto v = render::parse_plane_family(family);
            if (!v) bad("--plane-family: unknown value \"" + family + "\" (most, fewest, x, y, z)");
            s.plane_family = *v;
        }
        if (!classification.empty()) {
            const auto v = render::parse_classification(classification);
            if (!v) bad("--classification: unknown value \"" + classification + "\" (post, pre)");
            s.classification = *v;
        }
        if (!mode.empty()) {
            const auto v = render::parse_mode(mode);
            if (!v) bad("--mode: unknown value \"" + mode + "\"");
            s.mode = *v;
        }
        if (!step.empty()) {
            if (step == "crossings") {
                s.step_crossings = true;
                s.step_knots = false;
            } else if (step == "knots") {
                s.step_knots = true;
                s.step_crossings = false;
            } else {
                char* end = nullptr;
                const double v = std::strtod(step.c_str(), &end);
                if (end == step.c_str() || *end != '\0' || !(v > 0.0) || !std::isfinite(v))
                    bad("--step: must be a positive number of mm or \"crossings\", got \"" + step +
                        "\"");
                s.step_mm = v;
                s.step_crossings = false;
                s.step_knots = false;
            }
        }
        if (stride_opt->count() > 0) {
            if (plane_stride < 1 || plane_stride > render::kMaxPlaneStride)
                bad("--plane-stride: must be in 1 .. 64, got " + std::to_string(plane_stride));
            s.plane_stride = plane_stride;
        }
        if (threads >= 0) s.threads = threads;
        if (repeat < 1) bad("--repeat must be >= 1");
        if (!size.empty()) {
            long w = 0, h = 0;
            char x = 0, extra = 0;
            if (std::sscanf(size.c_str(), "%ld%c%ld%c", &w, &x, &h, &extra) != 3 || x != 'x' ||
                w < 1 || h < 1)
                bad("--size: expected WxH with positive integers, got \"" + size + "\"");
            if (w > render::kMaxImageSide || h > render::kMaxImageSide ||
                w * h > render::kMaxImagePixels)
                throw Error(Errc::LimitExceeded, "--size " + size +
                                                     " exceeds the limit (16384 per side, 2^28 "
                                                     "pixels)");
            s.width = static_cast<int>(w);
            s.height = static_cast<int>(h);
        }
        render::validate(s);
        std::string ext = fs::path(out_path).extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(),
                       [](unsigned char c) { return std::tolower(c); });
        if (ext != ".png" && ext != ".exr") bad(out_path + ": output must end in .png or .exr");
        // Volume: a gridded volume file, or a DICOM folder imported and resampled on the fly
        const planecast::core::Volume vol =
            planecast::scene::load_scene_volume(sc.volume, s.threads, sc.notes);
        render::Renderer renderer(vol);
        const render::Camera cam = planecast::scene::resolve_camera(sc.camera, vol.geometry());
        // One warm-up when repeating, then the median of the timed renders
        if (repeat > 1) (void)renderer.render(cam, sc.tf, s);
        std::vector<double> times;
        render::RenderResult res;
        for (int i = 0; i < repeat; ++i) {
            res = renderer.render(cam, sc.tf, s);
            times.push_back(res.seconds);
        }
        std::vector<double> sorted = times;
        std::sort(sorted.begin(), sorted.end());
        const double median = sorted[sorted.size() / 2];
        planecast::imageio::Image im = to_image(res, ext == ".png");
        im.metadata.push_back({"planecast:sampler", render::to_string(s.sampler)});
        im.metadata.push_back({"planecast:step", s.step_crossings ? "crossings"
                                                 : s.step_knots   ? "knots"
                                                                  : std::to_string(s.step_mm)});
        planecast::imageio::write_image(out_path, im);
        for (const auto& note : sc.notes)
            std::fprintf(stderr, "planecast-render: note: %s\n", note.c_str());
        for (const auto& w : res.warnings)
            std::fprintf(stderr, "planecast-render: warning: %s\n", w.c_str());
        if (renderer.nonfinite_replaced() > 0)
            std::fprintf(stderr, "planecast-render: note: %lld non-finite voxels replaced\n",
                         static_cast<long long>(renderer.nonfinite_replaced()));
        if (json) {
            std::string all;
            for (double t : times) all += (all.empty() ? "" : ", ") + std::to_string(t);
            std::printf(
                "{\"out\": \"%s\", \"sampler\": \"%s\", \"plane_interp\": \"%s\", "
                "\"plane_family\": \"%s\", \"plane_stride\": %d, \"step\": %s, \"classification\": "
                "\"%s\", "
                "\"mode\": \"%s\", \"width\": %d, \"height\": %d, \"threads\": %d, "
                "\"seconds\": %.6f, \"seconds_all\": [%s], \"prepare_seconds\": %.6f, "
                "\"samples\": %lld, \"rays_hit\": %lld, \"samples_per_second\": %.6g, "
                "\"samples_per_second_per_thread\": %.6g, \"volume_bytes\": %zu, "
                "\"extra_bytes\": %zu, \"nonfinite_replaced\": %lld}\n",
                out_path.c_str(), render::to_string(s.sampler), render::to_string(s.plane_interp),
                render::to_string(s.plane_family), s.plane_stride,
                s.step_crossings ? "\"crossings\""
                : s.step_knots   ? "\"knots\""
                                 : std::to_string(s.step_mm).c_str(),
                render::to_string(s.classification), render::to_string(s.mode), s.width, s.height,
                res.threads, median, all.c_str(), res.prepare_seconds,
                static_cast<long long>(res.samples), static_cast<long long>(res.rays_hit),
                res.samples / median, res.samples / median / res.threads, vol.bytes(),
                renderer.extra_bytes(), static_cast<long long>(renderer.nonfinite_replaced()));
        }
        return 0;
    });
}
