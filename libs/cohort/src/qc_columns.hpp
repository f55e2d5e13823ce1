// SPDX-License-Identifier: Apache-2.0 — libs/cohort/src/qc_columns.hpp: the cohort's quality
// control columns (issue 30) read from each report.json's "qc" object, and the QC group report
// (distributions, outliers named by pseudonymous key) in cohort.html.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace planecast::cohort::detail {

struct QcColumns {
    std::optional<double> ctdivol, dlp, mas, kvp, noise_air, noise_tissue, nps_peak, agatston;
    int hu_flags = 0;  ///< HU checks out of range
    bool truncated = false, metal = false;
    std::string calcium;  ///< "scored", "not scored" or "" (no QC)
};

/// From a report.json sidecar (all absent when it has no "qc").
QcColumns read_qc_columns(const nlohmann::json& sidecar);
/// ",ctdivol_mgy,dlp_mgycm,..." appended to cohort.csv's header, and one row's fields.
std::string qc_csv_header();
std::string qc_csv_fields(const QcColumns& c);
nlohmann::ordered_json qc_row_json(const QcColumns& c);
/// "<h2>Quality control</h2>": per metric n, min, median, max, a strip plot, and the keys of
/// the outliers (beyond median ± 3 · 1.4826 · MAD) and of the flagged studies.
std::string qc_html(const std::vector<std::pair<std::string, QcColumns>>& rows);

}  // namespace planecast::cohort::detail
