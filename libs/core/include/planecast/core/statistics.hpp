// SPDX-License-Identifier: Apache-2.0 — planecast/core/statistics.hpp: small statistics shared
// by the modules (slice steps in the scan, render times in planecast-render and the bench).
#pragma once

#include <vector>

namespace planecast::core {

/// The median of `v`: the middle value, or the mean of the two middle values when the count is
/// even; 0 for an empty vector.
double median(std::vector<double> v);

}  // namespace planecast::core
