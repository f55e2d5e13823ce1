// SPDX-License-Identifier: Apache-2.0 — apps/bench/main.cpp: planecast-bench, what accuracy costs
// in time: a sweep of samplers × steps × classification × threads (docs/bench.md).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include <planecast/app/app.hpp>
#include <planecast/bench/sweep.hpp>
#include <planecast/core/error.hpp>
#include <planecast/core/parallel.hpp>

namespace {

using planecast::Errc;
using planecast::Error;
namespace bench = planecast::bench;
namespace render = planecast::render;

std::vector<std::string> split(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    for (std::string item; std::getline(ss, item, ',');)
        if (!item.empty()) out.push_back(item);
    return out;
}

template <class T, class Parse>
std::vector<T> parse_list(const std::string& flag, const std::string& text, Parse parse,
                          const char* allowed) {
    std::vector<T> out;
    for (const std::string& item : split(text)) {
        const auto v = parse(item);
        if (!v)
            throw Error(Errc::Usage, flag + ": unknown value \"" + item + "\" (" + allowed + ")");
        out.push_back(*v);
    }
    return out;
}

// Steps in mm; "knots" sets `knots` (the plane samplers' knot-exact mode) instead
std::vector<double> parse_steps(const std::string& text, bool& knots) {
    std::vector<double> out;
    for (const std::string& item : split(text)) {
        if (item == "knots") {
            knots = true;
            continue;
        }
        char* end = nullptr;
        const double v = std::strtod(item.c_str(), &end);
        if (end == item.c_str() || *end != '\0' || !std::isfinite(v) || !(v > 0.0))
            throw Error(Errc::Usage, "--steps: \"" + item +
                                         "\" is neither a positive number of mm nor \"knots\"");
        out.push_back(v);
    }
    return out;
}

std::vector<int> parse_strides(const std::string& text) {
    std::vector<int> out;
    for (const std::string& item : split(text)) {
        char* end = nullptr;
        const long v = std::strtol(item.c_str(), &end, 10);
        if (end == item.c_str() || *end != '\0' || v < 1 || v > render::kMaxPlaneStride)
            throw Error(Errc::Usage, "--plane-strides: \"" + item + "\" is not a stride in [1, " +
                                         std::to_string(render::kMaxPlaneStride) + "]");
        out.push_back(static_cast<int>(v));
    }
    return out;
}

std::vector<int> parse_threads(const std::string& text) {
    std::vector<int> out;
    for (const std::string& item : split(text)) {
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

void print_summary(const bench::SweepResult& r, const std::string& out) {
    std::printf("%s: %lld points (%lld computed, %lld from cache)%s\n", r.scene_name.c_str(),
                static_cast<long long>(r.points.size()), static_cast<long long>(r.computed),
                static_cast<long long>(r.from_cache), r.complete ? "" : ", INCOMPLETE");
    std::printf("reference: trilinear/post at %g mm; vs %g mm: PSNR %.2f dB\n", r.reference.step_mm,
                r.reference.check_step_mm, r.reference.check.psnr_db);
    if (r.reference.vs_truth)
        std::printf("reference vs analytic truth: RMSE %.3g, PSNR %.2f dB\n",
                    r.reference.vs_truth->rmse, r.reference.vs_truth->psnr_db);
    std::printf("%-34s %9s %3s %10s %10s %9s %9s\n", "curve", "step", "thr", "median_s",
                "Msamples/s", "rmse", "psnr_db");
    for (const auto& p : r.points)
        std::printf("%-34s %9s %3d %10.4f %10.1f %9.3g %9.2f\n", p.curve_label().c_str(),
                    p.step_label().c_str(), p.threads_used, p.seconds.median,
                    p.samples_per_second / 1e6, p.error.rmse, p.error.psnr_db);
    for (const auto& n : r.skipped) std::printf("skipped: %s\n", n.c_str());
    auto at = [](const std::optional<bench::TimeAtError>& x) {
        return x ? std::to_string(x->seconds).substr(0, 6) + " s " + x->label + " @ " + x->at
                 : std::string("not reached");
    };
    for (const auto& t : r.speedup) {
        std::printf("equal-error speed-up vs %s (%s, threads %d):", t.against.c_str(),
                    t.classification ? render::to_string(*t.classification) : "any", t.threads);
        for (const auto& row : t.rows) std::printf(" %.3g:%.2fx", row.error, row.speedup);
        std::printf("\n  8-bit level: trilinear %s; plane %s\n", at(t.eight_bit_trilinear).c_str(),
                    at(t.eight_bit_plane).c_str());
    }
    std::printf("results: %s/results.csv, %s/results.json, %s/plots\n", out.c_str(), out.c_str(),
                out.c_str());
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App cli{
        "Sweep samplers x steps x classification x threads on one scene: render time, "
        "samples/s and error against the reference (docs/bench.md)",
        "planecast-bench"};
    bench::SweepConfig c;
    std::string scene, out, samplers = "trilinear,plane", families = "most", strides = "1",
                            steps = "1,0.5,0.3,0.15,0.075", classes = "post", threads = "1,0",
                            truth;
    bool json = false, no_plots = false;
    long long max_points = -1;
    cli.add_option("--scene", scene, "render scene JSON (docs/scene.md)")->required();
    cli.add_option("--out", out, "output folder (results, plots, cache/)")->required();
    std::string cache;
    cli.add_option("--cache", cache, "cache folder (default OUT/cache; runs may share one)");
    cli.add_option("--samplers", samplers,
                   "comma list: trilinear,plane,plane-paper,plane-crossings")
        ->capture_default_str();
    cli.add_option("--plane-families", families, "comma list: most,fewest,x,y,z")
        ->capture_default_str();
    cli.add_option("--plane-strides", strides,
                   "comma list of plane strides (knots every N-th plane)")
        ->capture_default_str();
    cli.add_option("--steps", steps, "comma list of steps in mm; \"knots\": plane knot-exact mode")
        ->capture_default_str();
    cli.add_option("--classification", classes,
                   "comma list of classifications planecast-render accepts (post, pre, ...)")
        ->capture_default_str();
    cli.add_option("--threads", threads, "comma list of thread counts (0 or N = all cores)")
        ->capture_default_str();
    cli.add_option("--repeat", c.repeat, "timed renders per point after one warm-up")
        ->capture_default_str();
    cli.add_option("--reference-divisor", c.reference_divisor,
                   "reference step = smallest step / this (SPEC §7: 16)")
        ->capture_default_str();
    cli.add_option("--truth", truth, "analytic phantom the volume was made from: head|heart");
    cli.add_option("--truth-refine", c.truth_refine,
                   "truth grid = volume grid with spacing / N (0 = 2 if it fits, else 1)")
        ->capture_default_str();
    cli.add_option("--heatmap-step", c.heatmap_step, "difference maps at the step nearest this")
        ->capture_default_str();
    cli.add_flag("--no-plots", no_plots, "write data and scripts but do not run gnuplot");
    cli.add_flag("--json", json, "print results.json on stdout instead of the summary");
    cli.add_option("--max-points", max_points,
                   "stop after computing N points, exit 75 (testing the resume)")
        ->group("");

    return planecast::app::run(cli, argc, argv, [&] {
        c.scene = scene;
        c.out = out;
        c.cache = cache;
        c.variants = parse_list<bench::Variant>("--samplers", samplers, bench::parse_variant,
                                                "trilinear, plane, plane-paper, plane-crossings");
        c.families = parse_list<render::PlaneFamily>(
            "--plane-families", families, render::parse_plane_family, "most, fewest, x, y, z");
        c.plane_strides = parse_strides(strides);
        c.steps = parse_steps(steps, c.step_knots);
        c.classifications = parse_list<render::Classification>(
            "--classification", classes, render::parse_classification,
            "a classification the scene format accepts");
        c.threads = parse_threads(threads);
        if (!truth.empty()) {
            const auto a = planecast::phantom::parse_anatomy(truth);
            if (!a)
                throw Error(Errc::Usage,
                            "--truth: unknown phantom \"" + truth + "\" (head, heart)");
            c.truth = *a;
        }
        c.max_points = max_points;
        c.plots = !no_plots;
        const bench::SweepResult r = bench::run_sweep(c);
        if (json) {
            std::FILE* f = std::fopen((c.out / "results.json").c_str(), "rb");
            if (f) {
                char buf[65536];
                for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;)
                    std::fwrite(buf, 1, n, stdout);
                std::fclose(f);
            }
        } else {
            print_summary(r, out);
        }
        if (!r.complete) {
            std::fprintf(stderr,
                         "planecast-bench: stopped after %lld computed points (--max-points); "
                         "rerun to resume\n",
                         static_cast<long long>(r.computed));
            return bench::kExitIncomplete;
        }
        return 0;
    });
}
