// SPDX-License-Identifier: Apache-2.0 — libs/cohort/src/summary.cpp: the group step. One row
// per study from its status.json and the report's report.json sidecar; cohort.html (inline SVG
// plots, no script, nothing fetched), cohort.csv, cohort.json. No path, UID or patient tag.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "cohort_internal.hpp"
#include "qc_columns.hpp"
#include <nlohmann/json.hpp>

#include <planecast/cohort/cohort.hpp>
#include <planecast/core/error.hpp>
#include <planecast/report/html.hpp>

namespace planecast::cohort {

namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

namespace {

struct Row {
    std::string key, status, error, region, modality, orientation, link;
    int exit_code = 0, series_found = 0, files = 0, folders = 0, warnings = 0;
    std::int64_t slices = 0;
    std::map<std::string, int> warning_kinds;
    std::optional<double> seconds, tilt_deg, rmse, psnr, ssim;
    int gaps = 0;
    bool irregular = false;
    detail::QcColumns qc;  ///< issue 30: dose, noise, flags, calcium
};

std::optional<double> opt_number(const json& j, const char* key) {
    if (!j.is_object() || !j.contains(key) || !j[key].is_number()) return std::nullopt;
    return j[key].get<double>();
}

std::string fmt(std::optional<double> v, int digits = 3) {
    if (!v) return "";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*g", digits, *v);
    return buf;
}

Row make_row(const fs::path& out, const Task& t) {
    Row r;
    r.key = t.key;
    r.files = static_cast<int>(t.files.size());
    r.folders = static_cast<int>(t.folders.size());
    const auto s = read_status(out, t.key);
    if (!s) {
        r.status = "pending";
    } else if (s->content_key != t.content_key) {
        r.status = "changed";  // inputs changed since it ran: the next run redoes it
    } else {
        r.status = s->exit_code == 0 ? "ok" : "failed";
        r.exit_code = s->exit_code;
        r.error = s->error;
        r.seconds = s->seconds;
    }
    const fs::path sidecar = out / "studies" / t.key / "report" / "report.json";
    std::error_code ec;
    if (r.status != "pending" && fs::exists(sidecar, ec)) {
        try {
            const json j = json::parse(detail::slurp(sidecar));
            r.region = j.value("region", "");
            r.series_found = j.value("series_found", 0);
            if (j["series"].is_object()) {
                r.modality = j["series"].value("modality", "");
                r.orientation = j["series"].value("orientation", "");
                r.slices = j["series"].value("slices", 0);
            }
            r.tilt_deg = opt_number(j["acquisition"], "tilt_deg");
            if (j["acquisition"].is_object()) {
                r.gaps = j["acquisition"].value("gaps", 0);
                r.irregular = j["acquisition"].value("irregular", false);
            }
            r.rmse = opt_number(j["render_error"], "rmse");
            r.psnr = opt_number(j["render_error"], "psnr_db");
            r.ssim = opt_number(j["render_error"], "ssim");
            r.qc = detail::read_qc_columns(j);
            for (const auto& [kind, n] : j["warning_counts"].items()) {
                r.warning_kinds[kind] = n.get<int>();
                r.warnings += n.get<int>();
            }
        } catch (const json::exception&) {
            r.error += r.error.empty() ? "report.json unreadable" : "; report.json unreadable";
        }
        if (fs::exists(out / "studies" / t.key / "report" / "report.html", ec))
            r.link = "studies/" + t.key + "/report/report.html";
    }
    return r;
}

// SVG plots: axes, ticks and labels drawn by hand (no script, no external font)
constexpr int kW = 420, kH = 260, kL = 56, kR = 12, kT = 14, kB = 44;

std::string svg_open(const std::string& title) {
    std::ostringstream o;
    o << "<figure><svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kW << "\" height=\"" << kH
      << "\" viewBox=\"0 0 " << kW << ' ' << kH << "\" role=\"img\" aria-label=\""
      << report::escape_html(title) << "\">"
      << "<rect x=\"" << kL << "\" y=\"" << kT << "\" width=\"" << kW - kL - kR << "\" height=\""
      << kH - kT - kB << "\" fill=\"#fafafa\" stroke=\"#999\"/>";
    return o.str();
}

std::string svg_close(const std::string& title, const std::string& xlabel,
                      const std::string& ylabel) {
    std::ostringstream o;
    o << "<text x=\"" << (kL + kW - kR) / 2 << "\" y=\"" << kH - 6
      << "\" text-anchor=\"middle\" font-size=\"12\">" << report::escape_html(xlabel)
      << "</text><text x=\"12\" y=\"" << (kT + kH - kB) / 2 << "\" transform=\"rotate(-90 12 "
      << (kT + kH - kB) / 2 << ")\" text-anchor=\"middle\" font-size=\"12\">"
      << report::escape_html(ylabel) << "</text></svg><figcaption>" << report::escape_html(title)
      << "</figcaption></figure>";
    return o.str();
}

std::string tick(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", v);
    return buf;
}

std::string scatter(const std::vector<std::pair<double, double>>& pts, const std::string& title,
                    const std::string& xlabel, const std::string& ylabel) {
    std::ostringstream o;
    o << svg_open(title);
    double xmax = 1.0, ymax = 1e-3;
    for (const auto& [x, y] : pts) xmax = std::max(xmax, x), ymax = std::max(ymax, y);
    xmax *= 1.1;
    ymax *= 1.1;
    const double pw = kW - kL - kR, ph = kH - kT - kB;
    for (int i = 0; i <= 4; ++i) {
        const double fx = kL + pw * i / 4.0, fy = kT + ph * (1.0 - i / 4.0);
        o << "<text x=\"" << fx << "\" y=\"" << kH - kB + 14
          << "\" text-anchor=\"middle\" font-size=\"10\">" << tick(xmax * i / 4.0) << "</text>"
          << "<text x=\"" << kL - 4 << "\" y=\"" << fy + 3
          << "\" text-anchor=\"end\" font-size=\"10\">" << tick(ymax * i / 4.0) << "</text>";
    }
    for (const auto& [x, y] : pts)
        o << "<circle cx=\"" << kL + pw * x / xmax << "\" cy=\"" << kT + ph * (1.0 - y / ymax)
          << "\" r=\"3.5\" fill=\"#1f77b4\" fill-opacity=\"0.7\"/>";
    o << svg_close(title, xlabel, ylabel);
    return o.str();
}

std::string bars(const std::vector<std::pair<std::string, double>>& items, const std::string& title,
                 const std::string& xlabel, const std::string& ylabel) {
    std::ostringstream o;
    o << svg_open(title);
    double ymax = 1.0;
    for (const auto& [label, v] : items) ymax = std::max(ymax, v);
    const double pw = kW - kL - kR, ph = kH - kT - kB;
    const double bw = items.empty() ? pw : pw / static_cast<double>(items.size());
    for (int i = 0; i <= 4; ++i)
        o << "<text x=\"" << kL - 4 << "\" y=\"" << kT + ph * (1.0 - i / 4.0) + 3
          << "\" text-anchor=\"end\" font-size=\"10\">" << tick(ymax * i / 4.0) << "</text>";
    for (std::size_t i = 0; i < items.size(); ++i) {
        const double h = ph * items[i].second / ymax;
        const double x = kL + bw * static_cast<double>(i);
        o << "<rect x=\"" << x + bw * 0.1 << "\" y=\"" << kT + ph - h << "\" width=\"" << bw * 0.8
          << "\" height=\"" << h << "\" fill=\"#ff7f0e\"/><text x=\"" << x + bw / 2 << "\" y=\""
          << kH - kB + 14 << "\" text-anchor=\"middle\" font-size=\"9\">"
          << report::escape_html(items[i].first) << "</text>";
    }
    o << svg_close(title, xlabel, ylabel);
    return o.str();
}

std::string css() {
    return "body{font-family:sans-serif;margin:1.5em;color:#222}table{border-collapse:collapse;"
           "font-size:12px}td,th{border:1px solid #ccc;padding:2px 6px;text-align:left}"
           "th{background:#eee}.ok{color:#070}.failed{color:#b00;font-weight:bold}"
           ".pending,.changed{color:#a60}figure{display:inline-block;margin:0 1em 1em 0}"
           ".notice{background:#fff3cd;border:1px solid #e0c060;padding:6px}";
}

// "kind=n;kind=n" (CSV) or "kind ×n, kind" (HTML) from a row's warning counts
std::string kind_list(const Row& r, bool html) {
    std::string list;
    for (const auto& [k, n] : r.warning_kinds) {
        list.append(list.empty() ? "" : (html ? ", " : ";")).append(k);
        if (!html)
            list.append("=").append(std::to_string(n));
        else if (n > 1)
            list.append(" ×" + std::to_string(n));
    }
    return list;
}

// cohort.csv: one line per study
std::string csv_text(const std::vector<Row>& rows) {
    std::ostringstream csv;
    csv << "key,status,exit_code,error,series_found,region,modality,orientation,slices,tilt_deg,"
           "gaps,irregular,warnings,warning_kinds,rmse_plane_vs_trilinear,psnr_db,ssim,seconds,"
           "files,folders,report"
        << detail::qc_csv_header() << '\n';
    for (const auto& r : rows) {
        csv << r.key << ',' << r.status << ',' << r.exit_code << ',' << detail::csv_field(r.error)
            << ',' << r.series_found << ',' << r.region << ',' << r.modality << ',' << r.orientation
            << ',' << r.slices << ',' << fmt(r.tilt_deg, 4) << ',' << r.gaps << ','
            << (r.irregular ? "yes" : "no") << ',' << r.warnings << ','
            << detail::csv_field(kind_list(r, false)) << ',' << fmt(r.rmse, 6) << ','
            << fmt(r.psnr, 5) << ',' << fmt(r.ssim, 5) << ',' << fmt(r.seconds, 4) << ',' << r.files
            << ',' << r.folders << ',' << r.link << detail::qc_csv_fields(r.qc) << '\n';
    }
    return csv.str();
}

// cohort.json: the totals and the same rows as the CSV
ordered_json summary_json(const std::vector<Row>& rows, const SummaryResult& res,
                          std::size_t ignored) {
    ordered_json j;
    j["format"] = "planecast-cohort-summary/1";
    j["studies"] = res.studies;
    j["ok"] = res.ok;
    j["failed"] = res.failed;
    j["pending"] = res.pending;
    j["ignored_files"] = ignored;
    j["rows"] = ordered_json::array();
    auto num = [](std::optional<double> v) { return v ? ordered_json(*v) : ordered_json(); };
    for (const auto& r : rows) {
        j["rows"].push_back({{"key", r.key},
                             {"status", r.status},
                             {"exit_code", r.exit_code},
                             {"error", r.error},
                             {"series_found", r.series_found},
                             {"region", r.region},
                             {"modality", r.modality},
                             {"orientation", r.orientation},
                             {"slices", r.slices},
                             {"tilt_deg", num(r.tilt_deg)},
                             {"gaps", r.gaps},
                             {"irregular", r.irregular},
                             {"warnings", r.warnings},
                             {"warning_kinds", r.warning_kinds},
                             {"rmse_plane_vs_trilinear", num(r.rmse)},
                             {"psnr_db", num(r.psnr)},
                             {"ssim", num(r.ssim)},
                             {"seconds", num(r.seconds)},
                             {"files", r.files},
                             {"folders", r.folders},
                             {"report", r.link}});
        j["rows"].back()["qc"] = detail::qc_row_json(r.qc);
    }
    return j;
}

// Error distribution: RMSE of the plane render against the trilinear one, 8 bins
std::vector<std::pair<std::string, double>> rmse_histogram(const std::vector<double>& rmses) {
    std::vector<std::pair<std::string, double>> hist;
    if (rmses.empty()) return hist;
    const double lo = *std::min_element(rmses.begin(), rmses.end());
    const double hi = *std::max_element(rmses.begin(), rmses.end());
    const int bins = 8;
    const double w = hi > lo ? (hi - lo) / bins : 1.0;
    std::vector<int> n(bins, 0);
    for (const double v : rmses)
        ++n[static_cast<std::size_t>(std::min(bins - 1, static_cast<int>((v - lo) / w)))];
    for (int b = 0; b < bins; ++b) hist.emplace_back(tick(lo + w * (b + 0.5)), n[b]);
    return hist;
}

// The aggregate plots: time against slices, warning kinds, the RMSE histogram
std::string aggregate_plots(const std::vector<Row>& rows) {
    std::map<std::string, int> kinds;  // studies with at least one warning of a kind
    std::vector<std::pair<double, double>> time_vs_slices;
    std::vector<double> rmses;
    for (const auto& r : rows) {
        for (const auto& [k, n] : r.warning_kinds) kinds[k] += n > 0;
        if (r.status == "ok" && r.seconds && r.slices > 0)
            time_vs_slices.emplace_back(static_cast<double>(r.slices), *r.seconds);
        if (r.rmse) rmses.push_back(*r.rmse);
    }
    const std::vector<std::pair<std::string, double>> kind_bars(kinds.begin(), kinds.end());
    return "<h2>Aggregate</h2>" +
           scatter(time_vs_slices, "Time per study against slices (studies that succeeded)",
                   "slices in the reported series", "seconds (planecast-report)") +
           bars(kind_bars, "Warning counts (studies with each kind)", "warning kind", "studies") +
           bars(rmse_histogram(rmses), "Error distribution: plane vs trilinear render at 0.5 mm",
                "RMSE (bin centre)", "studies");
}

// One study's row of the HTML table, its key linked to its report
std::string html_row(const Row& r) {
    using report::escape_html;
    const std::string kinds = kind_list(r, true);
    std::ostringstream h;
    h << "<tr><td>"
      << (r.link.empty() ? escape_html(r.key)
                         : "<a href=\"" + r.link + "\">" + escape_html(r.key) + "</a>")
      << "</td><td class=\"" << r.status << "\">" << r.status << "</td><td>" << r.exit_code
      << "</td><td>" << r.series_found << "</td><td>" << escape_html(r.region) << "</td><td>"
      << escape_html(r.modality) << (r.orientation.empty() ? "" : " ") << escape_html(r.orientation)
      << "</td><td>" << r.slices << "</td><td>" << fmt(r.tilt_deg) << "</td><td>" << r.gaps
      << (r.irregular ? " (irregular)" : "") << "</td><td>" << r.warnings
      << (kinds.empty() ? "" : ": ") << escape_html(kinds) << "</td><td>" << fmt(r.rmse)
      << "</td><td>" << fmt(r.psnr) << "</td><td>" << fmt(r.ssim) << "</td><td>" << fmt(r.seconds)
      << "</td><td>" << r.files << " / " << r.folders << "</td><td>" << escape_html(r.error)
      << "</td></tr>";
    return h.str();
}

// cohort.html: totals, plots, one row per study with a link to its report
std::string html_page(const std::vector<Row>& rows, const SummaryResult& res, std::size_t ignored) {
    std::ostringstream h;
    h << "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\">"
         "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; "
         "style-src 'unsafe-inline'; img-src data:\"><title>planecast cohort</title><style>"
      << css()
      << "</style></head><body><p class=\"notice\">Research use only — not for "
         "diagnosis. Studies are named by pseudonymous keys; no patient attribute, UID "
         "or input path appears in this page.</p><h1>Cohort summary</h1><p>"
      << res.studies << " studies: " << res.ok << " ok, " << res.failed << " failed, "
      << res.pending << " not run yet (or changed since); " << ignored
      << " files were not DICOM or named no study (listed in plan.json).</p>";
    h << aggregate_plots(rows);
    h << "<h2>Studies</h2><table><tr><th>study</th><th>status</th><th>exit</th><th>series</th>"
         "<th>region</th><th>series reported</th><th>slices</th><th>tilt °</th><th>gaps</th>"
         "<th>warnings</th><th>RMSE plane/tri</th><th>PSNR dB</th><th>SSIM</th><th>s</th>"
         "<th>files / folders</th><th>error</th></tr>";
    for (const auto& r : rows) h << html_row(r);
    std::vector<std::pair<std::string, detail::QcColumns>> qc;
    for (const auto& r : rows) qc.emplace_back(r.key, r.qc);
    h << "</table>" << detail::qc_html(qc);
    h << "<p class=\"notice\">Research use only — not for diagnosis.</p></body></html>\n";
    return h.str();
}

}  // namespace

SummaryResult write_summary(const fs::path& out) {
    const Plan plan = read_plan(out);
    std::vector<Row> rows;
    for (const auto& t : plan.tasks) rows.push_back(make_row(out, t));
    SummaryResult res;
    res.studies = static_cast<int>(rows.size());
    for (const auto& r : rows) {
        res.ok += r.status == "ok";
        res.failed += r.status == "failed";
        res.pending += r.status == "pending" || r.status == "changed";
    }
    detail::write_atomic(out / "cohort.csv", csv_text(rows));
    detail::write_atomic(out / "cohort.json",
                         summary_json(rows, res, plan.ignored.size()).dump(2) + "\n");
    detail::write_atomic(out / "cohort.html", html_page(rows, res, plan.ignored.size()));
    res.outputs = {"cohort.html", "cohort.csv", "cohort.json"};
    return res;
}

}  // namespace planecast::cohort
