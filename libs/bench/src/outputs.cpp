// SPDX-License-Identifier: Apache-2.0 — libs/bench/src/outputs.cpp: results.csv, results.json and
// the gnuplot plots (error against time, time against step, difference heat maps).
#include "outputs.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>

#include <planecast/core/error.hpp>
#include <planecast/core/process.hpp>

namespace planecast::bench::detail {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string num(double v) { return format_number(v); }

std::string threads_tag(int t) { return t == 0 ? "all" : std::to_string(t) + "t"; }
std::string threads_text(int t) { return t == 0 ? "all cores" : std::to_string(t) + " thread(s)"; }

void stats_csv(std::ostringstream& o, const metrics::ErrorStats& e) {
    o << ',' << num(e.rmse) << ',' << num(e.psnr_db) << ',' << num(e.max_abs) << ','
      << num(e.p99_abs) << ',' << num(e.ssim_luma);
}

json time_json(const std::optional<TimeAtError>& t) {
    if (!t) return nullptr;
    return {{"seconds", t->seconds}, {"curve", t->label}, {"at", t->at}};
}

std::string classification_name(const SpeedupTable& t) {
    return t.classification ? render::to_string(*t.classification) : "any";
}

// "0.123 s (plane/most/knots/post, knots)" or "not reached"
std::string time_text(const std::optional<TimeAtError>& x) {
    if (!x) return "not reached";
    char b[32];
    std::snprintf(b, sizeof b, "%.3f", x->seconds);
    return std::string(b) + " s (" + x->label + (x->at.empty() ? "" : " @ " + x->at) + ")";
}

// Runs one gnuplot script in `dir`; outputs go to temporary names and are renamed on success
bool run_gnuplot(const fs::path& dir, const std::string& script,
                 const std::vector<std::string>& outputs) {
    core::ProcessSpec spec;
    spec.argv = {"gnuplot", script};
    spec.cwd = dir;
    spec.stdout_file = dir / (script + ".log");
    spec.time_limit_seconds = 120.0;
    try {
        if (!core::run_process(spec).ok()) return false;
    } catch (const Error&) {
        return false;  // gnuplot vanished from PATH, or the log cannot be written
    }
    std::error_code ec_log;
    fs::remove(dir / (script + ".log"), ec_log);  // kept only when gnuplot failed
    for (const std::string& o : outputs) {
        std::error_code ec;
        const fs::path tmp = dir / (".tmp-" + o);
        if (!fs::exists(tmp, ec) || fs::file_size(tmp, ec) == 0) return false;
        fs::rename(tmp, dir / o, ec);
        if (ec) return false;
    }
    return true;
}

// Line style of a curve: colour by sampler and family, point type by stride (filled for
// stride 1), dashed when pre-classified, dotted when pre-integrated; knot-exact points are
// one-point curves drawn as large diamonds
std::string style(const std::string& label) {
    static const char* colours[] = {"#1b9e77", "#d95f02", "#7570b3", "#e7298a",
                                    "#66a61e", "#e6ab02", "#a6761d", "#666666"};
    std::vector<std::string> parts;
    for (std::size_t at = 0, next; at <= label.size(); at = next + 1) {
        next = label.find('/', at);
        if (next == std::string::npos) next = label.size();
        parts.push_back(label.substr(at, next - at));
    }
    const std::string cls = parts.back();
    std::string key = parts.front(), stride = "s1";
    bool knots = false;
    for (std::size_t i = 1; i + 1 < parts.size(); ++i) {
        if (parts[i] == "knots")
            knots = true;
        else if (parts[i].size() > 1 && parts[i][0] == 's' && std::isdigit(parts[i][1]))
            stride = parts[i];
        else
            key += "/" + parts[i];
    }
    static const char* known[] = {
        "trilinear",    "plane/most",         "plane-paper/most",      "plane-crossings/most",
        "plane/fewest", "plane-paper/fewest", "plane-crossings/fewest"};
    std::size_t idx = 7;
    for (std::size_t i = 0; i < std::size(known); ++i)
        if (key == known[i]) idx = i;
    if (idx == 7) idx = 7 - (fnv1a(key) % 2);   // x, y, z families share the last colours
    const char* pts[] = {"7", "5", "9", "11"};  // stride 1, 2, 4, 8+: circle, square, triangle, ...
    const int si = stride == "s1" ? 0 : stride == "s2" ? 1 : stride == "s4" ? 2 : 3;
    const std::string dt = cls == "post" ? "1" : cls == "pre" ? "2" : "3";
    return std::string("lw 1.5 ps ") + (knots ? "1.6" : "0.9") + " lc rgb '" + colours[idx] +
           "' dt " + dt + " pt " + (knots ? "13" : pts[si]);
}

// Both terminals from one script: PNG first, then the same plot as SVG
std::string terminals(const std::string& stem, int w, int h, const std::string& plot) {
    std::ostringstream o;
    o << "set terminal pngcairo size " << w << "," << h << " font 'DejaVu Sans,10'\n"
      << "set output '.tmp-" << stem << ".png'\n"
      << plot << "set output\n"
      << "set terminal svg size " << w << "," << h << " dynamic font 'DejaVu Sans,10'\n"
      << "set output '.tmp-" << stem << ".svg'\n"
      << plot << "set output\n";
    return o.str();
}

}  // namespace

std::string results_csv(const SweepResult& r) {
    std::ostringstream o;
    o << "scene,sampler,plane_family,plane_stride,step_mm,classification,threads,threads_used,"
         "median_s,min_s,"
         "max_s,prepare_s,samples,samples_per_s,rmse,psnr_db,max_abs,p99_abs,ssim_luma,"
         "psnr_db_vs_check_reference,truth_rmse,truth_psnr_db,truth_max_abs,truth_p99_abs,"
         "truth_ssim_luma,cached\n";
    for (const Point& p : r.points) {
        o << r.scene_name << ',' << to_string(p.variant) << ','
          << (is_plane(p.variant) ? render::to_string(p.family) : "-") << ',' << p.plane_stride
          << ',' << p.step_label() << ',' << render::to_string(p.classification) << ',' << p.threads
          << ',' << p.threads_used << ',' << num(p.seconds.median) << ',' << num(p.seconds.min)
          << ',' << num(p.seconds.max) << ',' << num(p.prepare_seconds) << ',' << p.samples << ','
          << num(p.samples_per_second);
        stats_csv(o, p.error);
        o << ',' << num(p.error_check.psnr_db);
        if (p.truth_error)
            stats_csv(o, *p.truth_error);
        else
            o << ",,,,,";
        o << ',' << (p.cached ? 1 : 0) << '\n';
    }
    return o.str();
}

std::string results_md(const SweepResult& r) {
    std::ostringstream o;
    auto fixed = [](double v, int prec) {
        if (std::isinf(v)) return std::string(v > 0 ? "inf" : "-inf");
        char b[64];
        std::snprintf(b, sizeof b, "%.*f", prec, v);
        return std::string(b);
    };
    auto sci = [](double v) {
        char b[64];
        std::snprintf(b, sizeof b, "%.3g", v);
        return std::string(b);
    };
    const ReferenceInfo& ref = r.reference;
    o << "### " << r.scene_name << " (" << r.width << "x" << r.height << ", " << r.volume_voxels
      << " voxels)" << (r.complete ? "" : " — INCOMPLETE") << "\n\n"
      << "Reference: trilinear, post-classified, step " << format_number(ref.step_mm)
      << " mm (float accumulation). Against the check reference at "
      << format_number(ref.check_step_mm) << " mm: PSNR " << fixed(ref.check.psnr_db, 2)
      << " dB, max " << sci(ref.check.max_abs) << ".";
    double shift = 0.0;
    for (const Point& p : r.points)
        if (std::isfinite(p.error.psnr_db) && std::isfinite(p.error_check.psnr_db))
            shift = std::max(shift, std::abs(p.error.psnr_db - p.error_check.psnr_db));
    o << " Largest change of any point's PSNR when the reference step is halved: "
      << fixed(shift, 3) << " dB.";
    if (ref.vs_truth)
        o << " Reference against the analytic " << phantom::to_string(*ref.truth)
          << " truth (grid refined " << ref.truth_refine << "x): RMSE " << sci(ref.vs_truth->rmse)
          << ", PSNR " << fixed(ref.vs_truth->psnr_db, 2) << " dB.";
    o << "\n\n| sampler | step mm | threads | median s (min–max) | Msamples/s | RMSE | PSNR dB | "
         "max | p99 | SSIM | PSNR vs truth |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const Point& p : r.points)
        o << "| " << p.curve_label() << " | " << p.step_label() << " | " << p.threads_used << " | "
          << fixed(p.seconds.median, 3) << " (" << fixed(p.seconds.min, 3) << "–"
          << fixed(p.seconds.max, 3) << ") | " << fixed(p.samples_per_second / 1e6, 1) << " | "
          << sci(p.error.rmse) << " | " << fixed(p.error.psnr_db, 2) << " | "
          << sci(p.error.max_abs) << " | " << sci(p.error.p99_abs) << " | "
          << fixed(p.error.ssim_luma, 4) << " | "
          << (p.truth_error ? fixed(p.truth_error->psnr_db, 2) : std::string("–")) << " |\n";
    if (!r.skipped.empty()) {
        o << "\nConfigurations the renderer refused (skipped):\n\n";
        for (const std::string& n : r.skipped) o << "- " << n << "\n";
    }
    for (const SpeedupTable& t : r.speedup) {
        o << "\nEqual-error speed-up against the " << t.against << " (classification "
          << classification_name(t) << ", " << threads_text(t.threads)
          << "): the fastest plane configuration over the fastest trilinear one at RMSE levels "
             "both reach:\n\n";
        if (t.rows.empty()) {
            o << "no common RMSE level: the curves do not overlap\n";
        } else {
            o << "| RMSE | fastest trilinear s (curve @ step) | fastest plane s (curve @ step) | "
                 "speed-up |\n|---|---|---|---|\n";
            for (const SpeedupRow& row : t.rows)
                o << "| " << sci(row.error) << " | " << time_text(row.trilinear) << " | "
                  << time_text(row.plane) << " | " << fixed(row.speedup, 2) << "x |\n";
        }
        o << "\n8-bit level (max error against the " << t.against << " < 0.5/255): trilinear "
          << time_text(t.eight_bit_trilinear) << "; plane " << time_text(t.eight_bit_plane);
        if (t.eight_bit_trilinear && t.eight_bit_plane)
            o << "; plane/trilinear time " +
                     fixed(t.eight_bit_plane->seconds / t.eight_bit_trilinear->seconds, 2);
        o << ".\n";
    }
    return o.str();
}

std::string results_json(const SweepConfig& c, const SweepResult& r) {
    json j;
    j["scene"] = r.scene_name;
    j["scene_file"] = c.scene.string();
    j["build_id"] = r.build_id;
    j["complete"] = r.complete;
    j["points_computed"] = r.computed;
    j["points_from_cache"] = r.from_cache;
    j["image"] = {{"width", r.width}, {"height", r.height}};
    j["volume_voxels"] = r.volume_voxels;
    json cfg;
    for (const auto v : c.variants) cfg["samplers"].push_back(to_string(v));
    for (const auto f : c.families) cfg["plane_families"].push_back(render::to_string(f));
    cfg["steps_mm"] = c.steps;
    cfg["step_knots"] = c.step_knots;
    cfg["plane_strides"] = c.plane_strides;
    for (const auto cl : c.classifications) cfg["classification"].push_back(render::to_string(cl));
    cfg["threads"] = c.threads;
    cfg["repeat"] = c.repeat;
    cfg["reference_divisor"] = c.reference_divisor;
    j["config"] = cfg;
    const ReferenceInfo& ref = r.reference;
    json rj = {{"sampler", "trilinear"},
               {"classification", "post"},
               {"step_mm", ref.step_mm},
               {"check_step_mm", ref.check_step_mm},
               {"seconds", ref.seconds},
               {"check_seconds", ref.check_seconds},
               {"accumulation", "float (the renderer has no double-precision accumulation)"},
               {"vs_check_reference", to_json(ref.check)}};
    // Acceptance 3: how much any point's PSNR moves when the reference step is halved
    double max_shift = 0.0;
    for (const Point& p : r.points)
        if (std::isfinite(p.error.psnr_db) && std::isfinite(p.error_check.psnr_db))
            max_shift = std::max(max_shift, std::abs(p.error.psnr_db - p.error_check.psnr_db));
    rj["max_point_psnr_shift_db"] = max_shift;
    j["reference"] = rj;
    if (ref.truth) {
        j["truth"] = {{"phantom", phantom::to_string(*ref.truth)},
                      {"refine", ref.truth_refine},
                      {"extent", ref.truth_extent},
                      {"reference_vs_truth", to_json(*ref.vs_truth)}};
    }
    j["points"] = json::array();
    for (const Point& p : r.points) {
        json pj = to_json(p);
        pj["cached"] = p.cached;
        j["points"].push_back(pj);
    }
    j["equal_error_speedup"] = json::array();
    for (const SpeedupTable& t : r.speedup) {
        json tj = {{"classification", classification_name(t)},
                   {"against", t.against},
                   {"threads", t.threads},
                   {"metric", "rmse"},
                   {"eight_bit_max_error", kEightBitMaxError},
                   {"eight_bit_trilinear", time_json(t.eight_bit_trilinear)},
                   {"eight_bit_plane", time_json(t.eight_bit_plane)}};
        std::string fastest = "neither sampler reaches it";
        if (t.eight_bit_trilinear && t.eight_bit_plane)
            fastest = t.eight_bit_plane->seconds < t.eight_bit_trilinear->seconds
                          ? t.eight_bit_plane->label
                          : t.eight_bit_trilinear->label;
        else if (t.eight_bit_trilinear)
            fastest = t.eight_bit_trilinear->label;
        else if (t.eight_bit_plane)
            fastest = t.eight_bit_plane->label;
        tj["eight_bit_fastest"] = fastest;
        tj["rows"] = json::array();
        for (const SpeedupRow& row : t.rows)
            tj["rows"].push_back({{"rmse", row.error},
                                  {"trilinear", time_json(row.trilinear)},
                                  {"plane", time_json(row.plane)},
                                  {"speedup", row.speedup}});
        j["equal_error_speedup"].push_back(tj);
    }
    j["skipped"] = r.skipped;
    j["outputs"] = json::array();
    for (const auto& o : r.outputs) j["outputs"].push_back(o.generic_string());
    return j.dump(1) + "\n";
}

bool gnuplot_available() { return core::find_executable("gnuplot").has_value(); }

namespace {

// The files written under plots/, in order; each gnuplot script renders a PNG and an SVG
// when gnuplot is on the PATH
struct PlotFiles {
    fs::path dir;
    bool have_gnuplot = false;
    std::vector<fs::path> written;

    void add(const std::string& name) { written.push_back(fs::path("plots") / name); }
    void plot(const std::string& stem, int w, int h, const std::string& script) {
        write_text(dir / (stem + ".gp"), terminals(stem, w, h, script));
        const bool ok =
            have_gnuplot && run_gnuplot(dir, stem + ".gp", {stem + ".png", stem + ".svg"});
        add(stem + ".gp");
        if (ok) {
            add(stem + ".png");
            add(stem + ".svg");
        }
    }
};

// The points of one thread count by curve, curves in first-seen order
struct Curves {
    std::vector<std::string> labels;
    std::map<std::string, std::vector<const Point*>> points;
};

Curves curves_of(const SweepResult& r, int threads) {
    Curves out;
    for (const Point& p : r.points) {
        if (p.threads != threads) continue;
        if (!out.points.count(p.curve_label())) out.labels.push_back(p.curve_label());
        out.points[p.curve_label()].push_back(&p);
    }
    return out;
}

// Data: one block per curve (gnuplot "index"), coarse step first
std::string curve_data(const Curves& cv) {
    std::ostringstream d;
    d << "# seconds rmse max_abs step_label step_mm psnr_db\n";
    for (const std::string& l : cv.labels) {
        d << "# " << l << "\n";
        for (const Point* p : cv.points.at(l))
            d << num(p->seconds.median) << ' ' << num(p->error.rmse) << ' ' << num(p->error.max_abs)
              << ' ' << '"' << p->step_label() << '"' << ' '
              << (p->step_mm ? num(*p->step_mm) : "NaN") << ' ' << num(p->error.psnr_db) << "\n";
        d << "\n\n";
    }
    return d.str();
}

// Error against time (RMSE, or max error with the 8-bit visibility line)
void error_vs_time_plot(PlotFiles& files, const Curves& cv, const std::string& dat,
                        const std::string& tag, const std::string& title, bool max_err) {
    const auto& labels = cv.labels;
    const std::string stem = (max_err ? "maxerr_vs_time-" : "error_vs_time-") + tag;
    std::ostringstream p;
    p << "set title '" << (max_err ? "max error" : "RMSE") << " against render time: " << title
      << "'\nset logscale xy\nset grid\nset key outside right top\n"
      << "set xlabel 'median render time (s)'\nset ylabel '"
      << (max_err ? "max |error| (linear RGB)" : "RMSE (linear RGB)") << " vs reference'\nplot ";
    const int col = max_err ? 3 : 2;
    for (std::size_t i = 0; i < labels.size(); ++i)
        p << "'" << dat << "' index " << i << " using 1:" << col << " with linespoints "
          << style(labels[i]) << " title '" << labels[i] << "', '' index " << i
          << " using 1:" << col
          << ":4 with labels offset char 0.6,0.6 font ',7' tc 'black' notitle, ";
    if (max_err) p << kEightBitMaxError << " with lines dt 2 lc 'black' title '8-bit: 0.5/255'";
    std::string plot = p.str();
    if (!max_err) plot.resize(plot.size() - 2);
    plot += "\n";
    files.plot(stem, 1000, 650, plot);
}

// Time against step (regular-step configurations only)
void time_vs_step_plot(PlotFiles& files, const Curves& cv, const std::string& dat,
                       const std::string& tag, const std::string& title) {
    const auto& labels = cv.labels;
    const std::string stem = "time_vs_step-" + tag;
    std::ostringstream p;
    p << "set title 'render time against step: " << title
      << "'\nset logscale xy\nset grid\nset key outside right top\n"
      << "set xlabel 'step (mm)'\nset ylabel 'median render time (s)'\nplot ";
    bool any = false;
    for (std::size_t i = 0; i < labels.size(); ++i) {
        if (!cv.points.at(labels[i]).front()->step_mm) continue;
        p << (any ? ", " : "") << "'" << dat << "' index " << i << " using 5:1 with linespoints "
          << style(labels[i]) << " title '" << labels[i] << "'";
        any = true;
    }
    p << "\n";
    if (any) files.plot(stem, 1000, 650, p.str());
}

// Difference heat maps on one common colour scale: the largest 99.9th percentile of the
// maps (a few edge pixels would otherwise make every map black); larger errors saturate
std::pair<double, std::vector<std::pair<const HeatMap*, FloatImage>>> heat_map_scale(
    const std::vector<HeatMap>& heat_maps) {
    double vmax = 0.0;
    std::vector<std::pair<const HeatMap*, FloatImage>> maps;
    for (const HeatMap& h : heat_maps)
        if (auto im = read_float_image(h.data); im && im->channels == 1) {
            std::vector<float> sorted = im->data;
            const std::size_t k = std::min(sorted.size() - 1, sorted.size() * 999 / 1000);
            std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(k),
                             sorted.end());
            vmax = std::max(vmax, static_cast<double>(sorted[k]));
            maps.emplace_back(&h, std::move(*im));
        }
    if (!(vmax > 0.0)) vmax = 1e-6;
    return {vmax, std::move(maps)};
}

// One heat map: the raw float data and the gnuplot script that draws it on the scale vmax
void heat_map_plot(PlotFiles& files, const std::string& scene_name, const HeatMap& heat,
                   const FloatImage& im, double vmax) {
    const fs::path& dir = files.dir;
    const std::string stem = heat.file_stem;
    const std::string raw = stem + ".f32";
    write_text(dir / raw, std::string_view(reinterpret_cast<const char*>(im.data.data()),
                                           im.data.size() * sizeof(float)));
    files.add(raw);
    std::ostringstream p;
    p << "set title \"" << scene_name << ": |" << heat.label
      << " - reference|\\nmax over RGB; the scale saturates at the largest 99.9th "
         "percentile of all maps\"\nunset key\nset size ratio -1\nset xrange [-0.5:"
      << im.width - 0.5 << "]\nset yrange [-0.5:" << im.height - 0.5
      << "]\nunset xtics\nunset ytics\n"
      << "set palette defined (0 '#000004', 1 '#3b0f70', 2 '#8c2981', 3 '#de4968', "
         "4 '#fe9f6d', 5 '#fcfdbf')\nset cbrange [0:"
      << num(vmax) << "]\nset cblabel 'absolute error (linear RGB)'\n"
      << "plot '" << raw << "' binary array=(" << im.width << "," << im.height
      << ") format='%float' flipy with image\n";
    const int w = std::max(760, im.width + 260), hh = std::max(620, im.height + 140);
    files.plot(stem, w, hh, p.str());
}

}  // namespace

std::vector<fs::path> write_plots(const SweepConfig& c, const SweepResult& r,
                                  const std::vector<HeatMap>& heat_maps) {
    PlotFiles files{c.out / "plots", false, {}};
    fs::create_directories(files.dir);
    files.have_gnuplot = gnuplot_available();
    std::vector<int> threads;
    for (const int t : c.threads)
        if (std::find(threads.begin(), threads.end(), t) == threads.end()) threads.push_back(t);

    for (const int t : threads) {
        const Curves cv = curves_of(r, t);
        if (cv.labels.empty()) continue;
        const std::string tag = threads_tag(t);
        const std::string dat = "curves-" + tag + ".dat";
        write_text(files.dir / dat, curve_data(cv));
        files.add(dat);
        const std::string title = r.scene_name + ", " + std::to_string(r.width) + "x" +
                                  std::to_string(r.height) + ", " + threads_text(t);
        for (const bool max_err : {false, true})
            error_vs_time_plot(files, cv, dat, tag, title, max_err);
        time_vs_step_plot(files, cv, dat, tag, title);
    }

    const auto [vmax, maps] = heat_map_scale(heat_maps);
    for (const auto& [h, im] : maps) heat_map_plot(files, r.scene_name, *h, im, vmax);
    return files.written;
}

}  // namespace planecast::bench::detail
