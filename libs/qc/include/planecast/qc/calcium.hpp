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

/// Scores `v` (HU; i, j in-plane, k across the acquired slices, spacing[2] the increment).
CalciumScore score_calcium(const core::Volume& v, const CalciumOptions& options = {});

/// Whether a series is scored, and why (one sentence).
struct CalciumInputs {
    std::string modality, body_part, description, contrast_agent;
    std::optional<double> slice_thickness_mm;
    std::optional<double> blood_pool_hu;  ///< median HU in the heart region's soft tissue
};
struct CalciumDecision {
    bool score = false;
    std::string reason;
};
CalciumDecision decide_calcium(const CalciumInputs& in);

}  // namespace planecast::qc
