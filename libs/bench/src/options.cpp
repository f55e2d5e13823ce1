// SPDX-License-Identifier: Apache-2.0 — libs/bench/src/options.cpp: the sweep's lists from text,
// checked, and planecast-bench's summary (planecast/bench/options.hpp).
#include <cstdlib>
#include <sstream>

#include <planecast/bench/options.hpp>
#include <planecast/core/error.hpp>
#include <planecast/core/printf.hpp>
#include <planecast/core/text.hpp>

namespace planecast::bench {
namespace {

using core::appendf;

template <class T, class Parse>
std::vector<T> parse_list(const std::string& flag, const std::vector<std::string>& items,
                          Parse parse, const char* allowed) {
    std::vector<T> out;
    for (const std::string& item : items) {
        const auto v = parse(item);
        if (!v)
            throw Error(Errc::Usage, flag + ": unknown value \"" + item + "\" (" + allowed + ")");
        out.push_back(*v);
    }
    return out;
}

}  // namespace

std::vector<std::string> split_list(const std::string& text) {
    std::vector<std::string> out;
    std::stringstream ss(text);
    for (std::string item; std::getline(ss, item, ',');)
        if (!item.empty()) out.push_back(item);
    return out;
}

std::vector<Variant> parse_samplers(const std::vector<std::string>& items) {
    return parse_list<Variant>("--samplers", items, parse_variant,
                               "trilinear, plane, plane-paper, plane-crossings");
}

std::vector<render::PlaneFamily> parse_plane_families(const std::vector<std::string>& items) {
    return parse_list<render::PlaneFamily>("--plane-families", items, render::parse_plane_family,
                                           "most, fewest, x, y, z");
}

std::vector<render::Classification> parse_classifications(const std::vector<std::string>& items) {
    return parse_list<render::Classification>("--classification", items,
                                              render::parse_classification,
                                              "a classification the scene format accepts");
}

std::vector<double> parse_steps(const std::vector<std::string>& items, bool& knots) {
    std::vector<double> out;
    for (const std::string& item : items) {
        if (item == "knots") {
            knots = true;
            continue;
        }
        const auto v = core::parse_positive(item);
        if (!v)
            throw Error(Errc::Usage, "--steps: \"" + item +
                                         "\" is neither a positive number of mm nor \"knots\"");
        out.push_back(*v);
    }
    return out;
}

std::vector<int> parse_plane_strides(const std::vector<std::string>& items) {
    std::vector<int> out;
    for (const std::string& item : items) {
        char* end = nullptr;
        const long v = std::strtol(item.c_str(), &end, 10);
        if (end == item.c_str() || *end != '\0' || v < 1 || v > render::kMaxPlaneStride)
            throw Error(Errc::Usage, "--plane-strides: \"" + item + "\" is not a stride in [1, " +
                                         std::to_string(render::kMaxPlaneStride) + "]");
        out.push_back(static_cast<int>(v));
    }
    return out;
}

std::vector<int> parse_threads(const std::vector<std::string>& items) {
    std::vector<int> out;
    for (const std::string& item : items) {
        if (item == "N" || item == "all") {
            out.push_back(0);
            continue;
        }
        char* end = nullptr;
        const long v = std::strtol(item.c_str(), &end, 10);
        if (end == item.c_str() || *end != '\0' || v < 0 || v > 1024)
            throw Error(Errc::Usage, "--threads: \"" + item + "\" is not a count in [0, 1024]");
        out.push_back(static_cast<int>(v));
    }
    return out;
}

std::optional<phantom::Anatomy> parse_truth(const std::string& name) {
    if (name.empty()) return std::nullopt;
    const auto a = phantom::parse_anatomy(name);
    if (!a) throw Error(Errc::Usage, "--truth: unknown phantom \"" + name + "\" (head, heart)");
    return a;
}

std::vector<double> check_steps(const std::vector<double>& mm) {
    return core::check_positive("--steps", mm, "a positive number of mm");
}

std::vector<int> check_threads(const std::vector<int>& threads) {
    for (int t : threads)
        if (t < 0 || t > 1024)
            throw Error(Errc::Usage,
                        "--threads: \"" + std::to_string(t) + "\" is not a count in [0, 1024]");
    return threads;
}

void set_lists(SweepConfig& c, const SweepLists& l) {
    c.variants = parse_samplers(split_list(l.samplers));
    c.families = parse_plane_families(split_list(l.families));
    c.plane_strides = parse_plane_strides(split_list(l.strides));
    c.steps = parse_steps(split_list(l.steps), c.step_knots);
    c.classifications = parse_classifications(split_list(l.classifications));
    c.threads = parse_threads(split_list(l.threads));
    if (const auto a = parse_truth(l.truth)) c.truth = *a;
}

std::string summary_text(const SweepResult& r, const std::string& out) {
    std::string s;
    appendf(s, "%s: %lld points (%lld computed, %lld from cache)%s\n", r.scene_name.c_str(),
            static_cast<long long>(r.points.size()), static_cast<long long>(r.computed),
            static_cast<long long>(r.from_cache), r.complete ? "" : ", INCOMPLETE");
    appendf(s, "reference: trilinear/post at %g mm; vs %g mm: PSNR %.2f dB\n", r.reference.step_mm,
            r.reference.check_step_mm, r.reference.check.psnr_db);
    if (r.reference.vs_truth)
        appendf(s, "reference vs analytic truth: RMSE %.3g, PSNR %.2f dB\n",
                r.reference.vs_truth->rmse, r.reference.vs_truth->psnr_db);
    appendf(s, "%-34s %9s %3s %10s %10s %9s %9s\n", "curve", "step", "thr", "median_s",
            "Msamples/s", "rmse", "psnr_db");
    for (const auto& p : r.points)
        appendf(s, "%-34s %9s %3d %10.4f %10.1f %9.3g %9.2f\n", p.curve_label().c_str(),
                p.step_label().c_str(), p.threads_used, p.seconds.median,
                p.samples_per_second / 1e6, p.error.rmse, p.error.psnr_db);
    for (const auto& n : r.skipped) appendf(s, "skipped: %s\n", n.c_str());
    auto at = [](const std::optional<TimeAtError>& x) {
        return x ? std::to_string(x->seconds).substr(0, 6) + " s " + x->label + " @ " + x->at
                 : std::string("not reached");
    };
    for (const auto& t : r.speedup) {
        appendf(s, "equal-error speed-up vs %s (%s, threads %d):", t.against.c_str(),
                t.classification ? render::to_string(*t.classification) : "any", t.threads);
        for (const auto& row : t.rows) appendf(s, " %.3g:%.2fx", row.error, row.speedup);
        appendf(s, "\n  8-bit level: trilinear %s; plane %s\n", at(t.eight_bit_trilinear).c_str(),
                at(t.eight_bit_plane).c_str());
    }
    appendf(s, "results: %s/results.csv, %s/results.json, %s/plots\n", out.c_str(), out.c_str(),
            out.c_str());
    return s;
}

}  // namespace planecast::bench
