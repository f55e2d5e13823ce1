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

#include <planecast/bench/sweep.hpp>
#include <planecast/core/error.hpp>
#include <planecast/core/statistics.hpp>
#include <planecast/dicom/report_json.hpp>
#include <planecast/dicom/series.hpp>
#include <planecast/imageio/image.hpp>
#include <planecast/imageio/render_image.hpp>
#include <planecast/render/render.hpp>
#include <planecast/report/report.hpp>
#include <planecast/scene/overrides.hpp>
#include <planecast/scene/scene.hpp>
#include <planecast/volume/resample.hpp>
#include <planecast/volume/source.hpp>
#include <planecast/window/file_window.hpp>
#include <planecast/window/mpr.hpp>
#include <planecast/window/presets.hpp>
#include <planecast/window/voi.hpp>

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

// planecast-window: the app's option checks, then Mpr + render_view / render_montage.
// Returns (grey image as uint8 or uint16 [rows, columns], the "planecast:window" metadata).
py::tuple window(const PyVolume& in, const std::string& preset, std::optional<py::tuple> wl,
                 std::optional<int> file_window, const std::string& function,
                 const std::string& view_text, const std::string& slice_text, int bits,
                 std::optional<int> montage, const std::string& presets_json,
                 const std::string& presets_source) {
    pw::WindowPresets presets;
    if (!presets_json.empty()) presets.add_json(presets_json, presets_source);
    if (bits != 8 && bits != 16)
        throw Error(Errc::Usage, "--bits " + std::to_string(bits) + ": must be 8 or 16");
    if (montage && *montage < 1)
        throw Error(Errc::Usage, "--montage " + std::to_string(*montage) + ": must be >= 1");
    const auto func = pw::parse_voi_function(function);
    if (!func)
        throw Error(Errc::Usage,
                    "--function " + function + ": expected linear, linear-exact or sigmoid");
    const pw::View view = pw::parse_view(view_text);
    const pw::SliceSelect slice = pw::parse_slice(slice_text);
    const int given = int(!preset.empty()) + int(bool(wl)) + int(bool(file_window));
    if (given > 1)
        throw Error(Errc::Usage, "only one of preset, window or file_window may be given");
    pw::VoiWindow w;
    std::string label;
    const std::string name = in.what();
    if (!preset.empty()) {
        const auto& p = presets.get(preset);
        w = {p.level, p.width, *func};
        label = "preset " + p.name;
    } else if (wl) {
        if (wl->size() != 2) throw Error(Errc::Usage, "window: expected (W, L)");
        w = {(*wl)[1].cast<double>(), (*wl)[0].cast<double>(), *func};
        char text[96];  // the app's label is its flag text, "--window W,L"
        std::snprintf(text, sizeof text, "--window %g,%g", w.width, w.center);
        label = text;
    } else if (file_window) {
        const std::size_t n = std::min(in.centers.size(), in.widths.size());
        if (!in.dicom)
            throw Error(Errc::Usage, name +
                                         ": --file-window needs a DICOM series folder "
                                         "(a volume file carries no window)");
        if (n == 0)
            throw Error(Errc::BadInput, name + ": the series has no WindowCenter/WindowWidth");
        if (*file_window < 0 || static_cast<std::size_t>(*file_window) >= n)
            throw Error(Errc::Usage, name + ": --file-window " + std::to_string(*file_window) +
                                         ": the file has " + std::to_string(n) + " window(s), 0.." +
                                         std::to_string(n - 1));
        w = {in.centers[static_cast<std::size_t>(*file_window)],
             in.widths[static_cast<std::size_t>(*file_window)], *func};
    } else {
        throw Error(Errc::Usage, "one of --preset, --window or --file-window is required");
    }
    pw::GreyImage grey;
    std::string where, note;
    double pixel_mm = 0.0;
    {
        py::gil_scoped_release nogil;
        const pw::Mpr mpr(in.volume, view, name);
        if (file_window) {
            // planecast-window's rule: one acquired slice uses its own file's window
            const auto index = static_cast<std::size_t>(*file_window);
            const int k = montage ? -1
                                  : pw::acquired_slice(in.volume.geometry(), in.positions, mpr,
                                                       mpr.resolve(slice));
            const pw::FileWindowChoice c =
                pw::choose_file_window(in.slice_centers, in.slice_widths, index, k, w);
            w = c.window;
            note = " " + c.note;
            label = name + ": file window " + std::to_string(index) + " of slice " +
                    std::to_string(c.slice);
        }
        pw::check_window(w, label);
        const std::uint32_t out_max = bits == 8 ? 255u : 65535u;
        if (montage) {
            grey = pw::render_montage(mpr, *montage, w, out_max);
            where = "montage " + std::to_string(*montage);
        } else {
            const double index = mpr.resolve(slice);
            grey = pw::render_view(mpr, index, w, out_max);
            where = "plane " + std::to_string(index) + " (" + std::to_string(mpr.plane_mm(index)) +
                    " mm)";
        }
        pixel_mm = mpr.pixel_mm();
    }
    char params[320];
    std::snprintf(params, sizeof params, "view=%s %s W=%g L=%g function=%s pixel=%gmm%s",
                  pw::to_string(view).c_str(), where.c_str(), w.width, w.center,
                  pw::to_string(w.function), pixel_mm, note.c_str());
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
    return py::make_tuple(image, std::string(params));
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
    std::string ext = fs::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    if (ext != ".png" && ext != ".exr")
        throw Error(Errc::Usage, path + ": output must end in .png or .exr");
    auto im = imageio::render_to_image(
        std::span<const float>(rgba.data(), static_cast<std::size_t>(rgba.size())),
        static_cast<int>(rgba.shape(1)), static_cast<int>(rgba.shape(0)),
        ext == ".png" ? imageio::PixelType::U8 : imageio::PixelType::F32);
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
        if (o.repeat > 1) (void)renderer.render(cam, sc.tf, s);
        for (int i = 0; i < o.repeat; ++i) {
            res = renderer.render(cam, sc.tf, s);
            times.push_back(res.seconds);
        }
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
    if (s.step_crossings)
        st["step"] = "crossings";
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
    meta["planecast:sampler"] = render::to_string(s.sampler);
    meta["planecast:step"] =
        s.step_crossings ? std::string("crossings") : std::to_string(s.step_mm);
    st["image_metadata"] = meta;
    return py::make_tuple(rgba, st);
}

template <class T, class Parse>
std::vector<T> parse_list(const std::string& flag, const std::vector<std::string>& items,
                          Parse parse, const char* allowed) {
    std::vector<T> out;
    for (const std::string& item : items) {
        const auto v = parse(item);
        if (!v)
            throw Error(Errc::Usage, flag + ": unknown value \"" + item + "\" (" + allowed + ")");
        out.push_back(*v);
    }
    return out;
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
    c.variants = parse_list<bench::Variant>("--samplers", samplers, bench::parse_variant,
                                            "trilinear, plane, plane-paper, plane-crossings");
    c.families = parse_list<render::PlaneFamily>(
        "--plane-families", families, render::parse_plane_family, "most, fewest, x, y, z");
    for (double v : steps)
        if (!std::isfinite(v) || !(v > 0.0))
            throw Error(Errc::Usage,
                        "--steps: \"" + std::to_string(v) + "\" is not a positive number of mm");
    c.steps = steps;
    c.classifications = parse_list<render::Classification>(
        "--classification", classes, render::parse_classification, "post, pre, preintegrated");
    for (int t : threads)
        if (t < 0 || t > 1024)
            throw Error(Errc::Usage,
                        "--threads: \"" + std::to_string(t) + "\" is not a count in [0, 1024]");
    c.threads = threads;
    c.repeat = repeat;
    c.reference_divisor = reference_divisor;
    if (!truth.empty()) {
        const auto a = phantom::parse_anatomy(truth);
        if (!a)
            throw Error(Errc::Usage, "--truth: unknown phantom \"" + truth + "\" (head, heart)");
        c.truth = *a;
    }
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
    const auto r = report::parse_region(region);
    if (!r) throw Error(Errc::Usage, "--region: \"" + region + "\" (head, heart or auto)");
    o.region = *r;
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
    for (double v : bench_steps)
        if (!std::isfinite(v) || !(v > 0.0))
            throw Error(Errc::Usage,
                        "--bench-steps: \"" + std::to_string(v) + "\" is not a positive number");
    o.bench_steps = bench_steps;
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
