// SPDX-License-Identifier: Apache-2.0 — libs/volume/src/warning_lines.cpp: the gaps resample()
// filled, as one line when there are several (planecast-resample and the report).
#include <cstddef>
#include <string>
#include <vector>

#include <planecast/core/group.hpp>
#include <planecast/core/text.hpp>
#include <planecast/volume/resample.hpp>

namespace planecast::volume {

std::vector<std::string> warning_lines(const std::vector<std::string>& warnings,
                                       const std::vector<SliceGap>& gaps) {
    // Several gaps: their warnings are one group (at the first's place), every other line its own
    const auto key = [&](const std::string& w) -> std::ptrdiff_t {
        if (gaps.size() >= 2 && w.rfind("gap of ", 0) == 0) return -1;
        return &w - warnings.data();
    };
    std::vector<std::string> lines;
    for (const auto& g : core::group_in_order(warnings, key)) {
        if (g.size() == 1 && key(*g.front()) >= 0) {
            lines.push_back(*g.front());
            continue;
        }
        lines.push_back(std::to_string(gaps.size()) + " gaps of " +
                        core::value_range_of(gaps, [](const SliceGap& s) { return s.gap_mm; }) +
                        " mm between slices " + std::to_string(gaps.front().after_slice) + " and " +
                        std::to_string(gaps.back().next_slice) + " (median step " +
                        core::short_number(gaps.front().median_mm) +
                        " mm): filled by interpolation");
    }
    return lines;
}

}  // namespace planecast::volume
