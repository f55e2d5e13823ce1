// SPDX-License-Identifier: Apache-2.0 — planecast/qc/body_mask.hpp: the automatic body mask
// (largest connected component above an air threshold, table removed, holes filled) and the
// masked copy a render uses instead of the input (docs/report.md "Body mask").
#pragma once

#include <cstdint>
#include <vector>

#include <planecast/core/volume.hpp>

namespace planecast::qc {

struct BodyMaskOptions {
    double air_threshold_hu = -500.0;  ///< above: not air (foam pads and blankets lie below)
    /// In-plane opening radius (mm): thinner structures (table top, headrest shell, straps)
    /// are cut from the body before the largest component is taken.
    double opening_mm = 1.5;
    /// The body is then grown back geodesically this far (mm) inside the thresholded voxels.
    double regrow_mm = 6.0;
};

/// One byte per voxel (1 = body), in the volume's own index order; axial slices are the k
/// planes (the report's LPS grid).
struct BodyMask {
    std::vector<std::uint8_t> inside;
    std::int64_t voxels = 0;          ///< body voxels
    std::int64_t removed_voxels = 0;  ///< above the threshold but not body (table, headrest ...)
};

BodyMask body_mask(const core::Volume& v, const BodyMaskOptions& options = {});

/// A copy of `v` with every voxel outside the mask set to `outside` (air, -1024 HU); the
/// input is never written.
core::Volume masked_copy(const core::Volume& v, const BodyMask& mask, double outside = -1024.0);

}  // namespace planecast::qc
