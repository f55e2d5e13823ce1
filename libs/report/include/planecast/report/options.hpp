// SPDX-License-Identifier: Apache-2.0 — planecast/report/options.hpp: planecast-report's option
// texts checked into ReportOptions fields, and its summary on stdout (docs/report.md). The
// Python module's report() uses the same checks.
#pragma once

#include <string>
#include <vector>

#include <planecast/report/report.hpp>

namespace planecast::report {

/// --region "head", "heart" or "auto"; Error{Usage} naming the flag otherwise.
Region region_option(const std::string& text);

/// --bench-steps "1,0.5,0.25" → mm; Error{Usage} naming the (possibly empty) item that is not a
/// positive finite number.
std::vector<double> parse_bench_steps(const std::string& text);

/// The steps as numbers (the Python module's bench_steps): Error{Usage} naming --bench-steps for
/// one that is not a positive finite number.
std::vector<double> check_bench_steps(const std::vector<double>& mm);

/// planecast-report's summary: the study key and region (never a patient attribute), the files
/// written to `out` (and `dicom_out`), one line per stage timing.
std::string summary_text(const ReportResult& r, const std::string& out,
                         const std::string& dicom_out);

}  // namespace planecast::report
