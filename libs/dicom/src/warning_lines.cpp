// SPDX-License-Identifier: Apache-2.0 — libs/dicom/src/warning_lines.cpp: repeated warnings of
// one kind as one line with the count and the range (planecast-scan, -import, the report).
#include <algorithm>
#include <string>
#include <vector>

#include <planecast/core/text.hpp>
#include <planecast/dicom/report_json.hpp>

namespace planecast::dicom {
namespace {

using core::short_number;

// Built by append: GCC 12 warns falsely (-Wrestrict) on chains of std::string operator+
std::string fmt(const core::Vec3& p) {
    std::string s(1, '(');
    s.append(short_number(p.x)).append(", ").append(short_number(p.y)).append(", ");
    s.append(short_number(p.z)).append(1, ')');
    return s;
}

std::string group_line(const std::vector<const Warning*>& g) {
    const Warning& first = *g.front();
    std::string line = std::string(to_string(first.kind)) + ": ";
    if (g.size() == 1) return line + first.message;
    line += std::to_string(g.size()) + " times";
    if (first.kind == WarningKind::IrregularSpacing || first.kind == WarningKind::MissingSlice) {
        const auto [lo, hi] = std::minmax_element(
            g.begin(), g.end(),
            [](const Warning* a, const Warning* b) { return a->value < b->value; });
        line += ", steps of " + core::value_range((*lo)->value, (*hi)->value) + " mm";
    }
    if (first.position && g.back()->position)
        line += ", from " + fmt(*first.position) + " to " + fmt(*g.back()->position);
    return line + " (first: " + first.message + ")";
}

}  // namespace

std::vector<std::string> warning_lines(const std::vector<Warning>& warnings) {
    std::vector<std::vector<const Warning*>> groups;
    for (const auto& w : warnings) {
        auto it = std::find_if(groups.begin(), groups.end(),
                               [&](const auto& g) { return g.front()->kind == w.kind; });
        if (it == groups.end())
            groups.push_back({&w});
        else
            it->push_back(&w);
    }
    std::vector<std::string> lines;
    for (const auto& g : groups) lines.push_back(group_line(g));
    return lines;
}

}  // namespace planecast::dicom
