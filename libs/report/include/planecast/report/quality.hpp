// SPDX-License-Identifier: Apache-2.0 — planecast/report/quality.hpp: the report's quality-control
// metrics of one CT series without the report (dose, image quality, body mask, calcium; issue 30):
// what planecast.quality() returns in Python (docs/python.md).
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace planecast::report {

/// The JSON text of report.json's "qc" object, with "key" (pseudonymous), "region" and
/// "series" (scan index) added, for series `series` of `dicom_dir` (default: the one volume
/// source's choice, the CT stack with the most slices). `thumbnail_dir`, when set, receives
/// images/qc-regions.png. Throws Error{Unsupported} for a series that is not CT.
std::string quality_json(const std::filesystem::path& dicom_dir, std::optional<int> series = {},
                         const std::filesystem::path& thumbnail_dir = {}, int threads = 0);

}  // namespace planecast::report
