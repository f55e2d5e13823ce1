// SPDX-License-Identifier: Apache-2.0 — libs/report/src/options.cpp: planecast-report's option
// checks and summary (planecast/report/options.hpp).
#include <sstream>

#include <planecast/core/error.hpp>
#include <planecast/core/printf.hpp>
#include <planecast/core/text.hpp>
#include <planecast/report/options.hpp>

namespace planecast::report {

Region region_option(const std::string& text) {
    const auto r = parse_region(text);
    if (!r) throw Error(Errc::Usage, "--region: \"" + text + "\" (head, heart or auto)");
    return *r;
}

std::vector<double> parse_bench_steps(const std::string& text) {
    std::vector<double> out;
    std::stringstream ss(text);
    for (std::string item; std::getline(ss, item, ',');) {
        const auto v = core::parse_positive(item);
        if (!v)
            throw Error(Errc::Usage, "--bench-steps: \"" + item + "\" is not a positive number");
        out.push_back(*v);
    }
    return out;
}

std::vector<double> check_bench_steps(const std::vector<double>& mm) {
    return core::check_positive("--bench-steps", mm, "a positive number");
}

std::string summary_text(const ReportResult& r, const std::string& out,
                         const std::string& dicom_out) {
    std::string s;
    core::appendf(s, "study %s: region %s (%s)\n", r.key.c_str(), to_string(r.region),
                  r.region_explanation.c_str());
    core::appendf(s, "%s: %zu files", out.c_str(), r.outputs.size());
    if (!r.dicom_outputs.empty())
        core::appendf(s, "; %s: %zu DICOM files", dicom_out.c_str(), r.dicom_outputs.size());
    s += "\n";
    for (const auto& [stage, seconds] : r.timings)
        core::appendf(s, "  %-20s %8.3f s\n", stage.c_str(), seconds);
    return s;
}

}  // namespace planecast::report
