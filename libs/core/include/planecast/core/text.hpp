// SPDX-License-Identifier: Apache-2.0 — planecast/core/text.hpp: numbers in the lines people read
// (the grouped warnings of planecast-scan, -import, -resample and the report).
#pragma once

#include <string>

namespace planecast::core {

/// `v` with up to six significant digits (printf "%.6g"): 2.5, 0.333333, 1e+07.
std::string short_number(double v);
/// "lo", or "lo to hi" when they differ, each as short_number().
std::string value_range(double lo, double hi);

}  // namespace planecast::core
