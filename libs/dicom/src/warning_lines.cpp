// SPDX-License-Identifier: Apache-2.0 — libs/dicom/src/warning_lines.cpp: repeated warnings of
// one kind as one line with the count and the range (planecast-scan, -import, the report).
#include <string>
#include <vector>

#include <planecast/core/group.hpp>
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
    if (first.kind == WarningKind::IrregularSpacing || first.kind == WarningKind::MissingSlice)
        line += ", steps of " + core::value_range_of(g, [](const Warning* w) { return w->value; }) +
                " mm";
    if (first.position && g.back()->position)
        line += ", from " + fmt(*first.position) + " to " + fmt(*g.back()->position);
    return line + " (first: " + first.message + ")";
}

}  // namespace

std::vector<std::string> warning_lines(const std::vector<Warning>& warnings) {
    std::vector<std::string> lines;
    for (const auto& g : core::group_in_order(warnings, [](const Warning& w) { return w.kind; }))
        lines.push_back(group_line(g));
    return lines;
}

}  // namespace planecast::dicom
