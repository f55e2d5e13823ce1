// SPDX-License-Identifier: Apache-2.0 — planecast/qc/calcium.hpp: coronary calcium scoring on
// non-contrast cardiac CT (Agatston 1990; volume and mass scores), on the acquired slices as
// stored; the rules are in docs/report.md "Coronary calcium".
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <planecast/core/volume.hpp>
#include <planecast/qc/body_mask.hpp>

namespace planecast::qc {

struct CalciumOptions {
    double threshold_hu = 130.0;  ///< Agatston threshold
    double min_area_mm2 = 1.0;    ///< a slice lesion below this area is noise
    double reference_mm = 3.0;    ///< Agatston's slice thickness: scores scale by increment / 3
    /// Assumed hydroxyapatite calibration for the mass score, mg HA per cm³ per HU (no phantom
    /// calibration is available: the mass is indicative).
    double mass_calibration = 0.8;
    /// Heart region in index space [i0, i1) x [j0, j1) x [k0, k1); unset: the whole volume.
    std::optional<std::array<std::int64_t, 6>> heart_box;
    /// A 3-D component larger than this is bone (ribs, spine, sternum), never a coronary lesion.
    double max_lesion_mm3 = 1500.0;
};

/// One 3-D lesion: slice lesions connected across slices (26-connectivity over ≥ threshold).
struct CalciumLesion {
    double agatston = 0.0, volume_mm3 = 0.0, mass_mg = 0.0;
    double peak_hu = 0.0;
    int slices = 0;
    std::array<double, 3> centroid_index{};  ///< i, j, k
    std::string excluded;  ///< non-empty: why it does not count (outside heart, bone, ...)
};

struct CalciumScore {
    double agatston = 0.0, volume_mm3 = 0.0, mass_mg = 0.0;  ///< counted lesions only
    double increment_mm = 0.0, scale = 1.0;  ///< slice increment and increment / 3 mm
    std::vector<CalciumLesion> lesions;      ///< counted and excluded, by descending Agatston
};

/// Density weight from a slice lesion's peak: 130–199 → 1, 200–299 → 2, 300–399 → 3, ≥ 400 → 4.
int agatston_weight(double peak_hu) noexcept;

/// The heart region on the acquired slices, as CalciumOptions::heart_box: the body's bounding box
/// (over all slices), its middle 60 % left-right and 20-75 % of its anterior-posterior depth, all
/// slices. Ribs lie lateral, the sternum anterior and the spine posterior of it; a mask with no
/// body voxel gives the whole volume.
std::array<std::int64_t, 6> heart_region(const core::Volume& v, const BodyMask& mask);

/// The contrast level decide_calcium() reads (CalciumInputs::blood_pool_hu): the 90th percentile
/// HU of the heart region's voxels in [-30, 600] HU (every second voxel); nullopt below 100.
std::optional<double> blood_pool_hu(const core::Volume& v, const std::array<std::int64_t, 6>& box);

/// Scores `v` (HU; i, j in-plane, k across the acquired slices, spacing[2] the increment).
CalciumScore score_calcium(const core::Volume& v, const CalciumOptions& options = {});

/// The scored lesions drawn for the report: the maximum intensity projection of the acquired
/// slices (window -200 … 800 HU, grey), the heart region (cyan rectangle), each counted lesion
/// ringed in red and each excluded one marked in yellow at its centroid. 8-bit RGB, one pixel
/// per acquired voxel in-plane.
struct CalciumImage {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgb;
};
CalciumImage draw_calcium(const core::Volume& v, const CalciumScore& score,
                          const CalciumOptions& options = {});

/// Whether a series is scored, and why (one sentence).
struct CalciumInputs {
    std::string modality, body_part, description, contrast_agent;
    std::optional<double> slice_thickness_mm;
    std::optional<double> blood_pool_hu;  ///< blood_pool_hu(): 90th percentile, heart region
};
struct CalciumDecision {
    bool score = false;
    std::string reason;
};
CalciumDecision decide_calcium(const CalciumInputs& in);

}  // namespace planecast::qc
