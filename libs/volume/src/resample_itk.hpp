// SPDX-License-Identifier: Apache-2.0 — libs/volume/src/resample_itk.hpp: the ITK resampling entry
// point (B-spline and windowed sinc) behind a planecast-only interface (private header).
#pragma once

#include <planecast/core/volume.hpp>
#include <planecast/volume/resample.hpp>

namespace planecast::volume::detail {

/// Resamples a regular (possibly sheared) float32 volume onto `out` with ITK's
/// ResampleImageFilter and the B-spline (order 3) or windowed-sinc interpolator; samples outside
/// the input buffer are `pad`. Runs on `threads` ITK work units. Returns float32.
core::Volume itk_resample(const core::Volume& in, const core::Geometry& out,
                          Interpolator interpolator, double pad, int threads);

}  // namespace planecast::volume::detail
