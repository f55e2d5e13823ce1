// SPDX-License-Identifier: Apache-2.0 — planecast/qc/image_quality.hpp: per-series CT image
// quality (AAPM TG-233 noise, noise power spectrum and HU accuracy; MRIQC's per-scan metric
// convention): automatically placed regions, checks flagged when off, FOV truncation, metal,
// the table's position and a thumbnail with the regions drawn (docs/report.md "Image quality").
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <planecast/core/volume.hpp>
#include <planecast/qc/body_mask.hpp>

namespace planecast::qc {

/// A square region on one axial plane: what it measures and its statistics (HU).
struct Roi {
    std::string name;                              ///< "air", "brain", "fat"
    std::int64_t i0 = 0, j0 = 0, k = 0, size = 0;  ///< index space, size x size voxels
    double mean = 0.0, sd = 0.0;
    std::int64_t voxels = 0;
    double clipped_fraction = 0.0;  ///< voxels at the volume's minimum (e.g. -1024 clip)
};

/// An HU accuracy check: the region's mean against a stated range.
struct HuCheck {
    std::string name;
    double measured = 0.0, low = 0.0, high = 0.0;
    bool ok = true;
};

struct ImageQuality {
    std::vector<Roi> rois;
    std::vector<HuCheck> checks;
    /// Radially averaged 2-D NPS of the tissue region (TG-233): peak and mean frequency.
    std::optional<double> nps_peak_per_mm, nps_mean_per_mm;
    std::string nps_region;            ///< which region (name) and how many planes
    double truncation_fraction = 0.0;  ///< of the FOV rim band covered by the body
    bool truncated = false;
    double metal_mm3 = 0.0;  ///< body voxels above metal_hu
    bool metal = false;
    std::optional<double> table_y_mm;    ///< LPS y of the removed structure's densest row
    std::optional<double> table_gap_mm;  ///< from the body's posterior edge to it
    std::vector<std::string> notes;
    /// Middle axial plane, windowed, ≤ 256 pixels, regions and body outline drawn (RGB8).
    int thumb_width = 0, thumb_height = 0;
    std::vector<std::uint8_t> thumb_rgb;
};

struct QualityOptions {
    bool head = true;          ///< head: brain region; otherwise fat (chest / body)
    double metal_hu = 3000.0;  ///< above dense cortical bone
    double metal_min_mm3 = 50.0;
    double roi_mm = 16.0;  ///< region side (≥ 32 pixels at 0.5 mm: a 32 x 32 NPS patch)
};

/// Measures a gridded CT volume (HU, axial k planes) with its body mask.
ImageQuality measure_quality(const core::Volume& v, const BodyMask& mask,
                             const QualityOptions& options = {});

/// The radially averaged NPS of square HU patches (mean removed), in (bin centre /mm, value):
/// exposed for tests. `pixel_mm` is the patches' pixel size.
std::vector<std::pair<double, double>> radial_nps(const std::vector<std::vector<double>>& patches,
                                                  int n, double pixel_mm);

}  // namespace planecast::qc
