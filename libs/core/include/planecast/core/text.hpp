// SPDX-License-Identifier: Apache-2.0 — planecast/core/text.hpp: numbers in the lines people read
// (the grouped warnings of planecast-scan, -import, -resample and the report) and in the option
// lists they type (planecast-bench --steps, planecast-report --bench-steps, the Python module).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace planecast::core {

/// `v` with up to six significant digits (printf "%.6g"): 2.5, 0.333333, 1e+07.
std::string short_number(double v);
/// "lo", or "lo to hi" when they differ, each as short_number().
std::string value_range(double lo, double hi);

/// `text` as a finite number > 0, the whole of it ("0.5", "2e-1"); nullopt for "", "0", "-1",
/// "inf", "nan", "1mm".
std::optional<double> parse_positive(const std::string& text);
/// `values` when each is a finite number > 0; else throws Error{Usage}
/// `FLAG: "V" is not WHAT` for the first that is not (V as std::to_string prints it).
std::vector<double> check_positive(const std::string& flag, const std::vector<double>& values,
                                   const std::string& what);

}  // namespace planecast::core
