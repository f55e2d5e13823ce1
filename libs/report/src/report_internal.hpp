// SPDX-License-Identifier: Apache-2.0 — libs/report/src/report_internal.hpp: what the pipeline
// collects for the HTML page, and the page builder.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <planecast/bench/sweep.hpp>
#include <planecast/core/volume.hpp>
#include <planecast/dicom/derived.hpp>
#include <planecast/dicom/series.hpp>
#include <planecast/imageio/image.hpp>
#include <planecast/metrics/metrics.hpp>
#include <planecast/report/report.hpp>
#include <planecast/volume/resample.hpp>

namespace planecast::report::detail {

extern const char* const kPlanecastVersion;
extern const char* const kItkVersion;
extern const char* const kOiioVersion;
extern const char* const kCompiler;

/// One embedded image: its file in the output folder and its data URI.
struct Figure {
    std::string title, file, uri;
    int width = 0, height = 0;
    std::string caption;
};

struct WindowRow {
    std::string name;
    double width = 0.0, level = 0.0;
    std::string source;
};

/// Everything the page shows; filled stage by stage, so a failed stage leaves the rest empty.
struct QcData;  // qc_section.hpp (issue 30)

struct ReportData {
    bool show_phi = false;
    std::string key = "PC-unknown";
    dicom::ScanReport scan;
    std::vector<dicom::SeriesInfo> series;
    std::optional<std::size_t> chosen;
    dicom::SourceStudy source;
    RegionDecision region;
    std::string unit = "HU";    ///< of the voxel values: "HU" for CT, empty otherwise
    std::string modality_note;  ///< non-empty for a series that is not CT (no HU presets)
    std::vector<dicom::Warning> import_warnings;
    std::optional<core::Geometry> input_geometry;
    bool resampled = false;
    volume::ResampleTransform resample;
    std::vector<std::string> resample_warnings;
    std::vector<Figure> montages;
    std::vector<WindowRow> window_rows;
    std::vector<Figure> renders;
    std::vector<imageio::Image> render_images;  ///< RGB8: trilinear, plane, difference
    std::vector<std::pair<std::string, double>> render_seconds;
    std::optional<metrics::ErrorStats> render_error;
    std::optional<bench::SweepConfig> bench_config;
    std::optional<bench::SweepResult> bench;
    std::optional<Figure> bench_plot;
    std::vector<std::pair<std::string, std::string>> scenes;  ///< file, exact JSON text
    std::vector<std::pair<std::string, std::string>> versions;
    std::vector<std::pair<std::string, double>> timings;
    std::string failure;         ///< non-empty: what stopped the pipeline
    std::shared_ptr<QcData> qc;  ///< CT only: dose, image quality, mask, calcium (issue 30)
};

/// The self-contained page (inline CSS, images as data URIs, one inline load-check script).
std::string build_html(const ReportData& d);

/// report.json: the de-identified machine-readable sidecar (key, series, warnings, errors,
/// timings) that planecast-cohort's summary reads.
std::string build_json(const ReportData& d);

}  // namespace planecast::report::detail
