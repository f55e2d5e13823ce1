// SPDX-License-Identifier: Apache-2.0 — libs/report/src/report.cpp: the report pipeline: scan →
// import → resample → window → render → bench, then HTML, PDF and DICOM outputs (issue 8).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "output_folder.hpp"
#include "pdf.hpp"
#include "qc_section.hpp"
#include "report_internal.hpp"
#include <unistd.h>

#include <planecast/bench/sweep.hpp>
#include <planecast/core/atomic_file.hpp>
#include <planecast/core/error.hpp>
#include <planecast/dicom/derived.hpp>
#include <planecast/dicom/series.hpp>
#include <planecast/imageio/image.hpp>
#include <planecast/imageio/render_image.hpp>
#include <planecast/metrics/metrics.hpp>
#include <planecast/render/render.hpp>
#include <planecast/report/html.hpp>
#include <planecast/report/report.hpp>
#include <planecast/scene/scene.hpp>
#include <planecast/volume/resample.hpp>
#include <planecast/volume/source.hpp>
#include <planecast/window/mpr.hpp>
#include <planecast/window/presets.hpp>

namespace planecast::report {
namespace {

namespace fs = std::filesystem;
using detail::Figure;
using detail::ReportData;

// A scratch folder (volume, scenes, bench cache) removed on every exit path
class ScratchDir {
public:
    ScratchDir() {
        // planecast-report-PID-XXXXXX: a later run sweeps it when this process is gone
        std::string tmpl = (fs::temp_directory_path() /
                            ("planecast-report-" + std::to_string(::getpid()) + "-XXXXXX"))
                               .string();
        if (::mkdtemp(tmpl.data()) == nullptr)
            throw Error(Errc::WriteFailed, tmpl + ": cannot create a scratch folder");
        m_path = tmpl;
    }
    ~ScratchDir() {
        std::error_code ec;
        fs::remove_all(m_path, ec);
    }
    ScratchDir(const ScratchDir&) = delete;
    ScratchDir& operator=(const ScratchDir&) = delete;
    const fs::path& path() const noexcept { return m_path; }

private:
    fs::path m_path;
};

// The bench sweep's reference step: the smallest --bench-steps value / this
constexpr int kBenchReferenceDivisor = 4;

// "study/" names "study"
fs::path tidy(const fs::path& p) {
    fs::path t = p.lexically_normal();
    if (t.filename().empty() && t.has_parent_path()) t = t.parent_path();
    return t;
}

class Stopwatch {
public:
    double lap() {
        const auto now = std::chrono::steady_clock::now();
        const double s = std::chrono::duration<double>(now - m_last).count();
        m_last = now;
        return s;
    }

private:
    std::chrono::steady_clock::time_point m_last = std::chrono::steady_clock::now();
};

// Writes `im` as images/NAME.png in the output folder and returns its data URI
Figure make_figure(const fs::path& out, const std::string& name, const imageio::Image& im,
                   std::string title, std::string caption) {
    fs::create_directories(out / "images");
    const fs::path file = out / "images" / (name + ".png");
    imageio::write_image(file, im);
    const auto bytes = read_bytes(file);
    return {std::move(title), "images/" + name + ".png", data_uri("image/png", bytes), im.width,
            im.height,        std::move(caption)};
}

// Grey montage → 8-bit image no larger than `max_side` (box average by an integer factor)
imageio::Image grey_image(const window::GreyImage& g, int max_side) {
    const int f = std::max(1, (std::max(g.width, g.height) + max_side - 1) / max_side);
    const int w = std::max(1, g.width / f), h = std::max(1, g.height / f);
    imageio::Image im = imageio::Image::make(w, h, 1, imageio::PixelType::U8);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            std::uint32_t sum = 0;
            for (int dy = 0; dy < f; ++dy)
                for (int dx = 0; dx < f; ++dx)
                    sum += g.pixels[static_cast<std::size_t>(y * f + dy) * g.width + x * f + dx];
            im.u8[static_cast<std::size_t>(y) * w + x] =
                static_cast<std::uint8_t>(std::min<std::uint32_t>(255, sum / (f * f)));
        }
    return im;
}

// Linear premultiplied RGBA (background composited, alpha 1) → 8-bit sRGB
imageio::Image rgb_image(const render::RenderResult& r) {
    imageio::Image im = imageio::Image::make(r.width, r.height, 3, imageio::PixelType::U8);
    const std::size_t n = static_cast<std::size_t>(r.width) * r.height;
    for (std::size_t i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) im.u8[3 * i + c] = imageio::srgb8(r.rgba[4 * i + c]);
    return im;
}

// Per-pixel max |RGB difference| in linear RGB, scaled so that `full` maps to white
imageio::Image diff_image(const render::RenderResult& a, const render::RenderResult& b,
                          double& max_abs) {
    const std::size_t n = static_cast<std::size_t>(a.width) * a.height;
    std::vector<float> d(n, 0.0f);
    max_abs = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        for (int c = 0; c < 3; ++c)
            d[i] = std::max(d[i], std::abs(a.rgba[4 * i + c] - b.rgba[4 * i + c]));
        max_abs = std::max(max_abs, static_cast<double>(d[i]));
    }
    imageio::Image im = imageio::Image::make(a.width, a.height, 3, imageio::PixelType::U8);
    const float scale = max_abs > 0.0 ? static_cast<float>(1.0 / max_abs) : 0.0f;
    for (std::size_t i = 0; i < n; ++i) {
        // Black → red → yellow → white ramp: small errors stay visible
        const float t = d[i] * scale;
        im.u8[3 * i + 0] =
            static_cast<std::uint8_t>(std::lround(255.0f * std::min(1.0f, 3.0f * t)));
        im.u8[3 * i + 1] = static_cast<std::uint8_t>(
            std::lround(255.0f * std::clamp(3.0f * t - 1.0f, 0.0f, 1.0f)));
        im.u8[3 * i + 2] = static_cast<std::uint8_t>(
            std::lround(255.0f * std::clamp(3.0f * t - 2.0f, 0.0f, 1.0f)));
    }
    return im;
}

void write_text(const fs::path& file, const std::string& text) {
    fs::create_directories(file.parent_path());  // scenes/ only once a scene is written
    std::ofstream f(file, std::ios::binary);
    f << text;
    if (!f) throw Error(Errc::WriteFailed, file.string() + ": cannot write");
}

// Replaces the input folder prefix in a message by nothing: names stay relative to it
std::string scrub(std::string text, const fs::path& dicom_dir) {
    for (const std::string& prefix : {dicom_dir.string() + "/", dicom_dir.string()}) {
        if (prefix.empty() || prefix == "/") continue;
        for (std::size_t p = text.find(prefix); p != std::string::npos; p = text.find(prefix, p))
            text.replace(p, prefix.size(), "");
    }
    return text;
}

// A report covers exactly one study: the folder's series of the study `wanted` picks (its key
// or StudyInstanceUID), all of them when there is only one; several studies and no choice, or
// no such study, is a usage error listing every study on a line of its own.
std::vector<dicom::SeriesInfo> select_study(std::vector<dicom::SeriesInfo> series,
                                            const std::string& wanted, const fs::path& dir) {
    std::vector<std::string> studies;
    for (const auto& s : series)
        if (std::find(studies.begin(), studies.end(), s.study_uid) == studies.end())
            studies.push_back(s.study_uid);
    const auto match = [&](const std::string& uid) {
        return uid == wanted || pseudonym_key(uid) == wanted;
    };
    if (studies.size() <= 1 && (wanted.empty() || (!studies.empty() && match(studies[0]))))
        return series;
    const auto it = std::find_if(studies.begin(), studies.end(), match);
    if (!wanted.empty() && it != studies.end()) {
        std::vector<dicom::SeriesInfo> kept;
        for (auto& s : series)
            if (s.study_uid == *it) kept.push_back(std::move(s));
        return kept;
    }
    std::string list;
    for (const auto& uid : studies) {
        std::vector<std::string> modalities;
        std::size_t n = 0;
        for (const auto& s : series) {
            if (s.study_uid != uid) continue;
            ++n;
            const std::string m = s.meta.modality.empty() ? "?" : s.meta.modality;
            if (std::find(modalities.begin(), modalities.end(), m) == modalities.end())
                modalities.push_back(m);
        }
        list += "\n  " + pseudonym_key(uid) + ": " + std::to_string(n) + " series, ";
        for (std::size_t i = 0; i < modalities.size(); ++i) list += (i ? "/" : "") + modalities[i];
    }
    throw Error(Errc::Usage,
                dir.string() + ": " +
                    (wanted.empty() ? "holds " + std::to_string(studies.size()) +
                                          " studies; a report covers one: choose it with "
                                          "--study KEY|UID"
                                    : "--study " + wanted + ": no such study here") +
                    list);
}

// Percentiles (0..100) of a volume's values, from at most ~2M voxels on a regular stride
std::vector<double> percentiles(const core::Volume& v, const std::vector<double>& qs) {
    const auto& e = v.geometry().extent;
    const std::int64_t n = v.geometry().voxel_count();
    const std::int64_t stride = std::max<std::int64_t>(1, n / 2'000'000);
    std::vector<double> values;
    values.reserve(static_cast<std::size_t>(n / stride + 1));
    for (std::int64_t idx = 0; idx < n; idx += stride) {
        const std::int64_t i = idx % e[0], j = (idx / e[0]) % e[1], k = idx / (e[0] * e[1]);
        const double x = v.at(i, j, k);
        if (std::isfinite(x)) values.push_back(x);
    }
    std::vector<double> out;
    if (values.empty()) values.push_back(0.0);
    std::sort(values.begin(), values.end());
    for (const double q : qs) {
        const auto r = static_cast<std::size_t>(
            std::llround(q / 100.0 * static_cast<double>(values.size() - 1)));
        out.push_back(values[std::min(r, values.size() - 1)]);
    }
    return out;
}

// Not CT: the windows and the transfer function come from the series' own intensities
struct IntensityPresets {
    std::vector<detail::WindowRow> windows;
    std::string tf_json, tf_label;
};

IntensityPresets intensity_presets(const core::Volume& vol) {
    const auto p = percentiles(vol, {1.0, 60.0, 99.0, 99.5});
    IntensityPresets r;
    const double lo = p[0], hi = std::max(p[2], p[0] + 1e-3);
    r.windows.push_back({"percentile-1-99", hi - lo, 0.5 * (lo + hi),
                         "1st to 99th percentile of the resampled volume's values"});
    const double t0 = p[1], t1 = std::max(p[3], p[1] + 1e-3);
    std::ostringstream tf;
    tf.precision(9);
    tf << "{\"name\": \"intensity-ramp\", \"scalar_opacity\": [[" << t0 << ", 0], [" << t1
       << ", 0.6]], \"color\": [[" << t0 << ", 0.25, 0.25, 0.25], [" << t1 << ", 1, 1, 1]]}";
    r.tf_json = tf.str();
    std::ostringstream label;
    label << "intensity ramp (opacity 0 at the 60th percentile, " << t0
          << ", to 0.6 at the 99.5th, " << t1 << "; grey)";
    r.tf_label = label.str();
    return r;
}

// Resample onto an orthogonal, patient-aligned grid (de-shear, regularise): the one volume
// source's gridding step (volume::grid_stack); not HU: outside the acquired field is 0, not
// -1024 HU
core::Volume grid(const ReportOptions& o, dicom::ImportedSeries imported, ReportData& d) {
    volume::SourceOptions so;
    so.threads = o.threads;
    so.grid = volume::SourceGrid::Lps;
    so.pad = d.unit == "HU" ? -1024.0 : 0.0;
    bool resampled = false;
    volume::ResampleResult rs =
        volume::grid_stack(std::move(imported.volume), imported.slice_positions, so, resampled);
    d.resample = rs.transform;
    d.resample_warnings = rs.warnings;
    d.resampled = true;
    return std::move(rs.volume);
}

// Window montages: every preset of the region × axial, coronal, sagittal
void window_montages(const ReportOptions& o, const core::Volume& vol,
                     const std::vector<detail::WindowRow>& rows, const fs::path& out,
                     ReportData& d) {
    const std::string unit = d.unit == "HU" ? " HU" : "";
    for (const detail::WindowRow& p : rows) {
        const std::string& name = p.name;
        const window::VoiWindow w{p.level, p.width, window::VoiFunction::Linear};
        for (const char* view : {"axial", "coronal", "sagittal"}) {
            const window::Mpr mpr(vol, window::parse_view(view), "resampled volume");
            const int n = static_cast<int>(std::min<std::int64_t>(
                o.montage_planes, std::max<std::int64_t>(1, mpr.plane_count())));
            const window::GreyImage g = window::render_montage(mpr, n, w, 255);
            std::ostringstream cap;
            // Which view: true LPS planes of the resampled volume, not the acquired slices
            cap << view << " view: true LPS planes of the volume resampled to LPS (not the "
                << "acquired slices; planecast-window --view acquired shows those), " << n
                << " planes, W " << p.width << " / L " << p.level << unit << ", " << mpr.pixel_mm()
                << " mm pixels (before reduction)";
            d.montages.push_back(make_figure(out, "window-" + name + "-" + view, grey_image(g, 480),
                                             name + " — " + view, cap.str()));
        }
        d.window_rows.push_back(p);
    }
}

// Volume renders with both samplers, from the scene files written to the report
void volume_renders(const ReportOptions& o, const core::Volume& vol, const std::string& tf,
                    const std::string& tf_label, const fs::path& out, ReportData& d) {
    render::Renderer renderer(vol);
    std::vector<render::RenderResult> results;
    for (const char* sampler : {"trilinear", "plane"}) {
        std::string text = scene::scene_json("volume.nrrd", tf, sampler, o.render_size, 0.5, true);
        if (d.qc && d.qc->masked) text.insert(2, "  \"mask\": \"body\",\n");  // as rendered
        const std::string file = std::string("render-") + sampler + ".json";
        write_text(out / "scenes" / file, text);
        d.scenes.emplace_back("scenes/" + file, text);
        scene::Scene sc = scene::parse_scene(text, file, out / "scenes");
        sc.settings.threads = o.threads;
        const render::Camera cam = scene::resolve_camera(sc.camera, vol.geometry());
        results.push_back(renderer.render(cam, sc.tf, sc.settings));
        d.render_seconds.emplace_back(sampler, results.back().seconds);
    }
    const auto view = [](const render::RenderResult& r) {
        return metrics::ImageView{r.rgba, r.width, r.height, 4};
    };
    d.render_error = metrics::compare(view(results[0]), view(results[1]));
    d.renders.push_back(make_figure(out, "render-trilinear", rgb_image(results[0]),
                                    "trilinear sampler", tf_label + ", step 0.5 mm"));
    d.renders.push_back(make_figure(out, "render-plane", rgb_image(results[1]), "plane sampler",
                                    tf_label + ", step 0.5 mm, plane family most, bilinear"));
    double max_abs = 0.0;
    const imageio::Image diff = diff_image(results[0], results[1], max_abs);
    std::ostringstream cap;
    cap << "max |Δ| over RGB, white = " << max_abs << " (linear RGB)";
    d.renders.push_back(make_figure(out, "render-difference", diff, "difference", cap.str()));
    for (const auto& r : results) d.render_images.push_back(rgb_image(r));
    d.render_images.push_back(diff);
}

// Accuracy against time: the planecast-bench sweep on a smaller image, of the volume and the
// scene in memory (bench::run_sweep's in-memory entry; nothing is written back to be re-read)
void bench_sweep(const ReportOptions& o, const core::Volume& vol, const std::string& tf,
                 const fs::path& out, const fs::path& scratch, ReportData& d) {
    const std::string btext =
        scene::scene_json("volume.nrrd", tf, "trilinear", o.bench_size, 0.5, false);
    write_text(out / "scenes" / "bench.json", btext);
    d.scenes.emplace_back("scenes/bench.json", btext);
    bench::SweepConfig bc;
    bc.scene = "bench.json";  // names the scene in the sweep's results
    bc.out = scratch / "bench";
    bc.cache = scratch / "bench-cache";
    bc.steps = o.bench_steps;
    bc.threads = {o.threads};
    bc.repeat = o.bench_repeat;
    bc.reference_divisor = kBenchReferenceDivisor;
    bc.heatmap_step = o.bench_steps.back();
    d.bench_config = bc;
    d.bench = bench::run_sweep(bc, vol, btext);
    const fs::path plot = bc.out / "plots" /
                          (o.threads == 0 ? "error_vs_time-all.png"
                                          : "error_vs_time-" + std::to_string(o.threads) + "t.png");
    if (fs::exists(plot)) {
        const imageio::Image im = imageio::read_image(plot);
        d.bench_plot = make_figure(out, "bench-error-vs-time", im, "RMSE against render time",
                                   "planecast-bench sweep (gnuplot)");
    }
}

// The image stages for one imported series; fills `d` as it goes
void run_pipeline(const ReportOptions& o, dicom::ImportedSeries imported, const fs::path& out,
                  const fs::path& scratch, ReportData& d, Stopwatch& clock) {
    const core::Volume vol = grid(o, std::move(imported), d);
    d.timings.emplace_back("resample", clock.lap());
    // Quality control on the gridded volume; the renders use its masked copy (issue 30)
    const std::optional<core::Volume> masked = detail::qc_gridded(o, vol, out, d);
    d.timings.emplace_back("quality control", clock.lap());

    // The region's HU presets, or (not HU) windows and a TF from the series' own intensities
    const bool hu = d.unit == "HU";
    const window::WindowPresets presets;
    const std::vector<std::string> names =
        d.region.region == Region::Head
            ? std::vector<std::string>{"brain", "subdural", "stroke", "bone"}
            : std::vector<std::string>{"cardiac", "coronary-cta", "mediastinum", "lung"};
    std::vector<detail::WindowRow> rows;
    IntensityPresets own;
    if (hu) {
        for (const std::string& name : names) {
            const window::WindowPreset& p = presets.get(name);
            rows.push_back({name, p.width, p.level, p.source});
        }
    } else {
        own = intensity_presets(vol);
        rows = own.windows;
    }
    window_montages(o, vol, rows, out, d);
    d.timings.emplace_back("window montages", clock.lap());

    const std::string tf = !hu                               ? own.tf_json
                           : d.region.region == Region::Head ? "CT-Bone"
                                                             : "CT-Cardiac";
    volume_renders(o, masked ? *masked : vol, tf, hu ? tf : own.tf_label, out, d);
    d.timings.emplace_back("volume renders", clock.lap());

    if (!o.bench) return;
    bench_sweep(o, vol, tf, out, scratch, d);
    d.timings.emplace_back("bench", clock.lap());
}

// Options first: nothing is created for a usage error; every flag before any work (issue 19):
// the bench's own checks would name its flags
void check_options(const ReportOptions& o, bool want_pdf) {
    if (o.render_size < 16 || o.render_size > 4096)
        throw Error(Errc::Usage, "--size must lie in 16..4096");
    if (o.bench_size < 8 || o.bench_size > 2048)
        throw Error(Errc::Usage, "--bench-size must lie in 8..2048");
    if (o.montage_planes < 1 || o.montage_planes > 64)
        throw Error(Errc::Usage, "--planes must lie in 1..64");
    if (o.bench_steps.empty()) throw Error(Errc::Usage, "--bench-steps: the list is empty");
    for (const double s : o.bench_steps)
        if (!(s > 0.0) || !std::isfinite(s))
            throw Error(Errc::Usage, "--bench-steps: every step must be > 0 mm");
    if (o.bench_repeat < 1 || o.bench_repeat > 1000)
        throw Error(Errc::Usage,
                    "--bench-repeat must lie in 1..1000, got " + std::to_string(o.bench_repeat));
    if (o.threads < 0 || o.threads > 1024)
        throw Error(Errc::Usage, "--threads must lie in 0..1024 (0 = all cores), got " +
                                     std::to_string(o.threads));
    if (o.series && *o.series < 0)
        throw Error(Errc::Usage, "--series must be >= 0, got " + std::to_string(*o.series));
    if (o.bench) {
        const double smallest = *std::min_element(o.bench_steps.begin(), o.bench_steps.end());
        if (smallest < bench::smallest_step(kBenchReferenceDivisor)) {
            std::ostringstream m;
            m << "--bench-steps: the smallest step " << smallest << " mm is below "
              << bench::smallest_step(kBenchReferenceDivisor) << " mm (its reference is the step / "
              << kBenchReferenceDivisor
              << ", checked at half that, and the renderer's minimum is 0.0001 mm)";
            throw Error(Errc::Usage, m.str());
        }
    }
    if (want_pdf) detail::require_chromium(o.chromium);
    std::error_code ec;
    if (!fs::is_directory(o.dicom_dir, ec))
        throw Error(Errc::InputMissing, o.dicom_dir.string() + ": no such folder");
}

// Output folders: never the input or each other, never a stranger's files (issue 19)
struct Targets {
    fs::path out;
    std::optional<fs::path> dicom;
};
Targets check_targets(const ReportOptions& o) {
    Targets t{tidy(o.out_dir),
              o.dicom_out ? std::optional<fs::path>(tidy(*o.dicom_out)) : std::nullopt};
    detail::check_output_paths(o.dicom_dir, t.out, t.dicom);
    detail::check_target(t.out, detail::OutputKind::Html, o.force, "--out");
    if (t.dicom) detail::check_target(*t.dicom, detail::OutputKind::Dicom, o.force, "--dicom-out");
    return t;
}

std::vector<std::pair<std::string, std::string>> versions(const ReportOptions& o, bool want_pdf) {
    std::vector<std::pair<std::string, std::string>> v = {
        {"planecast", detail::kPlanecastVersion},
        {"planecast build", bench::build_id()},
        {"DCMTK", dicom::dcmtk_version() + " (OFFIS_DCMTK_VERSION_STRING via libs/dicom)"},
        {"ITK", detail::kItkVersion},
        {"OpenImageIO", detail::kOiioVersion},
        {"compiler", detail::kCompiler},
    };
    if (want_pdf) v.emplace_back("Chromium (PDF)", detail::chromium_version(o.chromium));
    return v;
}

// Scan; a folder without a usable image series still gets a report that says so
std::vector<dicom::SeriesInfo> scan_folder(const ReportOptions& o, ReportData& d,
                                           std::optional<Error>& failure) {
    std::vector<dicom::SeriesInfo> series;
    try {
        series = dicom::scan(o.dicom_dir, d.scan);
    } catch (const Error& e) {
        failure = e;
    }
    if (!failure) series = select_study(std::move(series), o.study, o.dicom_dir);
    for (auto& s : d.scan.skipped) {
        s.reason = scrub(s.reason, o.dicom_dir);
        s.file = s.file.lexically_relative(o.dicom_dir);  // names relative to the input folder
    }
    for (auto& n : d.scan.notes) n.message = scrub(n.message, o.dicom_dir);
    d.series = series;
    return series;
}

// The series reported: --series N (a scan index; the study's series keep their scan indices),
// else the one volume source's rule (volume::choose_series: the CT stack with the most slices)
std::optional<std::size_t> choose(const ReportOptions& o,
                                  const std::vector<dicom::SeriesInfo>& series, const ReportData& d,
                                  std::optional<Error>& failure) {
    std::optional<std::size_t> chosen;
    if (o.series) {
        for (std::size_t i = 0; i < series.size(); ++i)
            if (series[i].index == *o.series) chosen = i;
        if (!chosen)
            throw Error(Errc::Usage, "--series " + std::to_string(*o.series) +
                                         ": the scan found no such series" +
                                         (o.study.empty() ? "" : " in study " + o.study) +
                                         " (indices from 0, see planecast-scan)");
    } else {
        chosen = volume::choose_series(series);
    }
    if (chosen && series[*chosen].kind != dicom::SeriesKind::ImageStack) {
        // Colour images or documents (e.g. an earlier --dicom-out): listed, never imported
        failure = Error(Errc::Unsupported,
                        "series " + std::to_string(*chosen) +
                            " is not importable as a volume: " + series[*chosen].unsupported);
        chosen.reset();
    } else if (d.scan.files_seen == 0)
        failure = Error(Errc::InputMissing, "the folder holds no files");
    else if (!chosen)
        failure = Error(Errc::BadDicom, "the folder holds no usable image series (" +
                                            std::to_string(d.scan.files_seen) + " files seen)");
    return chosen;
}

// Study identity and region, from the chosen series' first file
void identify(const ReportOptions& o, const dicom::SeriesInfo& info, ReportData& d,
              std::optional<Error>& failure) {
    const std::string& modality = info.meta.modality;
    if (!modality.empty() && modality != "CT") {
        // MR (or another non-CT modality): values are not Hounsfield units
        d.unit.clear();
        d.modality_note = "Modality " + modality +
                          ": the values are not Hounsfield units, so no HU window or CT "
                          "transfer-function preset is used. The window spans the 1st to "
                          "99th percentile of the volume's values; the volume renders use a "
                          "grey intensity ramp from the 60th to the 99.5th percentile.";
    }
    try {
        d.source = dicom::read_source_study(info.slices.front().file);
        d.key = pseudonym_key(d.source.study_uid);
    } catch (const Error& e) {
        failure = Error(e.code(), scrub(e.what(), o.dicom_dir));
    }
    if (o.region == Region::Auto) {
        d.region = decide_region(
            {info.meta.body_part.empty() ? d.source.body_part : info.meta.body_part,
             info.meta.description.empty() ? d.source.series_description : info.meta.description,
             d.source.study_description, d.source.protocol_name});
    } else {
        d.region.region = o.region;
        d.region.explanation = std::string("--region ") + to_string(o.region) + " was given.";
    }
    if (!d.modality_note.empty())
        d.region.explanation +=
            " Not CT: the HU presets are replaced by the series' own "
            "percentiles.";
}

// Import, resample, window, render, bench; bad input becomes the report's failure
void run_stages(const ReportOptions& o, const dicom::SeriesInfo& info, const fs::path& out,
                const fs::path& scratch, ReportData& d, Stopwatch& clock,
                std::optional<Error>& failure) {
    try {
        dicom::ImportOptions io;
        io.threads = o.threads;
        dicom::ImportedSeries imported = dicom::import_series(info, io);
        d.import_warnings = imported.warnings;
        d.input_geometry = imported.volume.geometry();
        d.timings.emplace_back("import", clock.lap());
        detail::qc_acquired(o, info, imported.volume, d);  // dose, calcium (issue 30)
        d.timings.emplace_back("quality control (acquired slices)", clock.lap());
        run_pipeline(o, std::move(imported), out, scratch, d, clock);
    } catch (const Error& e) {
        // A usage error writes nothing (the flags were checked above; this is a backstop)
        if (e.code() == Errc::WriteFailed || e.code() == Errc::Internal || e.code() == Errc::Usage)
            throw;
        failure = Error(e.code(), scrub(e.what(), o.dicom_dir));
    }
}

// The HTML, then the PDF printed from it; every file written, in the result's list
void write_pages(const ReportOptions& o, const ReportData& d, bool want_pdf, const fs::path& out,
                 const fs::path& scratch, ReportResult& res) {
    write_text(out / "report.html", detail::build_html(d));
    write_text(out / "report.json", detail::build_json(d));
    res.outputs.push_back("report.html");
    res.outputs.push_back("report.json");
    if (want_pdf) res.outputs.push_back(detail::print_pdf(o.chromium, out, scratch));
    for (const auto& f : d.montages) res.outputs.push_back(f.file);
    for (const auto& f : d.renders) res.outputs.push_back(f.file);
    if (d.bench_plot) res.outputs.push_back(d.bench_plot->file);
    if (d.qc && !d.qc->thumb_file.empty()) res.outputs.push_back(d.qc->thumb_file);
    for (const auto& s : d.scenes) res.outputs.push_back(s.first);
}

// DICOM outputs into the source study: the renders as Secondary Capture, the PDF encapsulated
std::vector<std::string> write_dicom(const ReportOptions& o, const ReportData& d,
                                     const fs::path& out, const fs::path& dir) {
    dicom::DerivedOptions dopt;
    dopt.copy_patient = o.show_phi;
    dopt.deidentify = o.deidentify;
    dopt.pseudonym = d.key;
    dopt.series_description = "planecast report " + d.key;
    dopt.software_version = std::string("planecast ") + detail::kPlanecastVersion;
    std::vector<dicom::RgbImage> images;
    const char* comments[] = {"volume render, trilinear sampler", "volume render, plane sampler",
                              "difference of the two samplers (normalised)"};
    for (std::size_t i = 0; i < d.render_images.size(); ++i) {
        const auto& im = d.render_images[i];
        images.push_back({im.width, im.height, im.u8, comments[i % 3]});
    }
    return dicom::write_derived_series(d.source, images, out / "report.pdf", dopt, dir).files;
}

}  // namespace

ReportResult make_report(const ReportOptions& o) {
    const bool want_pdf = o.pdf || o.dicom_out.has_value();
    check_options(o, want_pdf);
    const Targets targets = check_targets(o);

    // Temporaries: removed on SIGINT/SIGTERM/SIGHUP; those of dead runs swept first
    detail::SignalCleanup on_signal;
    detail::sweep_stale_temporaries(targets.out, detail::OutputKind::Html);
    if (targets.dicom) detail::sweep_stale_temporaries(*targets.dicom, detail::OutputKind::Dicom);
    detail::sweep_stale_scratch(fs::temp_directory_path());
    detail::OutputFolder out_dir(targets.out, detail::OutputKind::Html, o.force);
    on_signal.add(out_dir.temp_path());
    const fs::path out = out_dir.temp_path();
    ScratchDir scratch;
    on_signal.add(scratch.path());
    Stopwatch clock, total;
    ReportData d;
    d.show_phi = o.show_phi;
    d.versions = versions(o, want_pdf);

    // Scan, choose, identify; then the image stages
    std::optional<Error> failure;
    const std::vector<dicom::SeriesInfo> series = scan_folder(o, d, failure);
    d.timings.emplace_back("scan", clock.lap());
    std::optional<std::size_t> chosen;
    if (!failure) chosen = choose(o, series, d, failure);
    if (chosen) {
        d.chosen = *chosen;
        identify(o, series[*chosen], d, failure);
    }
    if (!failure && chosen) run_stages(o, series[*chosen], out, scratch.path(), d, clock, failure);
    if (failure) d.failure = failure->what();

    d.timings.emplace_back("total before HTML", total.lap());
    ReportResult res;
    write_pages(o, d, want_pdf, out, scratch.path(), res);

    // DICOM outputs into the source study (only for a complete report)
    std::optional<detail::OutputFolder> dicom_dir;
    if (targets.dicom && !failure) {
        dicom_dir.emplace(*targets.dicom, detail::OutputKind::Dicom, o.force);
        on_signal.add(dicom_dir->temp_path());
        res.dicom_outputs = write_dicom(o, d, out, dicom_dir->temp_path());
    }

    res.key = d.key;
    res.region = d.region.region;
    res.region_explanation = d.region.explanation;
    res.timings = d.timings;
    detail::write_manifest(out, res.outputs);
    out_dir.commit();
    if (dicom_dir) dicom_dir->commit();
    if (failure) {
        throw Error(failure->code(), o.dicom_dir.string() + ": " + failure->what() +
                                         " (the report in " + o.out_dir.string() + " says so)");
    }
    return res;
}

}  // namespace planecast::report
