// SPDX-License-Identifier: Apache-2.0 — libs/render/bench/render_bench.cpp: both samplers on the
// head and heart workloads of SPEC §8 (512² image, azimuth 30°, elevation 20°, step 0.3 mm), one
// warm-up then the median of 5 renders, 1 and 2 threads, with samples/s/core and the
// plane/trilinear ratio of the same run. Volumes: PLANECAST_BENCH_DATA=DIR with head.raw and
// heart.raw from the VTK peer's gen_volume (the very volumes VTK was timed on), else the
// analytic phantom sampled in-process.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include <planecast/phantom/phantom.hpp>
#include <planecast/render/render.hpp>

namespace {

using namespace planecast;

// planecast_bench_render_noeffects links a renderer built without any effect code
// (PLANECAST_RENDER_NO_EFFECTS) and runs only the effect-free workloads, for comparison with
// the same workloads in the normal build.
#ifdef PLANECAST_RENDER_NO_EFFECTS
constexpr bool kNoEffects = true;
#else
constexpr bool kNoEffects = false;
#endif

struct Workload {
    std::string name;
    core::Volume volume;
    std::string source;
};

core::Volume load_or_make(const std::string& name, std::array<std::int64_t, 3> ext,
                          core::Vec3 spacing, phantom::Anatomy anatomy, std::string& source) {
    core::Geometry g;
    g.extent = ext;
    g.spacing = spacing;
    if (const char* dir = std::getenv("PLANECAST_BENCH_DATA")) {
        const std::string path = std::string(dir) + "/" + name + ".raw";
        std::ifstream in(path, std::ios::binary);
        if (in) {
            core::Volume v = core::Volume::make_int16(g);
            auto data = v.int16();
            in.read(reinterpret_cast<char*>(data.data()),
                    static_cast<std::streamsize>(data.size_bytes()));
            if (in.gcount() == static_cast<std::streamsize>(data.size_bytes())) {
                source = path + " (VTK peer gen_volume)";
                return v;
            }
        }
    }
    // The analytic phantom, centred on the volume, stored as int16 HU like the peer's volumes
    g.origin = {-0.5 * (ext[0] - 1) * spacing.x, -0.5 * (ext[1] - 1) * spacing.y,
                -0.5 * (ext[2] - 1) * spacing.z};
    const core::Volume f = phantom::sample(anatomy, g);
    core::Volume v = core::Volume::make_int16(g);
    auto src = f.float32();
    auto dst = v.int16();
    for (std::size_t i = 0; i < src.size(); ++i)
        dst[i] = static_cast<std::int16_t>(std::clamp(std::lround(src[i]), -32768L, 32767L));
    source = "phantom::sample (in-process)";
    return v;
}

Workload& head() {
    static Workload w{"head", {}, {}};
    if (w.volume.size() <= 1)
        w.volume = load_or_make("head", {512, 512, 295}, {0.486, 0.486, 0.7},
                                phantom::Anatomy::Head, w.source);
    return w;
}
Workload& heart() {
    static Workload w{"heart", {}, {}};
    if (w.volume.size() <= 1)
        w.volume = load_or_make("heart", {512, 512, 41}, {0.318, 0.318, 2.0},
                                phantom::Anatomy::Heart, w.source);
    return w;
}

struct Config {
    std::string label;
    Workload& (*workload)();
    std::string tf;
    render::RenderSettings s;
    bool gradient_tf = false;  // a non-constant gradient opacity (for the gop cost)
};

std::map<std::string, double> g_median;  // label -> median seconds
std::map<std::string, std::int64_t> g_samples;

void run(benchmark::State& state, Config c) {
    Workload& w = c.workload();
    window::TransferFunction tf = *window::tf_preset(c.tf);
    if (c.gradient_tf) tf.gradient_opacity = {{0, 0.0}, {200, 1.0}};
    render::Renderer r(w.volume);
    const render::Camera cam =
        render::patient_view_camera(w.volume.geometry(), render::PatientView::Anterior, 30, 20,
                                    render::Projection::Perspective);
    (void)r.render(cam, tf, c.s);  // warm-up (also builds macro cells / pre-classification)
    std::vector<double> t;
    render::RenderResult res;
    for (auto _ : state) {
        res = r.render(cam, tf, c.s);
        state.SetIterationTime(res.seconds);
        t.push_back(res.seconds);
    }
    std::sort(t.begin(), t.end());
    const double med = t[t.size() / 2];
    g_median[c.label] = med;
    g_samples[c.label] = res.samples;
    state.counters["median_s"] = med;
    state.counters["Msamples"] = static_cast<double>(res.samples) * 1e-6;
    state.counters["Msps_core"] = static_cast<double>(res.samples) / med / res.threads * 1e-6;
    state.counters["extra_MB"] = static_cast<double>(r.extra_bytes()) / 1e6;
}

render::RenderSettings base(render::SamplerKind k, bool crossings, render::Mode m, int threads) {
    render::RenderSettings s;
    s.width = s.height = 512;
    s.step_mm = 0.3;
    s.sampler = k;
    if (crossings) s.step_mode = render::StepMode::Crossings;
    s.mode = m;
    s.threads = threads;
    return s;
}

long peak_rss_kb() {
    std::ifstream in("/proc/self/status");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("VmHWM:", 0) == 0) return std::atol(line.c_str() + 6);
    return -1;
}

}  // namespace

int main(int argc, char** argv) {
    using K = render::SamplerKind;
    using M = render::Mode;
    struct Samp {
        const char* name;
        K kind;
        bool crossings;
    };
    const Samp samplers[] = {{"trilinear", K::Trilinear, false},
                             {"plane", K::Plane, false},
                             {"plane-crossings", K::Plane, true}};
    std::vector<Config> configs;
    for (int threads : {1, 2}) {
        const std::string th = "/threads:" + std::to_string(threads);
        for (const Samp& sp : samplers) {
            auto add = [&](const std::string& what, Workload& (*wl)(), const char* tf, M mode,
                           bool skip, bool et) {
                if (kNoEffects && (skip || et)) return;  // this build has no effect code
                render::RenderSettings s = base(sp.kind, sp.crossings, mode, threads);
                s.effects.empty_space_skipping = skip;
                if (et) s.effects.early_termination = 0.99;
                configs.push_back({what + "/" + sp.name + th, wl, tf, s});
            };
            add("head-mip/brute", head, "CT-MIP", M::Mip, false, false);
            add("head-bone/brute", head, "CT-Bone", M::Composite, false, false);
            add("head-bone/ess+et", head, "CT-Bone", M::Composite, true, true);
            add("heart-mip/brute", heart, "CT-MIP", M::Mip, false, false);
            add("heart-cardiac/brute", heart, "CT-Cardiac", M::Composite, false, false);
            add("heart-cardiac/ess+et", heart, "CT-Cardiac", M::Composite, true, true);
        }
    }
    // Cost of each effect when declared (head bone, ESS+ET base, 2 threads)
    for (const Samp& sp : {samplers[0], samplers[1]}) {
        if (kNoEffects) break;
        auto eff = [&](const std::string& what, auto mutate, bool gtf = false) {
            render::RenderSettings s = base(sp.kind, sp.crossings, M::Composite, 2);
            s.effects.empty_space_skipping = true;
            s.effects.early_termination = 0.99;
            mutate(s);
            configs.push_back(
                {"effects/head-bone/" + what + "/" + sp.name, head, "CT-Bone", s, gtf});
        };
        eff("ess+et", [](render::RenderSettings&) {});
        eff("+shading", [](render::RenderSettings& s) { s.effects.shading = true; });
        eff(
            "+gradient_opacity",
            [](render::RenderSettings& s) { s.effects.gradient_opacity = true; }, true);
        eff("+jitter", [](render::RenderSettings& s) { s.effects.jitter_seed = 1; });
        eff("+clip_plane", [](render::RenderSettings& s) {
            s.effects.clip_planes = {{{0, 0, 0}, {0, 0, -1}}};
        });
        eff("+pre_classification",
            [](render::RenderSettings& s) { s.classification = render::Classification::Pre; });
    }
    for (const Config& c : configs)
        benchmark::RegisterBenchmark(c.label.c_str(), run, c)
            ->Iterations(5)
            ->UseManualTime()
            ->Unit(benchmark::kMillisecond);
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    // Summary: plane / trilinear time ratio measured in this run, and peak memory
    std::printf("\nrenderer build: %s\n", kNoEffects
                                              ? "effects not built (PLANECAST_RENDER_NO_EFFECTS)"
                                              : "normal (every effect built)");
    std::printf("volumes: head %s; heart %s\n", head().source.c_str(), heart().source.c_str());
    std::printf("%-32s %10s %10s %10s %12s\n", "workload/threads", "tri_s", "plane_s", "cross_s",
                "tri/plane");
    for (const auto& [label, t] : g_median) {
        const auto p = label.find("/trilinear");
        if (p == std::string::npos || label.rfind("effects/", 0) == 0) continue;
        const std::string pre = label.substr(0, p), post = label.substr(p + 10);
        const auto pl = g_median.find(pre + "/plane" + post);
        const auto cr = g_median.find(pre + "/plane-crossings" + post);
        std::printf("%-32s %10.4f %10.4f %10.4f %12.3f\n", (pre + post).c_str(), t,
                    pl != g_median.end() ? pl->second : 0.0,
                    cr != g_median.end() ? cr->second : 0.0,
                    pl != g_median.end() ? t / pl->second : 0.0);
    }
    std::printf("peak RSS: %.1f MB (head volume %.1f MB, heart %.1f MB)\n", peak_rss_kb() / 1024.0,
                head().volume.bytes() / 1e6, heart().volume.bytes() / 1e6);
    benchmark::Shutdown();
    return 0;
}
