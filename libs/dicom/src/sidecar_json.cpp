// SPDX-License-Identifier: Apache-2.0 — libs/dicom/src/sidecar_json.cpp: scan table, scan JSON and
// the import sidecar. Only SeriesMetadata fields are written, so no patient tag can leak (no PHI).
#include <algorithm>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include <planecast/dicom/report_json.hpp>

namespace planecast::dicom {
namespace {

using nlohmann::json;

json vec(const core::Vec3& v) { return json::array({v.x, v.y, v.z}); }

json warning_json(const Warning& w) {
    json j{{"kind", to_string(w.kind)}, {"message", w.message}};
    if (w.value != 0.0) j["value"] = w.value;
    if (w.count != 0) j["count"] = w.count;
    if (w.position) j["position_lps_mm"] = vec(*w.position);
    return j;
}

json warnings_json(const std::vector<Warning>& ws) {
    json a = json::array();
    for (const auto& w : ws) a.push_back(warning_json(w));
    return a;
}

template <class T>
void put(json& j, const char* key, const std::optional<T>& v) {
    if (v) j[key] = *v;
}

json meta_json(const SeriesMetadata& m) {
    json j{{"modality", m.modality},
           {"series_description", m.description},
           {"manufacturer", m.manufacturer},
           {"model", m.model},
           {"convolution_kernel", m.convolution_kernel},
           {"body_part", m.body_part},
           {"sop_class_uid", m.sop_class_uid},
           {"image_type", m.image_type},
           {"photometric", m.photometric},
           {"window_centers", m.window_centers},
           {"window_widths", m.window_widths},
           {"rescale_slope", m.rescale_slope},
           {"rescale_intercept", m.rescale_intercept},
           {"transfer_syntaxes", m.transfer_syntaxes},
           {"bits_allocated", m.bits_allocated},
           {"bits_stored", m.bits_stored},
           {"pixel_representation", m.pixel_representation}};
    if (!m.frame_type.empty()) j["frame_type"] = m.frame_type;
    put(j, "kvp", m.kvp);
    put(j, "slice_thickness_mm", m.slice_thickness_mm);
    put(j, "series_number", m.series_number);
    put(j, "pixel_padding_value", m.pixel_padding_value);
    put(j, "pixel_padding_range_limit", m.pixel_padding_range_limit);
    return j;
}

json geometry_json(const core::Geometry& g) {
    json dir = json::array();
    for (int c = 0; c < 3; ++c) dir.push_back(vec(g.direction.column(c)));
    return {{"extent", g.extent},
            {"spacing_mm", vec(g.spacing)},
            {"origin_lps_mm", vec(g.origin)},
            {"direction_columns_lps", dir}};
}

// One time point as the sidecar and the scan JSON carry it
json time_point_json(const TimePoint& p) {
    json j{{"label", p.label}};
    if (p.time_s) j["time_s"] = *p.time_s;
    if (p.phase_percent) j["phase_percent_rr"] = *p.phase_percent;
    if (p.b_value) j["b_value"] = *p.b_value;
    if (p.gradient) j["gradient"] = vec(*p.gradient);
    return j;
}

json time_points_json(const std::vector<TimePoint>& tps) {
    json a = json::array();
    for (const auto& p : tps) a.push_back(time_point_json(p));
    return a;
}

std::string num(double v, int prec = 4) {
    char b[64];
    std::snprintf(b, sizeof b, "%.*g", prec, v);
    return b;
}

}  // namespace

std::string scan_json(const std::vector<SeriesInfo>& series, const ScanReport& report) {
    json j{{"series", json::array()}, {"skipped", json::array()}, {"notes", json::array()}};
    for (const auto& s : series) {
        json e{{"index", s.index},
               {"series_uid", s.series_uid},
               {"study_uid", s.study_uid},
               {"kind", to_string(s.kind)},
               {"sop_class", s.sop_class_name},
               {"files", s.files},
               {"rows", s.rows},
               {"columns", s.columns},
               {"slices", s.slices.size()},
               {"orientation", s.orientation},
               {"geometry", geometry_json(s.geometry)},
               {"metadata", meta_json(s.meta)},
               {"importable", s.importable()},
               {"warnings", warnings_json(s.warnings)}};
        if (!s.importable()) e["reason"] = s.unsupported;
        if (!s.time_points.empty()) {
            e["time_key"] = s.time_key;
            e["time_points"] = time_points_json(s.time_points);
        }
        if (!s.instance_files.empty()) {
            json files = json::array();
            for (const auto& f : s.instance_files) files.push_back(f.string());
            e["instance_files"] = files;
        }
        j["series"].push_back(std::move(e));
    }
    for (const auto& k : report.skipped)
        j["skipped"].push_back({{"file", k.file.string()}, {"reason", k.reason}});
    j["notes"] = warnings_json(report.notes);
    j["files_seen"] = report.files_seen;
    return j.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
}

std::string sidecar_json(const ImportedSeries& im) {
    json j{{"series_uid", im.series_uid},
           {"orientation", im.orientation},
           {"voxel_type", core::to_string(im.volume.type())},
           {"units", im.meta.modality == "CT" ? "HU" : "rescaled stored value"},
           {"geometry", geometry_json(im.volume.geometry())},
           {"metadata", meta_json(im.meta)},
           {"warnings", warnings_json(im.warnings)},
           {"generator", "planecast-import"}};
    // Every slice's true position: planecast-resample --slice-offsets takes this file too
    json positions = json::array();
    for (const auto& p : im.slice_positions) positions.push_back(vec(p));
    j["slice_positions_lps_mm"] = std::move(positions);
    // Philips MR: which scaling the values carry (display = public rescale, float = private)
    if (!im.philips_scaling.empty()) j["philips_scaling"] = im.philips_scaling;
    // 4-D (issue 31): the time points in the file, their exact times (dcm2niix-style
    // VolumeTiming, s) and the 3-D geometry of each volume
    if (!im.time_points.empty()) {
        j["time_key"] = im.time_key;
        j["time_point"] = im.time_point == kAllTimePoints ? json("all") : json(im.time_point);
        j["time_points"] = time_points_json(im.time_points);
        j["geometry"] = geometry_json(im.time_geometry);
        json timing = json::array();
        for (const auto& p : im.time_points)
            if (p.time_s) timing.push_back(*p.time_s);
        if (timing.size() == im.time_points.size()) j["VolumeTiming"] = timing;
        std::vector<double> b;
        for (const auto& p : im.time_points)
            if (p.b_value) b.push_back(*p.b_value);
        if (b.size() == im.time_points.size()) j["bval"] = b;
    }
    return j.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
}

std::string scan_table(const std::vector<SeriesInfo>& series, const ScanReport& report) {
    std::ostringstream o;
    o << "index  modality  files  size(cols x rows x slices)  spacing(mm)  orientation  "
         "description | transfer syntaxes | warnings\n";
    const auto row = [&](const SeriesInfo& s) {
        if (s.kind != SeriesKind::ImageStack) {
            // Listed, never imported: what it is, which study, and why not
            o << s.index << "  " << (s.meta.modality.empty() ? "?" : s.meta.modality) << "  "
              << s.files << "  "
              << (s.kind == SeriesKind::Documents
                      ? std::string("-")
                      : std::to_string(s.columns) + "x" + std::to_string(s.rows) + "x" +
                            std::to_string(s.geometry.extent[2]))
              << "  -  " << s.orientation << "  \"" << s.meta.description << "\" |";
            for (const auto& ts : s.meta.transfer_syntaxes) o << " " << ts;
            o << " | not importable: " << s.unsupported << " | " << s.sop_class_name << ", "
              << s.files << (s.files == 1 ? " instance" : " instances") << ", SeriesInstanceUID "
              << s.series_uid << ", StudyInstanceUID "
              << (s.study_uid.empty() ? std::string("?") : s.study_uid);
            for (const auto& t : series)
                if (t.kind == SeriesKind::ImageStack && !s.study_uid.empty() &&
                    t.study_uid == s.study_uid) {
                    o << " (the study of series " << t.index << ")";
                    break;
                }
            o << "\n";
            return;
        }
        const auto& g = s.geometry;
        o << s.index << "  " << (s.meta.modality.empty() ? "?" : s.meta.modality) << "  " << s.files
          << "  " << s.columns << "x" << s.rows << "x" << s.slices.size()
          << (s.time_points.empty()
                  ? std::string()
                  : std::string("x").append(std::to_string(s.time_points.size()) + "t"))
          << "  " << num(g.spacing.x) << "x" << num(g.spacing.y) << "x" << num(g.spacing.z) << "  "
          << s.orientation << "  \"" << s.meta.description << "\" |";
        for (const auto& ts : s.meta.transfer_syntaxes) o << " " << ts;
        o << " |";
        if (s.warnings.empty()) o << " none";
        const std::vector<std::string> lines = warning_lines(s.warnings);
        for (std::size_t i = 0; i < lines.size(); ++i) o << (i ? "; " : " ") << lines[i];
        o << "\n";
    };
    // Several studies: the rows grouped under one heading line per study (issue 11)
    std::vector<std::string> studies;
    for (const auto& s : series)
        if (std::find(studies.begin(), studies.end(), s.study_uid) == studies.end())
            studies.push_back(s.study_uid);
    if (studies.size() <= 1) {
        for (const auto& s : series) row(s);
    } else {
        for (const auto& uid : studies) {
            const auto n = std::count_if(series.begin(), series.end(),
                                         [&](const SeriesInfo& s) { return s.study_uid == uid; });
            o << "study " << (uid.empty() ? std::string("(no StudyInstanceUID)") : uid) << ": " << n
              << " series"
              << "\n";
            for (const auto& s : series)
                if (s.study_uid == uid) row(s);
        }
    }
    for (const auto& k : report.skipped) {
        const std::string f = k.file.string();
        // Reasons already naming the file are printed as they are
        o << "skipped " << (k.reason.compare(0, f.size(), f) == 0 ? k.reason : f + ": " + k.reason)
          << "\n";
    }
    return o.str();
}

}  // namespace planecast::dicom
