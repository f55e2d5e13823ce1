// SPDX-License-Identifier: Apache-2.0 — apps/bench/main.cpp: planecast-bench, what accuracy costs
// in time: a sweep of samplers × steps × classification × threads (docs/bench.md).
#include <cstdio>
#include <string>

#include <planecast/app/app.hpp>
#include <planecast/bench/options.hpp>
#include <planecast/bench/sweep.hpp>

int main(int argc, char** argv) {
    namespace bench = planecast::bench;
    CLI::App cli{
        "Sweep samplers x steps x classification x threads on one scene: render time, "
        "samples/s and error against the reference (docs/bench.md)",
        "planecast-bench"};
    bench::SweepConfig c;
    bench::SweepLists l;
    std::string scene, out;
    bool json = false, no_plots = false;
    long long max_points = -1;
    cli.add_option("--scene", scene, "render scene JSON (docs/scene.md)")->required();
    cli.add_option("--out", out, "output folder (results, plots, cache/)")->required();
    std::string cache;
    cli.add_option("--cache", cache, "cache folder (default OUT/cache; runs may share one)");
    cli.add_option("--samplers", l.samplers,
                   "comma list: trilinear,plane,plane-paper,plane-crossings")
        ->capture_default_str();
    cli.add_option("--plane-families", l.families, "comma list: most,fewest,x,y,z")
        ->capture_default_str();
    cli.add_option("--plane-strides", l.strides,
                   "comma list of plane strides (knots every N-th plane)")
        ->capture_default_str();
    cli.add_option("--steps", l.steps,
                   "comma list of steps in mm; \"knots\": plane knot-exact mode")
        ->capture_default_str();
    cli.add_option("--classification", l.classifications,
                   "comma list of classifications planecast-render accepts (post, pre, ...)")
        ->capture_default_str();
    cli.add_option("--threads", l.threads, "comma list of thread counts (0 or N = all cores)")
        ->capture_default_str();
    cli.add_option("--repeat", c.repeat, "timed renders per point after one warm-up")
        ->capture_default_str();
    cli.add_option("--reference-divisor", c.reference_divisor,
                   "reference step = smallest step / this (SPEC §7: 16)")
        ->capture_default_str();
    cli.add_option("--truth", l.truth, "analytic phantom the volume was made from: head|heart");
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
        bench::set_lists(c, l);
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
            std::fputs(bench::summary_text(r, out).c_str(), stdout);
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
