// SPDX-License-Identifier: Apache-2.0 — libs/volume/src/warning_lines.cpp: the gaps resample()
// filled, as one line when there are several (planecast-resample and the report).
#include <algorithm>
#include <string>
#include <vector>

#include <planecast/core/text.hpp>
#include <planecast/volume/resample.hpp>

namespace planecast::volume {

std::vector<std::string> warning_lines(const std::vector<std::string>& warnings,
                                       const std::vector<SliceGap>& gaps) {
    std::vector<std::string> lines;
    bool grouped = false;
    for (const auto& w : warnings) {
        if (gaps.size() < 2 || w.rfind("gap of ", 0) != 0) {
            lines.push_back(w);
            continue;
        }
        if (grouped) continue;
        grouped = true;
        const auto [lo, hi] = std::minmax_element(
            gaps.begin(), gaps.end(),
            [](const SliceGap& a, const SliceGap& b) { return a.gap_mm < b.gap_mm; });
        lines.push_back(
            std::to_string(gaps.size()) + " gaps of " + core::value_range(lo->gap_mm, hi->gap_mm) +
            " mm between slices " + std::to_string(gaps.front().after_slice) + " and " +
            std::to_string(gaps.back().next_slice) + " (median step " +
            core::short_number(gaps.front().median_mm) + " mm): filled by interpolation");
    }
    return lines;
}

}  // namespace planecast::volume
