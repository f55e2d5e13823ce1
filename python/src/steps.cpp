// SPDX-License-Identifier: Apache-2.0 — python/src/steps.cpp: the workflow steps, each the same
// library calls (and the same checks and messages) as its app; the GIL is released while the
// engine works.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>

#include "binding.hpp"

#include <planecast/bench/options.hpp>
#include <planecast/bench/sweep.hpp>
#include <planecast/core/error.hpp>
#include <planecast/core/statistics.hpp>
#include <planecast/dicom/report_json.hpp>
#include <planecast/dicom/series.hpp>
#include <planecast/imageio/image.hpp>
#include <planecast/imageio/render_image.hpp>
#include <planecast/render/render.hpp>
#include <planecast/report/options.hpp>
#include <planecast/report/report.hpp>
#include <planecast/scene/overrides.hpp>
#include <planecast/scene/render_stats.hpp>
#include <planecast/scene/scene.hpp>
#include <planecast/volume/resample.hpp>
#include <planecast/volume/source.hpp>
#include <planecast/window/presets.hpp>
#include <planecast/window/request.hpp>

namespace planecast::python {
namespace {

namespace fs = std::filesystem;
namespace pw = planecast::window;

std::vector<PyWarning> warnings_of(const std::vector<dicom::Warning>& ws) {
    std::vector<PyWarning> out;
    for (const auto& w : ws) out.push_back({dicom::to_string(w.kind), w.message});
    return out;
}

// planecast-scan: the scan JSON (parsed by the Python layer into Series objects).
std::string scan(const std::string& dir, int threads) {
    py::gil_scoped_release nogil;
    dicom::ScanReport report;
    const auto series = dicom::scan(dir, report, {threads});
    if (series.empty() && report.files_seen == 0)
        throw Error(Errc::InputMissing, dir + ": no files found");
    return dicom::scan_json(series, report);
}

// planecast-import: scan, select_series, import_series.
std::shared_ptr<PyVolume> import_series(const std::string& dir, const std::string& which,
                                        int threads) {
    auto out = std::make_shared<PyVolume>();
    py::gil_scoped_release nogil;
    dicom::ScanReport report;
    const auto all = dicom::scan(dir, report, {threads});
    const auto& series = dicom::select_series(all, report, dir, which);
    dicom::ImportOptions options;
    options.threads = threads;
    auto imported = dicom::import_series(series, options);
    for (const auto& s : series.slices) out->positions.push_back(s.position);
    out->metadata_json = dicom::sidecar_json(imported);
    out->warnings = warnings_of(imported.warnings);
    out->centers = imported.meta.window_centers;
    out->widths = imported.meta.window_widths;
    out->slice_centers = imported.slice_window_centers;
    out->slice_widths = imported.slice_window_widths;
    out->volume = std::move(imported.volume);
    out->source = dir;
    out->dicom = true;
    return out;
}

// planecast-window's IN: the one volume source (volume::load_volume_source): a volume file as it
// is, a DICOM series as acquired unless its slice positions are irregular (then resampled to LPS
// at the true positions), the series chosen as the app chooses it.
std::shared_ptr<PyVolume> load_window_input(const std::string& path, const std::string& which,
                                            int threads) {
    auto out = std::make_shared<PyVolume>();
    py::gil_scoped_release nogil;
    volume::SourceOptions so;
    so.threads = threads;
    so.series = which;
    so.grid = volume::SourceGrid::AcquiredUnlessIrregular;
    volume::VolumeSource src = volume::load_volume_source(path, so);
    const volume::VolumeProvenance& p = src.provenance;
    out->volume = std::move(src.volume);
    out->source = path;
    out->dicom = p.dicom;
    out->positions = p.slice_positions;
    out->warnings = warnings_of(p.import_warnings);
    for (const auto& w : p.resample_warnings) out->warnings.push_back({"resample", w});
    out->centers = p.meta.window_centers;
    out->widths = p.meta.window_widths;
    out->slice_centers = p.slice_window_centers;
    out->slice_widths = p.slice_window_widths;
    return out;
}

// planecast-resample (the app's option checks and messages, then volume::resample).
std::shared_ptr<PyVolume> resample(const PyVolume& in, const std::string& spacing,
                                   const std::string& interp, const std::string& orient, double pad,
                                   std::optional<double> padding_value, int threads,
                                   std::optional<std::vector<std::array<double, 3>>> positions) {
    const volume::ResampleOptions o =
        volume::resample_options(spacing, interp, orient, pad, padding_value, threads);
    auto out = std::make_shared<PyVolume>();
    py::gil_scoped_release nogil;
    volume::ResampleResult r;
    try {
        if (positions) {
            std::vector<core::Vec3> p;
            for (const auto& q : *positions) p.push_back({q[0], q[1], q[2]});
            r = volume::resample(volume::stack_from_positions(in.volume, p), o);
        } else {
            r = volume::resample(in.volume, o);
        }
    } catch (const Error& e) {
        throw Error(e.code(), in.what() + ": " + e.what());  // name the input, as the app does
    }
    out->metadata_json = volume::to_json(r);
    for (const auto& w : r.warnings) out->warnings.push_back({"resample", w});
    out->volume = std::move(r.volume);
    return out;
}

// planecast-window: the app's request checks (window::check_request), then its plane or montage
// (window::window_image). Returns (grey image as uint8 or uint16 [rows, columns], the
// "planecast:window" metadata).
py::tuple window(const PyVolume& in, const std::string& preset, std::optional<py::tuple> wl,
                 std::optional<int> file_window, const std::string& function,
                 const std::string& view_text, const std::string& slice_text, int bits,
                 std::optional<int> montage, const std::string& presets_json,
                 const std::string& presets_source) {
    pw::WindowPresets presets;
    if (!presets_json.empty()) presets.add_json(presets_json, presets_source);
    std::optional<std::array<double, 2>> wl_values;
    if (wl) {
        if (wl->size() != 2) throw Error(Errc::Usage, "window: expected (W, L)");
        wl_values = {{(*wl)[0].cast<double>(), (*wl)[1].cast<double>()}};
    }
    const pw::WindowRequest r{.preset = preset.empty() ? std::nullopt : std::optional(preset),
                              .wl = std::nullopt,
                              .wl_values = wl_values,
                              .file_window = file_window,
                              .function = function,
                              .view = view_text,
                              .slice = slice_text,
                              .bits = bits,
                              .montage = montage};
    const pw::CheckedRequest request = pw::check_request(r, presets);
    const pw::StoredWindows stored{in.dicom,         in.centers,      in.widths,
                                   in.slice_centers, in.slice_widths, in.positions};
    pw::WindowedImage w;
    {
        py::gil_scoped_release nogil;
        w = pw::window_image(in.volume, stored, request, in.what());
    }
    const pw::GreyImage& grey = w.grey;
    py::array image;
    if (bits == 8) {
        py::array_t<std::uint8_t> a({grey.height, grey.width});
        std::transform(grey.pixels.begin(), grey.pixels.end(), a.mutable_data(),
                       [](std::uint16_t v) { return static_cast<std::uint8_t>(v); });
        image = a;
    } else {
        py::array_t<std::uint16_t> a({grey.height, grey.width});
        std::copy(grey.pixels.begin(), grey.pixels.end(), a.mutable_data());
        image = a;
    }
    return py::make_tuple(image, w.params);
}

// A grey uint8/uint16 [rows, columns] array to .png/.tif as planecast-window writes it.
void write_grey(py::array array, const std::string& path, const py::dict& metadata) {
    if (array.ndim() != 2) throw Error(Errc::Usage, path + ": expected a 2-D grey image");
    const bool u8 = array.dtype().is(py::dtype::of<std::uint8_t>());
    if (!u8 && !array.dtype().is(py::dtype::of<std::uint16_t>()))
        throw Error(Errc::Usage, path + ": a grey image is uint8 or uint16");
    auto image =
        imageio::Image::make(static_cast<int>(array.shape(1)), static_cast<int>(array.shape(0)), 1,
                             u8 ? imageio::PixelType::U8 : imageio::PixelType::U16);
    if (u8) {
        auto a =
            py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(array);
        std::memcpy(image.u8.data(), a.data(), image.u8.size());
    } else {
        auto a =
            py::array_t<std::uint16_t, py::array::c_style | py::array::forcecast>::ensure(array);
        std::memcpy(image.u16.data(), a.data(), image.u16.size() * 2);
    }
    for (const auto& [k, v] : metadata)
        image.metadata.emplace_back(k.cast<std::string>(), v.cast<std::string>());
    py::gil_scoped_release nogil;
    imageio::write_image(path, image);
}

// A rendered (H, W, 4) linear premultiplied float RGBA to .png (sRGB 8-bit) or .exr, through
// the same conversion and writer as planecast-render.
void write_rgba(py::array_t<float, py::array::c_style | py::array::forcecast> rgba,
                const std::string& path, const py::dict& metadata) {
    if (rgba.ndim() != 3 || rgba.shape(2) != 4)
        throw Error(Errc::Usage, path + ": expected an (H, W, 4) float RGBA image");
    const imageio::PixelType type = imageio::render_pixel_type(path);
    auto im = imageio::render_to_image(
        std::span<const float>(rgba.data(), static_cast<std::size_t>(rgba.size())),
        static_cast<int>(rgba.shape(1)), static_cast<int>(rgba.shape(0)), type);
    for (const auto& [k, v] : metadata)
        im.metadata.emplace_back(k.cast<std::string>(), v.cast<std::string>());
    py::gil_scoped_release nogil;
    imageio::write_image(path, im);
}

// planecast-render: parse the scene, apply the flag overrides, render (median of `repeat`
// timed renders after one warm-up when repeating). `vol` None: the scene's own volume.
py::tuple render(std::shared_ptr<PyVolume> vol, const std::string& text, const std::string& source,
                 const std::string& base_dir, const scene::RenderOverrides& o) {
    scene::Scene sc = scene::parse_scene(text, source, base_dir);
    render::RenderSettings& s = sc.settings;
    scene::apply_overrides(s, o);
    core::Volume loaded;
    render::RenderResult res;
    std::vector<double> times;
    double median = 0.0;
    std::size_t volume_bytes = 0, extra_bytes = 0;
    std::int64_t nonfinite = 0;
    {
        py::gil_scoped_release nogil;
        if (!vol) {
            volume::SourceOptions so;
            so.threads = s.threads;
            volume::VolumeSource src = volume::load_volume_source(sc.volume, so);
            sc.notes.insert(sc.notes.end(), src.provenance.notes.begin(),
                            src.provenance.notes.end());
            loaded = std::move(src.volume);
        }
        const core::Volume& v = vol ? vol->volume : loaded;
        render::Renderer renderer(v);
        const render::Camera cam = scene::resolve_camera(sc.camera, v.geometry());
        scene::TimedRender t = scene::timed_render(renderer, cam, sc.tf, s, o.repeat);
        res = std::move(t.last);
        times = std::move(t.seconds_all);
        median = core::median(times);
        volume_bytes = v.bytes();
        extra_bytes = renderer.extra_bytes();
        nonfinite = renderer.nonfinite_replaced();
    }
    // The image: the engine's buffer handed to numpy (no copy), (H, W, 4)
    auto* buffer = new std::vector<float>(std::move(res.rgba));
    py::capsule owner(buffer, [](void* p) { delete static_cast<std::vector<float>*>(p); });
    const py::ssize_t f = sizeof(float);
    py::array_t<float> rgba({py::ssize_t{res.height}, py::ssize_t{res.width}, py::ssize_t{4}},
                            {res.width * 4 * f, 4 * f, f}, buffer->data(), owner);
    py::dict st;
    st["sampler"] = render::to_string(s.sampler);
    st["plane_interp"] = render::to_string(s.plane_interp);
    st["plane_family"] = render::to_string(s.plane_family);
    if (s.step_mode != render::StepMode::Millimetres)
        st["step"] = render::to_string(s.step_mode);
    else
        st["step"] = s.step_mm;
    st["classification"] = render::to_string(s.classification);
    st["mode"] = render::to_string(s.mode);
    st["width"] = s.width;
    st["height"] = s.height;
    st["threads"] = res.threads;
    st["seconds"] = median;
    st["seconds_all"] = times;
    st["prepare_seconds"] = res.prepare_seconds;
    st["samples"] = res.samples;
    st["rays_hit"] = res.rays_hit;
    st["samples_per_second"] = res.samples / median;
    st["samples_per_second_per_thread"] = res.samples / median / res.threads;
    st["volume_bytes"] = volume_bytes;
    st["extra_bytes"] = extra_bytes;
    st["nonfinite_replaced"] = nonfinite;
    st["notes"] = sc.notes;
    // What planecast-render writes into the image file
    py::dict meta;
    for (const auto& [key, value] : scene::render_image_metadata(s)) meta[key.c_str()] = value;
    st["image_metadata"] = meta;
    return py::make_tuple(rgba, st);
}

// planecast-bench: bench::run_sweep on a scene file (and its volume), or on the scene file's text
// and a Volume in memory (nothing written to be read back); returns whether it completed.
bool bench(std::shared_ptr<PyVolume> vol, const std::string& scene, const std::string& out,
           const std::string& cache, const std::vector<std::string>& samplers,
           const std::vector<std::string>& families, const std::vector<double>& steps,
           const std::vector<std::string>& classes, const std::vector<int>& threads, int repeat,
           int reference_divisor, const std::string& truth, int truth_refine, double heatmap_step,
           bool plots, long long max_points) {
    bench::SweepConfig c;
    c.scene = scene;
    c.out = out;
    c.cache = cache;
    c.variants = bench::parse_samplers(samplers);
    c.families = bench::parse_plane_families(families);
    c.steps = bench::check_steps(steps);
    c.classifications = bench::parse_classifications(classes);
    c.threads = bench::check_threads(threads);
    c.repeat = repeat;
    c.reference_divisor = reference_divisor;
    if (const auto a = bench::parse_truth(truth)) c.truth = *a;
    c.truth_refine = truth_refine;
    c.heatmap_step = heatmap_step;
    c.plots = plots;
    c.max_points = max_points;
    if (vol) {
        const std::string text = scene::read_scene_file(c.scene);
        py::gil_scoped_release nogil;
        return bench::run_sweep(c, vol->volume, text).complete;
    }
    py::gil_scoped_release nogil;
    return bench::run_sweep(c).complete;
}

// planecast-report: report::make_report.
py::dict report(const std::string& dicom_dir, const std::string& out, const std::string& region,
                bool pdf, const std::string& dicom_out, bool show_phi, std::optional<int> series,
                int size, int planes, bool do_bench, int bench_size,
                const std::vector<double>& bench_steps, int bench_repeat,
                const std::string& chromium, int threads) {
    report::ReportOptions o;
    o.region = report::region_option(region);
    o.dicom_dir = dicom_dir;
    o.out_dir = out;
    o.pdf = pdf;
    if (!dicom_out.empty()) o.dicom_out = dicom_out;
    o.show_phi = show_phi;
    if (series) o.series = *series;
    o.render_size = size;
    o.montage_planes = planes;
    o.bench = do_bench;
    o.bench_size = bench_size;
    o.bench_steps = report::check_bench_steps(bench_steps);
    o.bench_repeat = bench_repeat;
    o.chromium = chromium;
    o.threads = threads;
    report::ReportResult res;
    {
        py::gil_scoped_release nogil;
        res = report::make_report(o);
    }
    py::dict d;
    d["key"] = res.key;
    d["region"] = report::to_string(res.region);
    d["region_explanation"] = res.region_explanation;
    d["outputs"] = res.outputs;
    d["dicom_outputs"] = res.dicom_outputs;
    py::dict t;
    for (const auto& [stage, s] : res.timings) t[py::str(stage)] = s;
    d["timings"] = t;
    return d;
}

py::list window_presets() {
    py::list l;
    for (const auto& p : pw::builtin_window_presets())
        l.append(py::dict(py::arg("name") = p.name, py::arg("group") = p.group,
                          py::arg("width") = p.width, py::arg("level") = p.level,
                          py::arg("source") = p.source));
    return l;
}

}  // namespace

void bind_steps(py::module_& m) {
    using namespace pybind11::literals;
    m.def("_scan", &scan, "folder"_a, "threads"_a = 0);
    m.def("_import_series", &import_series, "folder"_a, "which"_a, "threads"_a = 0);
    m.def("_load_window_input", &load_window_input, "path"_a, "which"_a, "threads"_a = 0);
    m.def("_resample", &resample, "volume"_a, "spacing"_a, "interp"_a, "orient"_a, "pad"_a,
          "padding_value"_a, "threads"_a, "positions"_a);
    m.def("_window", &window, "volume"_a, "preset"_a, "window"_a, "file_window"_a, "function"_a,
          "view"_a, "slice"_a, "bits"_a, "montage"_a, "presets_json"_a, "presets_source"_a);
    m.def("_write_grey", &write_grey, "array"_a, "path"_a, "metadata"_a);
    m.def("_write_rgba", &write_rgba, "rgba"_a, "path"_a, "metadata"_a);
    py::class_<scene::RenderOverrides>(m, "_RenderOverrides")
        .def(py::init<>())
        .def_readwrite("sampler", &scene::RenderOverrides::sampler)
        .def_readwrite("plane_interp", &scene::RenderOverrides::plane_interp)
        .def_readwrite("plane_family", &scene::RenderOverrides::plane_family)
        .def_readwrite("step", &scene::RenderOverrides::step)
        .def_readwrite("classification", &scene::RenderOverrides::classification)
        .def_readwrite("mode", &scene::RenderOverrides::mode)
        .def_readwrite("size", &scene::RenderOverrides::size)
        .def_readwrite("threads", &scene::RenderOverrides::threads)
        .def_readwrite("threads_given", &scene::RenderOverrides::threads_given)
        .def_readwrite("repeat", &scene::RenderOverrides::repeat);
    m.def("_render", &render, "volume"_a.none(true), "text"_a, "source"_a, "base_dir"_a,
          "overrides"_a);
    m.def("_bench", &bench, "volume"_a.none(true), "scene"_a, "out"_a, "cache"_a, "samplers"_a,
          "families"_a, "steps"_a, "classifications"_a, "threads"_a, "repeat"_a,
          "reference_divisor"_a, "truth"_a, "truth_refine"_a, "heatmap_step"_a, "plots"_a,
          "max_points"_a);
    m.def("_report", &report, "dicom_dir"_a, "out"_a, "region"_a, "pdf"_a, "dicom_out"_a,
          "show_phi"_a, "series"_a, "size"_a, "planes"_a, "bench"_a, "bench_size"_a,
          "bench_steps"_a, "bench_repeat"_a, "chromium"_a, "threads"_a);
    m.def("_read_scene_file", [](const std::string& p) { return scene::read_scene_file(p); });
    m.def("window_presets", &window_presets,
          "The built-in window presets (planecast-window --list)");
}

}  // namespace planecast::python
