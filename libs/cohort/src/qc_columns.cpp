// SPDX-License-Identifier: Apache-2.0 — libs/cohort/src/qc_columns.cpp: the QC columns of the
// cohort summary and its group report (MRIQC's group report as the convention).
#include "qc_columns.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>

#include <planecast/report/html.hpp>

namespace planecast::cohort::detail {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

std::optional<double> value_of(const json& j) {
    if (j.is_object() && j.contains("value") && j["value"].is_number())
        return j["value"].get<double>();
    return std::nullopt;
}

std::string f(std::optional<double> v) {
    if (!v) return "";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.6g", *v);
    return buf;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

QcColumns read_qc_columns(const json& j) {
    QcColumns c;
    if (!j.contains("qc") || !j["qc"].is_object()) return c;
    const json& q = j["qc"];
    if (q.contains("dose")) {
        const json& d = q["dose"];
        c.ctdivol = value_of(d.value("ctdivol", json()));
        c.dlp = value_of(d.value("dlp", json()));
        c.mas = value_of(d.value("mas", json()));
        c.kvp = value_of(d.value("kvp", json()));
    }
    if (q.contains("quality") && q["quality"].is_object()) {
        const json& t = q["quality"];
        for (const auto& r : t.value("rois", json::array())) {
            const double sd = r.value("sd_hu", 0.0);
            if (r.value("name", "") == "air")
                c.noise_air = sd;
            else
                c.noise_tissue = sd;
        }
        for (const auto& ch : t.value("hu_checks", json::array()))
            c.hu_flags += !ch.value("ok", true);
        if (t.contains("nps_peak_per_mm") && t["nps_peak_per_mm"].is_number())
            c.nps_peak = t["nps_peak_per_mm"].get<double>();
        c.truncated = t.value("truncated", false);
        c.metal = t.value("metal", false);
    }
    if (q.contains("calcium") && q["calcium"].is_object()) {
        c.calcium = q["calcium"].value("scored", false) ? "scored" : "not scored";
        if (q["calcium"].contains("agatston") && q["calcium"]["agatston"].is_number())
            c.agatston = q["calcium"]["agatston"].get<double>();
    }
    return c;
}

std::string qc_csv_header() {
    return ",ctdivol_mgy,dlp_mgycm,mas,kvp,noise_air_hu,noise_tissue_hu,nps_peak_per_mm,"
           "hu_flags,truncated,metal,calcium,agatston";
}

std::string qc_csv_fields(const QcColumns& c) {
    std::ostringstream o;
    o << ',' << f(c.ctdivol) << ',' << f(c.dlp) << ',' << f(c.mas) << ',' << f(c.kvp) << ','
      << f(c.noise_air) << ',' << f(c.noise_tissue) << ',' << f(c.nps_peak) << ',' << c.hu_flags
      << ',' << (c.truncated ? "yes" : "no") << ',' << (c.metal ? "yes" : "no") << ',' << c.calcium
      << ',' << f(c.agatston);
    return o.str();
}

ordered_json qc_row_json(const QcColumns& c) {
    const auto n = [](std::optional<double> v) { return v ? ordered_json(*v) : ordered_json(); };
    return {{"ctdivol_mgy", n(c.ctdivol)},
            {"dlp_mgycm", n(c.dlp)},
            {"mas", n(c.mas)},
            {"kvp", n(c.kvp)},
            {"noise_air_hu", n(c.noise_air)},
            {"noise_tissue_hu", n(c.noise_tissue)},
            {"nps_peak_per_mm", n(c.nps_peak)},
            {"hu_flags", c.hu_flags},
            {"truncated", c.truncated},
            {"metal", c.metal},
            {"calcium", c.calcium},
            {"agatston", n(c.agatston)}};
}

std::string qc_html(const std::vector<std::pair<std::string, QcColumns>>& rows) {
    using report::escape_html;
    struct Metric {
        const char* name;
        std::function<std::optional<double>(const QcColumns&)> get;
    };
    const Metric metrics[] = {
        {"CTDIvol (mGy)", [](const QcColumns& c) { return c.ctdivol; }},
        {"DLP (mGy·cm)", [](const QcColumns& c) { return c.dlp; }},
        {"exposure (mAs)", [](const QcColumns& c) { return c.mas; }},
        {"noise in air (SD HU)", [](const QcColumns& c) { return c.noise_air; }},
        {"noise in tissue (SD HU)", [](const QcColumns& c) { return c.noise_tissue; }},
        {"NPS peak (/mm)", [](const QcColumns& c) { return c.nps_peak; }},
        {"Agatston", [](const QcColumns& c) { return c.agatston; }},
    };
    std::ostringstream h;
    h << "<h2>Quality control</h2><p>Per-study metrics of docs/report.md \"Quality control\"; "
         "outliers lie beyond median ± 3 · 1.4826 · MAD.</p><table><tr><th>metric</th><th>n</th>"
         "<th>min</th><th>median</th><th>max</th><th>distribution</th><th>outliers</th></tr>";
    for (const Metric& m : metrics) {
        std::vector<std::pair<std::string, double>> v;
        for (const auto& [key, c] : rows)
            if (auto x = m.get(c)) v.emplace_back(key, *x);
        if (v.empty()) continue;
        std::vector<double> xs;
        for (const auto& p : v) xs.push_back(p.second);
        const double med = median(xs);
        std::vector<double> dev;
        for (double x : xs) dev.push_back(std::abs(x - med));
        const double mad = 1.4826 * median(dev);
        const auto [lo, hi] = std::minmax_element(xs.begin(), xs.end());
        std::string outliers;
        std::ostringstream svg;
        svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"200\" height=\"16\">";
        for (const auto& [key, x] : v) {
            const bool out = mad > 0 && std::abs(x - med) > 3.0 * mad;
            if (out) outliers += (outliers.empty() ? "" : ", ") + key;
            const double t = *hi > *lo ? (x - *lo) / (*hi - *lo) : 0.5;
            svg << "<circle cx=\"" << 5 + 190 * t << "\" cy=\"8\" r=\"3\" fill=\""
                << (out ? "#c00" : "#36c") << "\"/>";
        }
        svg << "</svg>";
        h << "<tr><td>" << m.name << "</td><td>" << v.size() << "</td><td>" << f(*lo) << "</td><td>"
          << f(med) << "</td><td>" << f(*hi) << "</td><td>" << svg.str() << "</td><td>"
          << escape_html(outliers) << "</td></tr>";
    }
    h << "</table>";
    std::string flagged;
    for (const auto& [key, c] : rows)
        if (c.hu_flags || c.truncated || c.metal)
            flagged += "<li>" + escape_html(key) + ": " +
                       (c.hu_flags ? std::to_string(c.hu_flags) + " HU check(s) off " : "") +
                       (c.truncated ? "FOV truncated " : "") + (c.metal ? "metal" : "") + "</li>";
    h << (flagged.empty() ? "<p>No study flagged.</p>" : "<p>Flagged:</p><ul>" + flagged + "</ul>");
    return h.str();
}

}  // namespace planecast::cohort::detail
