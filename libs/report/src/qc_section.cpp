// SPDX-License-Identifier: Apache-2.0 — libs/report/src/qc_section.cpp: runs the report's quality
// control (dose, image quality, body mask, calcium; issue 30) and writes its section and JSON.
#include "qc_section.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <planecast/imageio/image.hpp>
#include <planecast/report/html.hpp>

namespace planecast::report::detail {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

std::string num(double v, int precision = 4) {
    std::ostringstream o;
    o.precision(precision);
    o << v;
    return o.str();
}

ordered_json jnum(std::optional<double> v) {
    return v && std::isfinite(*v) ? ordered_json(*v) : ordered_json();
}

void dose_row(std::ostream& h, const char* what, const dicom::DoseValue& v) {
    h << "<tr><td>" << what << "</td><td>" << (v.value ? num(*v.value, 6) : "absent") << "</td><td>"
      << escape_html(v.unit) << "</td><td>" << escape_html(v.source.empty() ? "—" : v.source)
      << "</td><td>" << escape_html(v.note) << "</td></tr>";
}
void text_row(std::ostream& h, const char* what, const dicom::DoseText& v) {
    h << "<tr><td>" << what << "</td><td>" << escape_html(v.value.empty() ? "absent" : v.value)
      << "</td><td></td><td>" << escape_html(v.source.empty() ? "—" : v.source) << "</td><td>"
      << escape_html(v.note) << "</td></tr>";
}

ordered_json dose_json(const dicom::DoseValue& v) {
    return {{"value", jnum(v.value)}, {"unit", v.unit}, {"source", v.source}, {"note", v.note}};
}
ordered_json text_json(const dicom::DoseText& v) {
    return {{"value", v.value}, {"source", v.source}, {"note", v.note}};
}

}  // namespace

void qc_acquired(const ReportOptions& o, const dicom::SeriesInfo& info,
                 const core::Volume& acquired, ReportData& d) {
    if (d.unit != "HU") return;
    d.qc = std::make_shared<QcData>();
    QcData& q = *d.qc;
    std::vector<dicom::DoseSr> srs;
    for (const auto& f : dicom::find_dose_srs(o.dicom_dir, info.study_uid)) {
        try {
            srs.push_back(dicom::read_dose_sr(f));
        } catch (const Error&) {
            // not a readable dose report: the summary counts only those read
        }
    }
    q.dose = dicom::summarize_dose(info, srs);
    const auto& meta = info.meta;
    qc::CalciumInputs in{meta.modality,
                         meta.body_part.empty() ? d.source.body_part : meta.body_part,
                         meta.description.empty() ? d.source.series_description : meta.description,
                         meta.contrast_agent,
                         meta.slice_thickness_mm,
                         std::nullopt};
    q.calcium_decision = qc::decide_calcium(in);
    if (!q.calcium_decision.score) return;  // the headers decided: no mask needed
    // A cardiac scan without a contrast agent in its header: the blood pool decides
    const qc::BodyMask m = qc::body_mask(acquired);
    qc::CalciumOptions co;
    co.heart_box = qc::heart_region(acquired, m);
    q.blood_pool_hu = qc::blood_pool_hu(acquired, *co.heart_box);
    in.blood_pool_hu = q.blood_pool_hu;
    q.calcium_decision = qc::decide_calcium(in);
    if (!q.calcium_decision.score) return;
    q.calcium = qc::score_calcium(acquired, co);
    q.calcium_image = qc::draw_calcium(acquired, *q.calcium, co);
}

namespace {
void write_png(const fs::path& out, const std::string& name, int w, int h,
               const std::vector<std::uint8_t>& rgb, std::string& file, std::string& uri) {
    imageio::Image im = imageio::Image::make(w, h, 3, imageio::PixelType::U8);
    im.u8 = rgb;
    fs::create_directories(out / "images");
    file = "images/" + name;
    imageio::write_image(out / file, im);
    uri = data_uri("image/png", read_bytes(out / file));
}
}  // namespace

std::optional<core::Volume> qc_gridded(const ReportOptions& o, const core::Volume& vol,
                                       const fs::path& out, ReportData& d) {
    if (!d.qc) return std::nullopt;
    QcData& q = *d.qc;
    const qc::BodyMask m = qc::body_mask(vol);
    q.mask_voxels = m.voxels;
    q.mask_removed = m.removed_voxels;
    qc::QualityOptions qo;
    qo.head = d.region.region == Region::Head;
    q.quality = qc::measure_quality(vol, m, qo);
    const auto& t = *q.quality;
    if (t.thumb_width > 0 && !out.empty())
        write_png(out, "qc-regions.png", t.thumb_width, t.thumb_height, t.thumb_rgb, q.thumb_file,
                  q.thumb_uri);
    if (q.calcium_image.width > 0 && !out.empty())
        write_png(out, "qc-calcium.png", q.calcium_image.width, q.calcium_image.height,
                  q.calcium_image.rgb, q.calcium_file, q.calcium_uri);
    if (!o.body_mask) return std::nullopt;
    q.masked = true;
    return qc::masked_copy(vol, m);
}

void qc_section(std::ostream& h, const ReportData& d) {
    if (!d.qc) return;
    const QcData& q = *d.qc;
    h << "<h2>Quality control</h2><h3>Dose</h3><p>From the series' headers";
    h << (q.dose.dose_sr_files ? " and " + std::to_string(q.dose.dose_sr_files) +
                                     " Radiation Dose SR(s) of the study (the SR wins)"
                               : " (no Radiation Dose SR in the folder)")
      << ". Absent values are never estimated.</p><table><tr><th>quantity</th><th>value</th>"
         "<th>unit</th><th>source</th><th>note</th></tr>";
    dose_row(h, "CTDIvol", q.dose.ctdivol);
    dose_row(h, "DLP (this acquisition)", q.dose.dlp);
    dose_row(h, "DLP (study total)", q.dose.dlp_total);
    text_row(h, "CTDI phantom", q.dose.phantom);
    dose_row(h, "kVp", q.dose.kvp);
    dose_row(h, "exposure", q.dose.mas);
    text_row(h, "exposure modulation", q.dose.modulation);
    dose_row(h, "scan length", q.dose.scan_length);
    dose_row(h, "reconstructed range", q.dose.reconstructed_range);
    h << "</table>";
    for (const auto& n : q.dose.notes) h << "<p class=\"note\">" << escape_html(n) << "</p>";
    if (q.quality) {
        const auto& t = *q.quality;
        h << "<h3>Image quality</h3><table><tr><th>region</th><th>mean HU</th><th>SD HU "
             "(noise)</th><th>voxels</th><th>clipped</th></tr>";
        for (const auto& r : t.rois)
            h << "<tr><td>" << escape_html(r.name) << "</td><td>" << num(r.mean) << "</td><td>"
              << num(r.sd) << "</td><td>" << r.voxels << "</td><td>"
              << num(100.0 * r.clipped_fraction, 3) << " %</td></tr>";
        h << "</table><table><tr><th>HU check</th><th>measured</th><th>range</th><th></th></tr>";
        for (const auto& c : t.checks)
            h << "<tr><td>" << escape_html(c.name) << "</td><td>" << num(c.measured) << "</td><td>"
              << num(c.low) << " … " << num(c.high) << "</td><td>"
              << (c.ok ? "ok" : "<b>FLAGGED</b>") << "</td></tr>";
        h << "</table><p>NPS (" << escape_html(t.nps_region.empty() ? "no region" : t.nps_region)
          << "): peak " << (t.nps_peak_per_mm ? num(*t.nps_peak_per_mm, 3) : "—") << " /mm, mean "
          << (t.nps_mean_per_mm ? num(*t.nps_mean_per_mm, 3) : "—")
          << " /mm. FOV truncation: " << (t.truncated ? "<b>FLAGGED</b>" : "no") << " ("
          << num(100.0 * t.truncation_fraction, 3)
          << " % of the rim band). Metal: " << (t.metal ? "<b>present</b>" : "none") << " ("
          << num(t.metal_mm3) << " mm³ > 3000 HU)"
          << ". Table: "
          << (t.table_y_mm ? "y = " + num(*t.table_y_mm) + " mm (LPS), " +
                                 num(t.table_gap_mm.value_or(0.0)) + " mm behind the body"
                           : std::string("not in the field of view"))
          << ".</p>";
        for (const auto& n : t.notes) h << "<p class=\"note\">" << escape_html(n) << "</p>";
        if (!q.thumb_uri.empty())
            h << "<figure><img src=\"" << q.thumb_uri << "\" alt=\"regions\"><figcaption>regions "
              << "(air yellow, tissue green) and the body outline (red) on the axial plane with "
                 "the most body</figcaption></figure>";
    }
    h << "<h3>Body mask</h3><p>"
      << (q.masked ? "The volume renders use a masked copy: " + std::to_string(q.mask_removed) +
                         " voxels above −500 HU outside the body (table, headrest) set to −1024 HU."
                   : std::string("Not applied to the renders (body_mask off)."))
      << "</p><h3>Coronary calcium</h3><p>" << escape_html(q.calcium_decision.reason) << "</p>";
    if (q.calcium) {
        const auto& c = *q.calcium;
        h << "<p>Agatston " << num(c.agatston) << ", volume " << num(c.volume_mm3) << " mm³, mass "
          << num(c.mass_mg) << " mg (assumed 0.8 mg HA/cm³ per HU); increment "
          << num(c.increment_mm) << " mm, scale " << num(c.scale) << ".</p><table><tr><th>lesion"
          << "</th><th>Agatston</th><th>volume mm³</th><th>peak HU</th><th>slices</th><th>"
             "excluded</th></tr>";
        for (std::size_t i = 0; i < c.lesions.size() && i < 50; ++i) {
            const auto& l = c.lesions[i];
            h << "<tr><td>" << i + 1 << "</td><td>" << num(l.agatston) << "</td><td>"
              << num(l.volume_mm3) << "</td><td>" << num(l.peak_hu) << "</td><td>" << l.slices
              << "</td><td>" << escape_html(l.excluded) << "</td></tr>";
        }
        h << "</table>";
        if (!q.calcium_uri.empty())
            h << "<figure><img src=\"" << q.calcium_uri << "\" alt=\"calcium lesions\">"
              << "<figcaption>scored lesions on the maximum intensity projection of the acquired "
                 "slices: counted lesions ringed red, excluded ones (bone, outside the heart "
                 "region) marked yellow, the heart region cyan</figcaption></figure>";
    }
}

ordered_json qc_json(const ReportData& d) {
    if (!d.qc) return ordered_json();
    const QcData& q = *d.qc;
    ordered_json dose = {{"ctdivol", dose_json(q.dose.ctdivol)},
                         {"dlp", dose_json(q.dose.dlp)},
                         {"dlp_total", dose_json(q.dose.dlp_total)},
                         {"phantom", text_json(q.dose.phantom)},
                         {"kvp", dose_json(q.dose.kvp)},
                         {"mas", dose_json(q.dose.mas)},
                         {"modulation", text_json(q.dose.modulation)},
                         {"scan_length", dose_json(q.dose.scan_length)},
                         {"reconstructed_range", dose_json(q.dose.reconstructed_range)},
                         {"dose_sr_files", q.dose.dose_sr_files},
                         {"notes", q.dose.notes}};
    ordered_json j = {{"dose", dose}};
    if (q.quality) {
        const auto& t = *q.quality;
        ordered_json rois = ordered_json::array(), checks = ordered_json::array();
        for (const auto& r : t.rois)
            rois.push_back({{"name", r.name},
                            {"mean_hu", r.mean},
                            {"sd_hu", r.sd},
                            {"voxels", r.voxels},
                            {"clipped_fraction", r.clipped_fraction}});
        for (const auto& c : t.checks)
            checks.push_back({{"name", c.name},
                              {"measured", c.measured},
                              {"low", c.low},
                              {"high", c.high},
                              {"ok", c.ok}});
        j["quality"] = {{"rois", rois},
                        {"hu_checks", checks},
                        {"nps_peak_per_mm", jnum(t.nps_peak_per_mm)},
                        {"nps_mean_per_mm", jnum(t.nps_mean_per_mm)},
                        {"truncated", t.truncated},
                        {"truncation_fraction", t.truncation_fraction},
                        {"metal", t.metal},
                        {"metal_mm3", t.metal_mm3},
                        {"table_y_mm", jnum(t.table_y_mm)},
                        {"table_gap_mm", jnum(t.table_gap_mm)},
                        {"notes", t.notes},
                        {"thumbnail", q.thumb_file}};
    } else {
        j["quality"] = nullptr;
    }
    j["body_mask"] = {{"applied", q.masked}, {"removed_voxels", q.mask_removed}};
    ordered_json ca = {{"scored", q.calcium_decision.score},
                       {"reason", q.calcium_decision.reason},
                       {"blood_pool_hu", jnum(q.blood_pool_hu)}};
    if (q.calcium) {
        ca["agatston"] = q.calcium->agatston;
        ca["volume_mm3"] = q.calcium->volume_mm3;
        ca["mass_mg"] = q.calcium->mass_mg;
        ca["mass_calibration_mg_per_cm3_hu"] = 0.8;
        ca["lesions"] = q.calcium->lesions.size();
        ca["image"] = q.calcium_file;
    }
    j["calcium"] = ca;
    return j;
}

}  // namespace planecast::report::detail
