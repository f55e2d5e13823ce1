// SPDX-License-Identifier: Apache-2.0 — libs/core/src/statistics.cpp
#include <algorithm>

#include <planecast/core/statistics.hpp>

namespace planecast::core {

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace planecast::core
