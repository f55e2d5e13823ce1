// SPDX-License-Identifier: Apache-2.0 — apps/render/main.cpp: planecast-render, a scene file to a
// volume-rendered image. Flags override the scene; docs/render.md and docs/scene.md.
#include <cstdio>
#include <string>

#include <planecast/app/app.hpp>
#include <planecast/core/output_paths.hpp>
#include <planecast/imageio/image.hpp>
#include <planecast/imageio/render_image.hpp>
#include <planecast/qc/body_mask.hpp>
#include <planecast/render/render.hpp>
#include <planecast/scene/overrides.hpp>
#include <planecast/scene/render_stats.hpp>
#include <planecast/scene/scene.hpp>
#include <planecast/volume/source.hpp>

namespace fs = std::filesystem;
namespace render = planecast::render;

int main(int argc, char** argv) {
    CLI::App cli{"Render a gridded CT volume from a scene file (docs/render.md, docs/scene.md)",
                 "planecast-render"};
    std::string scene_path, out_path;
    planecast::scene::RenderOverrides o;
    bool json = false;
    cli.add_option("--scene", scene_path, "scene JSON file (docs/scene.md)")->required();
    cli.add_option("--out", out_path, "output image: .png (sRGB 8-bit) or .exr (linear float)")
        ->required();
    cli.add_option("--sampler", o.sampler, "trilinear|plane|tricubic");
    cli.add_option("--plane-interp", o.plane_interp,
                   "bilinear|paper (plane sampler in-plane formula)");
    cli.add_option("--plane-family", o.plane_family, "most|fewest|x|y|z (plane family policy)");
    cli.add_option("--plane-stride", o.plane_stride,
                   "knots on every N-th plane (plane sampler, 1 .. 64, default 1)");
    cli.add_option("--step", o.step,
                   "sample spacing in mm, or 'crossings' / 'knots' (plane sampler)");
    cli.add_option("--classification", o.classification, "post|pre|preintegrated");
    cli.add_option("--mode", o.mode, "composite|mip|minip|average");
    cli.add_option("--threads", o.threads, "threads (0 = all cores)");
    cli.add_option("--size", o.size, "image size WxH");
    cli.add_option("--repeat", o.repeat, "timed renders after one warm-up (reports the median)");
    cli.add_flag("--json", json, "print render statistics as JSON on stdout");
    std::string time_point;
    cli.add_option("--time-point", time_point,
                   "4-D DICOM series: the time point rendered, N (0-based) or a cardiac phase "
                   "such as 75% (default: the first)");

    return planecast::app::run(cli, argc, argv, [&] {
        // Scene and overrides, all validated before the volume is read
        const fs::path sp(scene_path);
        planecast::scene::Scene sc = planecast::scene::parse_scene(
            planecast::scene::read_scene_file(sp), sp.string(), sp.parent_path());
        render::RenderSettings& s = sc.settings;
        o.threads_given = cli.count("--threads") > 0;
        o.plane_stride_given = cli.count("--plane-stride") > 0;
        planecast::scene::apply_overrides(s, o);
        const planecast::imageio::PixelType type = planecast::imageio::render_pixel_type(out_path);
        planecast::core::check_output_paths({sp, sc.volume}, {{out_path, "--out"}});
        // Volume: a gridded volume file, or a DICOM folder imported and resampled on the fly
        planecast::volume::SourceOptions so;
        so.threads = s.threads;
        so.time_point = time_point;
        planecast::volume::VolumeSource src = planecast::volume::load_volume_source(sc.volume, so);
        sc.notes.insert(sc.notes.end(), src.provenance.notes.begin(), src.provenance.notes.end());
        // "mask": "body": a masked copy (table, headrest → air); the loaded volume stays as is
        const planecast::core::Volume masked =
            sc.mask == "body"
                ? planecast::qc::masked_copy(src.volume, planecast::qc::body_mask(src.volume))
                : planecast::core::Volume{};
        const planecast::core::Volume& vol = sc.mask == "body" ? masked : src.volume;
        render::Renderer renderer(vol);
        const render::Camera cam = planecast::scene::resolve_camera(sc.camera, vol.geometry());
        // One warm-up when repeating, then the median of the timed renders
        const planecast::scene::TimedRender t =
            planecast::scene::timed_render(renderer, cam, sc.tf, s, o.repeat);
        const render::RenderResult& res = t.last;
        planecast::imageio::Image im =
            planecast::imageio::render_to_image(res.rgba, res.width, res.height, type);
        im.metadata = planecast::scene::render_image_metadata(s);
        planecast::imageio::write_image(out_path, im);
        for (const auto& note : sc.notes)
            std::fprintf(stderr, "planecast-render: note: %s\n", note.c_str());
        for (const auto& w : res.warnings)
            std::fprintf(stderr, "planecast-render: warning: %s\n", w.c_str());
        if (renderer.nonfinite_replaced() > 0)
            std::fprintf(stderr, "planecast-render: note: %lld non-finite voxels replaced\n",
                         static_cast<long long>(renderer.nonfinite_replaced()));
        if (json) {
            const planecast::scene::RenderStats st{out_path,
                                                   t.seconds_all,
                                                   vol.bytes(),
                                                   renderer.extra_bytes(),
                                                   renderer.nonfinite_replaced(),
                                                   t.preint_build_seconds};
            std::printf("%s\n", planecast::scene::render_stats_json(st, s, res).c_str());
        }
        return 0;
    });
}
