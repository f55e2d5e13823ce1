// SPDX-License-Identifier: Apache-2.0 — planecast/dicom/report_json.hpp: the scan table and the
// import sidecar as JSON text (de-identified: only SeriesMetadata fields, never patient tags).
#pragma once

#include <string>
#include <vector>

#include <planecast/dicom/series.hpp>

namespace planecast::dicom {

/// {"series":[...], "skipped":[{"file","reason"}], "notes":[...]} for planecast-scan --json.
/// Each series has "importable"; a non-importable one also "reason" (and, for colour images
/// and documents, "instance_files").
std::string scan_json(const std::vector<SeriesInfo>& series, const ScanReport& report);
/// The sidecar written beside an imported volume: geometry, metadata and warnings.
std::string sidecar_json(const ImportedSeries& imported);
/// Warnings for a person (issue 13): one line per kind, in first-seen order. A kind seen once
/// is "kind: message"; a kind seen N > 1 times is one line with the count, the range of the
/// values (the steps, for spacing warnings) and of the positions, and the first message. The
/// JSON outputs keep every instance.
std::vector<std::string> warning_lines(const std::vector<Warning>& warnings);
/// One human-readable table row per series (planecast-scan without --json).
std::string scan_table(const std::vector<SeriesInfo>& series, const ScanReport& report);

}  // namespace planecast::dicom
