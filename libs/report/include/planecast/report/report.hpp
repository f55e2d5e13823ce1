// SPDX-License-Identifier: Apache-2.0 — planecast/report/report.hpp: one call from a DICOM folder
// to a self-contained, de-identified HTML (and PDF, DICOM) study report (docs/report.md).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace planecast::report {

/// Which window and transfer-function presets the report shows.
enum class Region { Auto, Head, Heart };
std::optional<Region> parse_region(std::string_view name) noexcept;  ///< "auto", "head", "heart"
const char* to_string(Region r) noexcept;

/// The series' own tags region `auto` looks at, in the order they are tried.
struct RegionTags {
    std::string body_part, series_description, study_description, protocol_name;
};
/// The region chosen and why: `tag` is the DICOM keyword that decided (empty when none did).
struct RegionDecision {
    Region region = Region::Head;
    std::string tag, value;
    std::string explanation;  ///< one sentence, e.g. "BodyPartExamined \"CHEST\" names ..."
};
/// BodyPartExamined, then SeriesDescription, StudyDescription, ProtocolName: the first that
/// names head anatomy (head, brain, skull, ...) or heart/chest anatomy (heart, cardiac, coronary,
/// chest, thorax, lung, ...) decides. None: heart (body presets) unless nothing was found at all
/// (then head), said so in the explanation.
RegionDecision decide_region(const RegionTags& tags);

struct ReportOptions {
    std::filesystem::path dicom_dir;
    std::filesystem::path out_dir;                   ///< written atomically (core::AtomicDirectory)
    std::optional<std::filesystem::path> dicom_out;  ///< SC + Encapsulated PDF, atomically
    Region region = Region::Auto;
    std::optional<int> series;  ///< scan index of the series to report; default: the largest CT
    /// The study to report when the folder holds several: its pseudonymous key (PC-...) or its
    /// StudyInstanceUID. A report covers exactly one study; several and none chosen is refused.
    std::string study;
    bool pdf = false;       ///< report.pdf through headless Chromium (implied by dicom_out)
    bool show_phi = false;  ///< print the patient identity and copy it into DICOM outputs
    /// DICOM outputs de-identified by the PS3.15 Basic Profile (dicom::DerivedOptions::deidentify)
    bool deidentify = false;
    /// Write into an existing non-empty folder that is not a previous report of the same kind:
    /// files of the same names are replaced, every other file is kept.
    bool force = false;
    int render_size = 256;   ///< volume renders: width = height (pixels)
    int montage_planes = 9;  ///< planes per window montage
    bool bench = true;       ///< run the accuracy/time sweep (planecast::bench)
    int bench_size = 128;    ///< bench renders: width = height
    std::vector<double> bench_steps{1.0, 0.5, 0.25};  ///< mm
    int bench_repeat = 3;
    std::string chromium = "chromium";  ///< executable used for the PDF
    int threads = 0;                    ///< 0 = core::default_thread_count()
    /// Renders use a masked copy of the volume without the table and headrest (qc::body_mask,
    /// docs/report.md "Body mask"); false renders the volume as is.
    bool body_mask = true;
};

/// What was written (names relative to the output folders) and what the report says.
struct ReportResult {
    std::string key;  ///< pseudonymous study key (hash of StudyInstanceUID)
    Region region = Region::Head;
    std::string region_explanation;
    std::vector<std::string> outputs;                     ///< in out_dir
    std::vector<std::string> dicom_outputs;               ///< in dicom_out
    std::vector<std::pair<std::string, double>> timings;  ///< stage, seconds
};

/// Runs scan → import → resample → window → render → bench and writes the report. Bad input
/// (empty folder, no image series, a series that cannot be imported or resampled) still commits
/// a complete report that says what was wrong, then throws Error with that problem; any other
/// failure leaves no output at all. Throws Error{Usage} for bad options, Error{Unsupported}
/// when a PDF is asked for and Chromium is missing.
ReportResult make_report(const ReportOptions& options);

}  // namespace planecast::report
