// SPDX-License-Identifier: Apache-2.0 — libs/report/src/sidecar.cpp: report.json, the report's
// machine-readable sidecar (what planecast-cohort's summary reads; SPEC §11). De-identified:
// the pseudonymous key, counts, geometry, warnings and numbers, never a patient attribute.
#include <algorithm>
#include <cmath>
#include <map>

#include "qc_section.hpp"
#include "report_internal.hpp"
#include <nlohmann/json.hpp>

namespace planecast::report::detail {

namespace {

using nlohmann::ordered_json;

// A finite number, or null (PSNR of identical images is +infinity)
ordered_json number(double v) { return std::isfinite(v) ? ordered_json(v) : ordered_json(); }

ordered_json error_json(const metrics::ErrorStats& e) {
    return {{"rmse", number(e.rmse)},
            {"psnr_db", number(e.psnr_db)},
            {"max_abs", number(e.max_abs)},
            {"ssim", number(e.ssim_luma)}};
}

}  // namespace

std::string build_json(const ReportData& d) {
    ordered_json j;
    j["format"] = "planecast-report-sidecar/1";
    j["key"] = d.key;
    j["status"] = d.failure.empty() ? "complete" : "failed";
    j["failure"] = d.failure;
    j["region"] = to_string(d.region.region);
    j["region_tag"] = d.region.tag;

    // Series found, by kind, and the one reported
    ordered_json kinds = ordered_json::object();
    for (const auto& s : d.series) {
        const std::string k = dicom::to_string(s.kind);
        kinds[k] = kinds.value(k, 0) + 1;
    }
    j["series_found"] = d.series.size();
    j["series_by_kind"] = kinds;
    j["files_seen"] = d.scan.files_seen;
    j["files_skipped"] = d.scan.skipped.size();
    if (d.chosen) {
        const auto& s = d.series[*d.chosen];
        j["series"] = {
            {"index", s.index}, {"modality", s.meta.modality}, {"orientation", s.orientation},
            {"rows", s.rows},   {"columns", s.columns},        {"slices", s.slices.size()},
            {"files", s.files}};
    } else {
        j["series"] = nullptr;
    }

    // Acquisition: tilt, gaps, irregular spacing (from resampling)
    if (d.resampled) {
        j["acquisition"] = {{"tilt_deg", number(d.resample.tilt_deg)},
                            {"median_slice_spacing_mm", number(d.resample.median_slice_spacing_mm)},
                            {"irregular", d.resample.irregular},
                            {"gaps", d.resample.gaps.size()}};
    } else {
        j["acquisition"] = nullptr;
    }

    // Every warning (series, import, resampling), deduplicated as on the page
    std::vector<dicom::Warning> all;
    if (d.chosen) all = d.series[*d.chosen].warnings;
    for (const auto& w : d.import_warnings) {
        const bool dup = std::any_of(all.begin(), all.end(), [&](const dicom::Warning& x) {
            return x.kind == w.kind && x.message == w.message;
        });
        if (!dup) all.push_back(w);
    }
    for (const auto& n : d.scan.notes) all.push_back(n);
    ordered_json warnings = ordered_json::array();
    std::map<std::string, int> counts;
    for (const auto& w : all) {
        warnings.push_back({{"kind", dicom::to_string(w.kind)}, {"message", w.message}});
        ++counts[dicom::to_string(w.kind)];
    }
    for (const auto& w : d.resample_warnings) {
        warnings.push_back({{"kind", "Resampling"}, {"message", w}});
        ++counts["Resampling"];
    }
    j["warnings"] = warnings;
    j["warning_counts"] = counts;

    // Plane against trilinear at the report's render step, and the bench points
    j["render_step_mm"] = 0.5;
    j["render_error"] = d.render_error ? error_json(*d.render_error) : ordered_json();
    ordered_json bench = ordered_json::array();
    if (d.bench) {
        for (const auto& p : d.bench->points)
            bench.push_back({{"variant", bench::to_string(p.variant)},
                             {"step_mm", p.step_mm ? ordered_json(*p.step_mm) : ordered_json()},
                             {"seconds", number(p.seconds.median)},
                             {"rmse", number(p.error.rmse)}});
    }
    j["bench"] = bench;
    ordered_json timings = ordered_json::object();
    for (const auto& [stage, s] : d.timings) timings[stage] = number(s);
    j["timings"] = timings;
    j["qc"] = qc_json(d);  // issue 30
    return j.dump(2) + "\n";
}

}  // namespace planecast::report::detail
