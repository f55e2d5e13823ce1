// SPDX-License-Identifier: Apache-2.0 — libs/report/src/page.cpp: the HTML page of the report,
// built as a string: inline CSS, images as data URIs, no network reference of any kind.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "qc_section.hpp"
#include "report_internal.hpp"

#include <planecast/core/group.hpp>
#include <planecast/dicom/report_json.hpp>
#include <planecast/report/html.hpp>

#ifndef PLANECAST_REPORT_VERSION
#define PLANECAST_REPORT_VERSION "unknown"
#endif
#ifndef PLANECAST_REPORT_ITK_VERSION
#define PLANECAST_REPORT_ITK_VERSION ""
#endif
#ifndef PLANECAST_REPORT_OIIO_VERSION
#define PLANECAST_REPORT_OIIO_VERSION ""
#endif

namespace planecast::report::detail {

// Versions known at configure time: libs/volume and libs/imageio have no version getter, so
// the report states where the number comes from (or "not available")
const char* const kPlanecastVersion = PLANECAST_REPORT_VERSION;
const char* const kItkVersion = sizeof(PLANECAST_REPORT_ITK_VERSION) > 1
                                    ? PLANECAST_REPORT_ITK_VERSION
                                    " (build configuration; no runtime getter in libs/volume)"
                                    : "not available";
const char* const kOiioVersion = sizeof(PLANECAST_REPORT_OIIO_VERSION) > 1
                                     ? PLANECAST_REPORT_OIIO_VERSION
                                     " (pkg-config at build time; no runtime getter in "
                                     "libs/imageio)"
                                     : "not available";
const char* const kCompiler =
#if defined(__clang__)
    "clang " __clang_version__;
#elif defined(__GNUC__)
    "GCC " __VERSION__;
#else
    "unknown";
#endif

namespace {

using std::string;

string num(double v, int precision = 4) {
    if (!std::isfinite(v)) return v > 0 ? "∞" : (v < 0 ? "−∞" : "n/a");
    if (v == 0.0) return "0";  // never "-0"
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    return buf;
}

string esc(const string& s) { return escape_html(s); }

string vec(const core::Vec3& v, int precision = 4) {
    string out = "(";
    out.append(num(v.x, precision)).append(", ").append(num(v.y, precision));
    out.append(", ").append(num(v.z, precision)).append(")");
    return out;
}

string geometry_rows(const core::Geometry& g) {
    std::ostringstream o;
    o << "<tr><th>extent (i × j × k)</th><td>" << g.extent[0] << " × " << g.extent[1] << " × "
      << g.extent[2] << "</td></tr>"
      << "<tr><th>spacing (mm)</th><td>" << vec(g.spacing) << "</td></tr>"
      << "<tr><th>index axes in LPS</th><td>i " << vec(g.direction.column(0)) << ", j "
      << vec(g.direction.column(1)) << ", k " << vec(g.direction.column(2)) << "</td></tr>";
    return o.str();
}

// One warning in plain words, with what resampling did about it
string plain_warning(const dicom::Warning& w, const ReportData& d) {
    const string grid = d.resampled ? num(d.resample.output.spacing.z) + " mm" : "a regular grid";
    switch (w.kind) {
        case dicom::WarningKind::GantryTilt:
            return "The gantry was tilted by " + num(w.value, 3) +
                   "°: slices are shifted against each other (a sheared stack). Resampling "
                   "moved every slice back onto an orthogonal grid, so anatomy is not skewed.";
        case dicom::WarningKind::IrregularSpacing:
            return "Slice spacing is uneven (a step of " + num(w.value, 3) +
                   " mm differs by more than 1 % from the median). Resampling used each slice's "
                   "true position and interpolated onto evenly spaced planes " +
                   grid + " apart.";
        case dicom::WarningKind::MissingSlice:
            return "About " + std::to_string(w.count) + " slice(s) are missing (a gap of " +
                   num(w.value, 3) +
                   " mm). Resampling interpolated linearly across the gap: values there are "
                   "estimated from the neighbouring slices, not measured.";
        case dicom::WarningKind::DuplicatePosition:
            return "Two slices share one position; the later one was left out.";
        case dicom::WarningKind::LocalizerSkipped:
            return "A localizer (scout) image was left out of the volume.";
        case dicom::WarningKind::NonImageSkipped:
            return "A non-image object (report, structure set, presentation state, directory "
                   "or a file without pixels) was left out.";
        case dicom::WarningKind::MixedAcquisition:
            return "One series holds images of different geometry; it was split into separate "
                   "series.";
        case dicom::WarningKind::PixelPadding:
            return "Padding pixels (outside the scanned field of view) were set to " +
                   num(w.value) + " HU.";
        default:
            return w.message;
    }
}

// One item per kind: repeated warnings (13 uneven steps) are one item with the count and the
// range (dicom::warning_lines); report.json keeps every instance
string warning_list(const std::vector<dicom::Warning>& ws, const ReportData& d) {
    // The groups in warning_lines' order (the same grouping by kind)
    const auto groups = core::group_in_order(ws, [](const dicom::Warning& w) { return w.kind; });
    const std::vector<string> lines = dicom::warning_lines(ws);
    std::ostringstream o;
    for (std::size_t i = 0; i < groups.size(); ++i) {
        const dicom::Warning& first = *groups[i].front();
        const string kind = dicom::to_string(first.kind);
        const string detail = lines[i].substr(std::min(lines[i].size(), kind.size() + 2));
        o << "<li><b>" << esc(kind) << "</b>: " << esc(plain_warning(first, d))
          << " <span class=\"detail\">(" << esc(detail) << ")</span></li>";
    }
    return o.str();
}

string figure(const Figure& f, bool wide = false) {
    std::ostringstream o;
    o << (wide ? "<figure class=\"wide\">" : "<figure>") << "<img src=\"" << f.uri << "\" width=\""
      << f.width << "\" height=\"" << f.height << "\" alt=\"" << esc(f.title)
      << "\"><figcaption><b>" << esc(f.title) << "</b><br>" << esc(f.caption)
      << "</figcaption></figure>";
    return o.str();
}

constexpr const char* kStyle = R"(
body{font-family:"DejaVu Sans",Arial,sans-serif;font-size:13px;margin:18px;color:#111;max-width:1500px}
h1{font-size:22px;margin:4px 0}h2{font-size:17px;border-bottom:1px solid #999;margin-top:22px}
.notice{border:3px solid #b00;background:#fee;color:#700;padding:8px 12px;font-weight:bold;font-size:15px}
.failure{border:2px solid #b60;background:#fff4e0;padding:8px 12px}
table{border-collapse:collapse;margin:6px 0}td,th{border:1px solid #bbb;padding:3px 6px;text-align:left;vertical-align:top}
th{background:#eee}.row{display:flex;flex-wrap:wrap;gap:10px;align-items:flex-start;margin:6px 0}
figure{margin:0;flex:0 1 auto;max-width:32%}figure.wide{max-width:100%}
figure img{display:block;max-width:100%;height:auto;background:#000}
figcaption{font-size:11px}.detail{color:#666;font-size:11px}
pre{background:#f6f6f6;border:1px solid #ccc;padding:6px;font-size:11px;white-space:pre-wrap}
.row{page-break-inside:avoid;break-inside:avoid}
@media print{body{margin:0;font-size:10px}h2{break-after:avoid}figure.wide{max-width:70%}}
)";

// Marks every image data-loaded="1" once decoded; the body gets "loaded/total" (issue 8 test)
constexpr const char* kScript = R"(<script>
window.addEventListener('load', function () {
  var imgs = document.images, ok = 0;
  for (var i = 0; i < imgs.length; i++) {
    var good = imgs[i].complete && imgs[i].naturalWidth > 0;
    imgs[i].setAttribute('data-loaded', good ? '1' : '0');
    if (good) ok++;
  }
  document.body.setAttribute('data-images-loaded', ok + '/' + imgs.length);
});
</script>)";

constexpr const char* kNotice =
    "<p class=\"notice\">Research use only — not for diagnosis. Images are reformatted and "
    "rendered by research software and must not be used for clinical decisions.</p>";

// <head> with the content security policy, the style and the script; the title and the notice
void page_head(std::ostream& h, const ReportData& d) {
    h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
      << "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; img-src "
         "data:; style-src 'unsafe-inline'; script-src 'unsafe-inline'\">"
      << "<title>planecast study report " << esc(d.key) << "</title><style>" << kStyle << "</style>"
      << kScript << "</head><body>\n";
    h << "<h1>planecast study report — study " << esc(d.key) << "</h1>" << kNotice;
}

// Study summary under the pseudonymous key; the PHI paragraph only with --show-phi
void study_summary(std::ostream& h, const ReportData& d) {
    h << "<h2>Study summary</h2><table>"
      << "<tr><th>pseudonymous study key</th><td>" << esc(d.key)
      << " <span class=\"detail\">(hash of the StudyInstanceUID; no patient attribute)</span>"
         "</td></tr>";
    h << "<tr><th>files seen</th><td>" << d.scan.files_seen << " (" << d.scan.skipped.size()
      << " not usable)</td></tr><tr><th>image series found</th><td>" << d.series.size()
      << "</td></tr>";
    if (d.chosen) {
        const auto& s = d.series[*d.chosen];
        const auto& m = s.meta;
        h << "<tr><th>reported series</th><td>#" << s.index << ": series number "
          << (m.series_number ? std::to_string(*m.series_number) : string("—")) << ", "
          << esc(m.modality) << ", “" << esc(m.description) << "”</td></tr>"
          << "<tr><th>scanner</th><td>" << esc(m.manufacturer) << " " << esc(m.model)
          << "</td></tr><tr><th>kernel, kVp, slice thickness</th><td>"
          << esc(m.convolution_kernel.empty() ? "—" : m.convolution_kernel) << ", "
          << (m.kvp ? num(*m.kvp) : string("—")) << ", "
          << (m.slice_thickness_mm ? num(*m.slice_thickness_mm) + " mm" : string("—"))
          << "</td></tr><tr><th>region</th><td><b>" << to_string(d.region.region) << "</b> — "
          << esc(d.region.explanation) << "</td></tr>";
    }
    h << "</table>";
    if (!d.modality_note.empty()) h << "<p><b>" << esc(d.modality_note) << "</b></p>";
    if (d.show_phi) {
        h << "<p class=\"failure\"><b>Patient identity shown because --show-phi was given. "
             "Do not share this report outside the care team.</b><br>"
          << "PatientName " << esc(d.source.phi_patient_name) << "; PatientID "
          << esc(d.source.phi_patient_id) << "; birth date " << esc(d.source.phi_birth_date)
          << "; accession " << esc(d.source.phi_accession) << "; study date "
          << esc(d.source.phi_study_date) << "; StudyInstanceUID " << esc(d.source.study_uid)
          << "</p>";
    }
    if (!d.failure.empty())
        h << "<div class=\"failure\"><b>No images could be produced.</b> " << esc(d.failure)
          << "</div>";
}

// Series table and what the scan left out
void series_table(std::ostream& h, const ReportData& d) {
    h << "<h2>Series</h2>";
    if (d.series.empty()) {
        h << "<p>No image series found.</p>";
    } else {
        h << "<table><tr><th>#</th><th>number</th><th>modality</th><th>description</th>"
             "<th>orientation</th><th>columns × rows × slices</th><th>spacing (mm)</th>"
             "<th>files</th><th>warnings</th><th>status</th></tr>";
        for (std::size_t i = 0; i < d.series.size(); ++i) {
            const auto& s = d.series[i];
            const auto& g = s.geometry;
            h << "<tr><td>" << i << "</td><td>"
              << (s.meta.series_number ? std::to_string(*s.meta.series_number) : string("—"))
              << "</td><td>" << esc(s.meta.modality) << "</td><td>" << esc(s.meta.description)
              << "</td><td>" << esc(s.orientation) << "</td><td>"
              << (s.kind == dicom::SeriesKind::Documents
                      ? string("—")
                      : std::to_string(s.columns) + " × " + std::to_string(s.rows) + " × " +
                            std::to_string(s.kind == dicom::SeriesKind::ImageStack
                                               ? static_cast<std::int64_t>(s.slices.size())
                                               : g.extent[2]))
              << "</td><td>"
              << (s.kind == dicom::SeriesKind::ImageStack ? vec(g.spacing, 3) : string("—"))
              << "</td><td>" << s.files << "</td><td>" << s.warnings.size() << "</td><td>"
              << (d.chosen && *d.chosen == i
                      ? "<b>reported</b>"
                      : (s.unsupported.empty() ? string("—") : esc(s.unsupported)))
              << "</td></tr>";
        }
        h << "</table>";
    }
    if (!d.scan.skipped.empty() || !d.scan.notes.empty()) {
        h << "<p>Left out by the scan:</p><ul>";
        for (const auto& n : d.scan.notes)
            h << "<li>" << esc(dicom::to_string(n.kind)) << ": " << esc(n.message) << "</li>";
        for (const auto& s : d.scan.skipped)
            h << "<li>" << esc(s.file.string()) << ": " << esc(s.reason) << "</li>";
        h << "</ul>";
    }
}

// The resampled grid's rows; the gaps as one row (one row for many, issue 13)
void resampled_rows(std::ostream& h, const volume::ResampleTransform& t, const string& unit) {
    h << "<tr><th>slice normal (LPS)</th><td>" << vec(t.slice_normal) << "</td></tr>"
      << "<tr><th>tilt of the stack axis</th><td>" << num(t.tilt_deg, 3)
      << "°</td></tr><tr><th>median slice spacing</th><td>" << num(t.median_slice_spacing_mm)
      << " mm" << (t.irregular ? " (irregular)" : "")
      << "</td></tr><tr><th colspan=\"2\">resampled grid (" << esc(t.engine) << ", "
      << volume::to_string(t.interpolator) << ", orientation " << volume::to_string(t.orientation)
      << ", outside " << num(t.pad_hu) << (unit.empty() ? string() : " " + unit) << ")</th></tr>"
      << geometry_rows(t.output);
    if (t.gaps.size() == 1)
        for (const auto& g : t.gaps)
            h << "<tr><th>gap</th><td>between slices " << g.after_slice << " and " << g.next_slice
              << ": " << num(g.gap_mm) << " mm (median " << num(g.median_mm) << " mm)</td></tr>";
    if (t.gaps.size() > 1) {  // one row for all of them (issue 13)
        const auto [lo, hi] =
            std::minmax_element(t.gaps.begin(), t.gaps.end(),
                                [](const auto& a, const auto& b) { return a.gap_mm < b.gap_mm; });
        h << "<tr><th>gaps</th><td>" << t.gaps.size() << " gaps of " << num(lo->gap_mm)
          << (hi->gap_mm != lo->gap_mm ? " to " + num(hi->gap_mm) : string())
          << " mm between slices " << t.gaps.front().after_slice << " and "
          << t.gaps.back().next_slice << " (median " << num(t.gaps.front().median_mm)
          << " mm)</td></tr>";
    }
}

// Scan, import and resampling warnings: import's not already in the series', grouped by kind
void warnings_section(std::ostream& h, const dicom::SeriesInfo& s, const ReportData& d) {
    std::vector<dicom::Warning> all = s.warnings;
    for (const auto& w : d.import_warnings) {
        const bool dup = std::any_of(all.begin(), all.end(), [&](const dicom::Warning& x) {
            return x.kind == w.kind && x.message == w.message;
        });
        if (!dup) all.push_back(w);
    }
    if (all.empty() && d.resample_warnings.empty()) {
        h << "<p>No warnings: regular spacing, no tilt, no missing or duplicate slices.</p>";
    } else {
        h << "<ul>" << warning_list(all, d);
        for (const auto& w : volume::warning_lines(d.resample_warnings, d.resample.gaps))
            h << "<li><b>resampling</b>: " << esc(w) << "</li>";
        h << "</ul>";
    }
}

// Acquisition geometry and every warning of the reported series
void geometry_section(std::ostream& h, const ReportData& d) {
    if (!d.chosen) return;
    const auto& s = d.series[*d.chosen];
    h << "<h2>Acquisition geometry and warnings</h2><table>";
    h << "<tr><th colspan=\"2\">acquired stack (" << esc(s.orientation) << ")</th></tr>"
      << geometry_rows(d.input_geometry ? *d.input_geometry : s.geometry);
    if (d.resampled) resampled_rows(h, d.resample, d.unit);
    h << "</table>";
    warnings_section(h, s, d);
}

// Window montages, three to a row, after the preset table
void montage_section(std::ostream& h, const ReportData& d) {
    if (d.montages.empty()) return;
    h << "<h2>Window montages</h2><p>Radiological convention (axial seen from the feet, "
         "patient left on image right). Presets:</p><table><tr><th>preset</th><th>W</th>"
         "<th>L</th><th>source</th></tr>";
    for (const auto& w : d.window_rows)
        h << "<tr><td>" << esc(w.name) << "</td><td>" << num(w.width) << "</td><td>" << num(w.level)
          << "</td><td>" << esc(w.source) << "</td></tr>";
    h << "</table>";
    for (std::size_t i = 0; i < d.montages.size(); i += 3) {
        h << "<div class=\"row\">";
        for (std::size_t j = i; j < std::min(i + 3, d.montages.size()); ++j)
            h << figure(d.montages[j]);
        h << "</div>";
    }
}

// Volume renders and their difference
void render_section(std::ostream& h, const ReportData& d) {
    if (d.renders.empty()) return;
    h << "<h2>Volume renders: trilinear and plane samplers</h2><div class=\"row\">";
    for (const auto& f : d.renders) h << figure(f);
    h << "</div><table><tr><th>sampler</th><th>ray-casting time (s)</th></tr>";
    for (const auto& [name, s] : d.render_seconds)
        h << "<tr><td>" << esc(name) << "</td><td>" << num(s) << "</td></tr>";
    h << "</table>";
    if (d.render_error)
        h << "<p>Plane against trilinear (same step): RMSE " << num(d.render_error->rmse)
          << ", PSNR " << num(d.render_error->psnr_db) << " dB, max |Δ| "
          << num(d.render_error->max_abs) << ", SSIM " << num(d.render_error->ssim_luma) << ".</p>";
}

// Equal-error speed-up tables of a sweep
void speedup_tables(std::ostream& h, const bench::SweepResult& b) {
    for (const auto& t : b.speedup) {
        if (t.rows.empty()) continue;
        h << "<p>Equal-error speed-up (RMSE against the " << esc(t.against) << ", "
          << (t.classification ? render::to_string(*t.classification)
                               : "best configuration of any classification")
          << "):</p><table><tr><th>RMSE</th><th>trilinear (s)</th><th>plane (s)</th>"
             "<th>speed-up</th></tr>";
        for (std::size_t i = 0; i < t.rows.size(); ++i) {
            const auto& r = t.rows[i];
            if (i > 0 && r.trilinear.seconds == t.rows[i - 1].trilinear.seconds &&
                r.plane.seconds == t.rows[i - 1].plane.seconds)
                continue;  // same two measured points as the row above
            h << "<tr><td>" << num(r.error) << "</td><td>" << num(r.trilinear.seconds)
              << "</td><td>" << num(r.plane.seconds) << "</td><td>" << num(r.speedup, 3)
              << "×</td></tr>";
        }
        h << "</table>";
    }
}

// Accuracy against time (planecast-bench)
void bench_section(std::ostream& h, const ReportData& d) {
    if (!d.bench) return;
    const auto& b = *d.bench;
    h << "<h2>Accuracy against time</h2><p>planecast-bench sweep on " << b.width << " × "
      << b.height << " pixels; reference: trilinear at " << num(b.reference.step_mm)
      << " mm (its check at " << num(b.reference.check_step_mm) << " mm: PSNR "
      << num(b.reference.check.psnr_db) << " dB). Errors in linear RGB.</p>";
    if (d.bench_plot) h << "<div class=\"row\">" << figure(*d.bench_plot, true) << "</div>";
    h << "<table><tr><th>configuration</th><th>step (mm)</th><th>median time (s)</th>"
         "<th>samples/s</th><th>RMSE</th><th>PSNR (dB)</th><th>max |Δ|</th><th>SSIM</th></tr>";
    for (const auto& p : b.points)
        h << "<tr><td>" << esc(p.curve_label()) << "</td><td>" << esc(p.step_label()) << "</td><td>"
          << num(p.seconds.median) << "</td><td>" << num(p.samples_per_second, 3) << "</td><td>"
          << num(p.error.rmse) << "</td><td>" << num(p.error.psnr_db) << "</td><td>"
          << num(p.error.max_abs) << "</td><td>" << num(p.error.ssim_luma) << "</td></tr>";
    h << "</table>";
    speedup_tables(h, b);
}

// Timings, versions, scenes
void closing_sections(std::ostream& h, const ReportData& d) {
    h << "<h2>Timings</h2><table><tr><th>stage</th><th>seconds</th></tr>";
    for (const auto& [stage, s] : d.timings)
        h << "<tr><td>" << esc(stage) << "</td><td>" << num(s) << "</td></tr>";
    h << "</table><h2>Software</h2><table>";
    for (const auto& [name, v] : d.versions)
        h << "<tr><th>" << esc(name) << "</th><td>" << esc(v) << "</td></tr>";
    h << "</table>";
    if (!d.scenes.empty()) {
        h << "<h2>Scene files</h2><p>Every figure above can be reproduced: "
             "<code>planecast-import</code> the series, <code>planecast-resample --orientation "
             "lps</code> it to <code>volume.nrrd</code>, then <code>planecast-render --scene "
             "FILE</code> (or <code>planecast-bench</code> for the sweep, steps ";
        if (d.bench_config)
            for (std::size_t i = 0; i < d.bench_config->steps.size(); ++i)
                h << (i ? "," : "") << num(d.bench_config->steps[i]);
        h << " mm). The files are also in the report's <code>scenes/</code> folder.</p>";
        for (const auto& [file, text] : d.scenes)
            h << "<p><b>" << esc(file) << "</b></p><pre>" << esc(text) << "</pre>";
    }
}

}  // namespace

std::string build_html(const ReportData& d) {
    std::ostringstream h;
    page_head(h, d);
    study_summary(h, d);
    series_table(h, d);
    geometry_section(h, d);
    qc_section(h, d);
    montage_section(h, d);
    render_section(h, d);
    bench_section(h, d);
    closing_sections(h, d);
    h << kNotice << "</body></html>\n";
    return h.str();
}

}  // namespace planecast::report::detail
