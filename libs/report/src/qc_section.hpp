// SPDX-License-Identifier: Apache-2.0 — libs/report/src/qc_section.hpp: the report's quality
// control (issue 30): dose, image quality with its regions' thumbnail, the body mask the renders
// use, and coronary calcium scoring; its HTML section and its report.json object.
#pragma once

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>

#include "report_internal.hpp"
#include <nlohmann/json.hpp>

#include <planecast/dicom/dose.hpp>
#include <planecast/qc/body_mask.hpp>
#include <planecast/qc/calcium.hpp>
#include <planecast/qc/image_quality.hpp>

namespace planecast::report::detail {

struct QcData {
    dicom::DoseSummary dose;
    std::optional<qc::ImageQuality> quality;
    std::string thumb_file, thumb_uri;
    bool masked = false;
    std::int64_t mask_voxels = 0, mask_removed = 0;
    qc::CalciumDecision calcium_decision;
    std::optional<qc::CalciumScore> calcium;
    std::optional<double> blood_pool_hu;
    qc::CalciumImage calcium_image;  ///< the scored lesions drawn (written by qc_gridded)
    std::string calcium_file, calcium_uri;
};

/// Before gridding (CT only): the dose summary (headers + the folder's Radiation Dose SRs of the
/// study) and the calcium decision and score on the acquired slices as stored.
void qc_acquired(const ReportOptions& o, const dicom::SeriesInfo& info,
                 const core::Volume& acquired, ReportData& d);

/// After gridding (CT only): body mask, image quality and its thumbnail (OUT/images/
/// qc-regions.png, and OUT/images/qc-calcium.png when calcium was scored; neither written when
/// `out` is empty).
/// Returns the masked copy the renders use (the input is never written), or nullopt.
std::optional<core::Volume> qc_gridded(const ReportOptions& o, const core::Volume& vol,
                                       const std::filesystem::path& out, ReportData& d);

/// "Quality control" section (nothing when no QC ran).
void qc_section(std::ostream& h, const ReportData& d);
/// report.json's "qc" object (null when no QC ran); de-identified: numbers and fixed words.
nlohmann::ordered_json qc_json(const ReportData& d);

}  // namespace planecast::report::detail
