// SPDX-License-Identifier: Apache-2.0 — libs/render/bench/kernel_bench.cpp: the cost of one
// crossing against one trilinear sample (issue 12 point 4). Brute-force MIP of the SPEC §8 head
// (512×512×295 int16, 512² perspective, azimuth 30°, elevation 20°), 1 thread: trilinear and
// plane at 0.3 mm, `crossings` and `knots`, reported as samples (crossings) per CPU second of
// the process, so that a loaded machine slows the numbers less than wall time would. With
// --benchmark_enable_random_interleaving=true the configurations are interleaved, so their
// ratios come from the same run, and the summary at the end gives each configuration's rate
// over all repetitions against trilinear's. Roofline helpers: sequential read bandwidth over the
// volume, and the throughput of AVX2 32-bit gathers and of the same words by plain loads, from
// an L1-resident buffer and from the volume.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include <planecast/phantom/phantom.hpp>
#include <planecast/render/render.hpp>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define KB_X86 1
#else
#define KB_X86 0
#endif

namespace {

using namespace planecast;

double cpu_seconds() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// PLANECAST_BENCH_HUGEPAGES=1: ask for transparent huge pages (madvise) on the head's voxels
/// before they are first written (a machine with THP "madvise" gives 4 KB pages otherwise), to
/// see what TLB misses cost the kernels (issue 12 point 6).
void hugepages(void* p, std::size_t bytes) {
#if defined(__linux__)
    const char* e = std::getenv("PLANECAST_BENCH_HUGEPAGES");
    if (e == nullptr || std::string(e) != "1") return;
    const auto a = reinterpret_cast<std::uintptr_t>(p);
    const std::uintptr_t lo = (a + 4095) & ~std::uintptr_t{4095};
    const std::uintptr_t hi = (a + bytes) & ~std::uintptr_t{4095};
    // make_int16 has written its zeros already: drop those pages so that the file's read
    // faults them in again, now as huge pages
    void* q = reinterpret_cast<void*>(lo);
    if (hi <= lo || madvise(q, hi - lo, MADV_HUGEPAGE) != 0 ||
        madvise(q, hi - lo, MADV_DONTNEED) != 0)
        std::fprintf(stderr, "madvise(MADV_HUGEPAGE) failed\n");
#else
    (void)p, (void)bytes;
#endif
}

const core::Volume& head() {
    static core::Volume v = [] {
        core::Geometry g;
        g.extent = {512, 512, 295};
        g.spacing = {0.486, 0.486, 0.7};
        if (const char* dir = std::getenv("PLANECAST_BENCH_DATA")) {
            std::ifstream in(std::string(dir) + "/head.raw", std::ios::binary);
            core::Volume h = core::Volume::make_int16(g);
            auto d = h.int16();
            hugepages(d.data(), d.size_bytes());
            if (in && in.read(reinterpret_cast<char*>(d.data()),
                              static_cast<std::streamsize>(d.size_bytes()))) {
                if (std::getenv("PLANECAST_BENCH_HUGEPAGES") != nullptr) {
                    std::ifstream smaps("/proc/self/smaps_rollup");
                    for (std::string line; std::getline(smaps, line);)
                        if (line.rfind("AnonHugePages", 0) == 0)
                            std::fprintf(stderr, "%s\n", line.c_str());
                }
                return h;
            }
        }
        g.origin = {-0.5 * 511 * 0.486, -0.5 * 511 * 0.486, -0.5 * 294 * 0.7};
        const core::Volume f = phantom::sample(phantom::Anatomy::Head, g);
        core::Volume h = core::Volume::make_int16(g);
        auto src = f.float32();
        auto dst = h.int16();
        for (std::size_t i = 0; i < src.size(); ++i)
            dst[i] = static_cast<std::int16_t>(std::clamp(std::lround(src[i]), -32768L, 32767L));
        return h;
    }();
    return v;
}

/// The same anatomy at a quarter of the resolution (128×128×74, 2.4 MB): its voxels stay in
/// L2/L3, so the same camera's knots show what a crossing costs when memory is not the limit.
const core::Volume& small_head() {
    static core::Volume v = [] {
        core::Geometry g;
        g.extent = {128, 128, 74};
        g.spacing = {4 * 0.486, 4 * 0.486, 4 * 0.7};
        g.origin = {-0.5 * 127 * g.spacing.x, -0.5 * 127 * g.spacing.y, -0.5 * 73 * g.spacing.z};
        const core::Volume f = phantom::sample(phantom::Anatomy::Head, g);
        core::Volume h = core::Volume::make_int16(g);
        auto src = f.float32();
        auto dst = h.int16();
        for (std::size_t i = 0; i < src.size(); ++i)
            dst[i] = static_cast<std::int16_t>(std::clamp(std::lround(src[i]), -32768L, 32767L));
        return h;
    }();
    return v;
}

struct Config {
    render::SamplerKind sampler;
    bool crossings, knots;
    bool small = false;
    double step = 0.3;
    const char* name = "";
    bool skip = false;  ///< MIP skipping (effects.empty_space_skipping)
};

/// Samples and CPU seconds of every configuration over all its repetitions: the summary at the
/// end gives each one's rate against trilinear's on the same volume, from the same run.
struct Tally {
    double samples = 0, cpu = 0;
};
std::vector<std::pair<std::string, Tally>>& tallies() {
    static std::vector<std::pair<std::string, Tally>> t;
    return t;
}
Tally& tally(const std::string& name) {
    for (auto& [n, t] : tallies())
        if (n == name) return t;
    tallies().emplace_back(name, Tally{});
    return tallies().back().second;
}

void mip(benchmark::State& state, Config c) {
    const core::Volume& v = c.small ? small_head() : head();
    static render::Renderer big(head());
    static render::Renderer little(small_head());
    render::Renderer& r = c.small ? little : big;
    const render::Camera cam = render::patient_view_camera(
        v.geometry(), render::PatientView::Anterior, 30, 20, render::Projection::Perspective);
    const window::TransferFunction tf = *window::tf_preset("CT-MIP");
    render::RenderSettings s;
    s.width = s.height = 512;
    s.step_mm = c.step;
    s.sampler = c.sampler;
    s.step_mode = c.crossings ? render::StepMode::Crossings
                  : c.knots   ? render::StepMode::Knots
                              : render::StepMode::Millimetres;
    s.mode = render::Mode::Mip;
    s.threads = 1;
    s.effects.empty_space_skipping = c.skip;
    std::int64_t samples = 0;
    double cpu = 0;
    for (auto _ : state) {
        const double c0 = cpu_seconds();
        const render::RenderResult res = r.render(cam, tf, s);
        const double dt = cpu_seconds() - c0;
        state.SetIterationTime(dt);
        cpu += dt;
        samples = res.samples;
    }
    Tally& t = tally(c.name);
    t.samples += static_cast<double>(samples) * static_cast<double>(state.iterations());
    t.cpu += cpu;
    state.counters["Msamples"] = static_cast<double>(samples) * 1e-6;
    state.counters["M_per_cpu_s"] =
        static_cast<double>(samples) * static_cast<double>(state.iterations()) / cpu * 1e-6;
}

/// Sequential read of the whole volume (155 MB), summed with AVX2 so the loop is load-bound.
#if KB_X86
__attribute__((target("avx2"))) void bandwidth(benchmark::State& state) {
    const auto d = head().int16();
    const auto* p = reinterpret_cast<const __m256i*>(d.data());
    const std::size_t n = d.size_bytes() / 32;
    for (auto _ : state) {
        const double c0 = cpu_seconds();
        __m256i acc = _mm256_setzero_si256();
        for (std::size_t i = 0; i < n; ++i) acc = _mm256_add_epi16(acc, _mm256_loadu_si256(p + i));
        benchmark::DoNotOptimize(acc);
        state.SetIterationTime(cpu_seconds() - c0);
    }
    state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                            static_cast<std::int64_t>(n * 32));
}

/// 8-lane 32-bit gathers, independent of each other: from a 16 KB buffer (L1, the gather
/// unit's own limit) or at random positions of the volume (every lane a likely cache miss).
__attribute__((target("avx2"))) void gathers(benchmark::State& state) {
    const bool in_l1 = state.range(0) == 0;
    const auto d = head().int16();
    const std::int32_t span =
        in_l1 ? 8192 - 2 : static_cast<std::int32_t>(std::min<std::size_t>(d.size(), 1u << 30) - 2);
    std::mt19937 rng(1);
    std::vector<std::int32_t> idx(1 << 16);
    for (auto& i : idx) i = static_cast<std::int32_t>(rng() % static_cast<std::uint32_t>(span));
    const int* base = reinterpret_cast<const int*>(d.data());
    std::int64_t count = 0;
    for (auto _ : state) {
        const double c0 = cpu_seconds();
        __m256i acc = _mm256_setzero_si256();
        for (std::size_t i = 0; i < idx.size(); i += 8) {
            const __m256i ix = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(&idx[i]));
            acc = _mm256_add_epi32(acc, _mm256_i32gather_epi32(base, ix, 2));
        }
        benchmark::DoNotOptimize(acc);
        state.SetIterationTime(cpu_seconds() - c0);
        count += static_cast<std::int64_t>(idx.size() / 8);
    }
    state.counters["Mgathers_per_s"] =
        benchmark::Counter(static_cast<double>(count) * 1e-6, benchmark::Counter::kIsRate);
}

/// The same eight 32-bit words per step as gathers() reads, by eight plain loads inserted into
/// a vector (what the kernels do, simd.hpp kPlainLoads).
__attribute__((target("avx2"))) void loads(benchmark::State& state) {
    const bool in_l1 = state.range(0) == 0;
    const auto d = head().int16();
    const std::int32_t span =
        in_l1 ? 8192 - 2 : static_cast<std::int32_t>(std::min<std::size_t>(d.size(), 1u << 30) - 2);
    std::mt19937 rng(1);
    std::vector<std::int32_t> idx(1 << 16);
    for (auto& i : idx) i = static_cast<std::int32_t>(rng() % static_cast<std::uint32_t>(span));
    const std::int16_t* base = d.data();
    std::int64_t count = 0;
    for (auto _ : state) {
        const double c0 = cpu_seconds();
        __m256i acc = _mm256_setzero_si256();
        for (std::size_t i = 0; i < idx.size(); i += 8) {
            int w[8];
            for (int l = 0; l < 8; ++l) __builtin_memcpy(&w[l], base + idx[i + l], 4);
            acc = _mm256_add_epi32(
                acc, _mm256_setr_epi32(w[0], w[1], w[2], w[3], w[4], w[5], w[6], w[7]));
        }
        benchmark::DoNotOptimize(acc);
        state.SetIterationTime(cpu_seconds() - c0);
        count += static_cast<std::int64_t>(idx.size() / 8);
    }
    state.counters["Mvectors_per_s"] =
        benchmark::Counter(static_cast<double>(count) * 1e-6, benchmark::Counter::kIsRate);
}
#endif

/// Each configuration's samples (crossings) per CPU second over all its repetitions, and its
/// cost per sample against the trilinear sampler's on the same volume.
void print_summary() {
    const auto rate = [](const Tally& t) { return t.cpu > 0 ? t.samples / t.cpu * 1e-6 : 0.0; };
    double tri = 0, tri_small = 0;
    for (const auto& [n, t] : tallies()) {
        if (n == "mip/trilinear-0.3mm") tri = rate(t);
        if (n == "mip-cached/trilinear-1.2mm") tri_small = rate(t);
    }
    std::printf("\nsummary (all repetitions, per CPU second of the process, 1 thread):\n");
    for (const auto& [n, t] : tallies()) {
        const double ref = n.rfind("mip-cached/", 0) == 0 ? tri_small : tri;
        // (mip-skipping/* counts only the samples taken: its rate is per sample taken)
        std::printf("  %-28s %8.1f M/s", n.c_str(), rate(t));
        if (ref > 0)
            std::printf("  = %.2fx trilinear's samples/s (cost %.2f of a trilinear sample)",
                        rate(t) / ref, ref / rate(t));
        std::printf("\n");
    }
}

}  // namespace

int main(int argc, char** argv) {
    using K = render::SamplerKind;
    const struct {
        const char* name;
        Config c;
    } configs[] = {
        {"mip/trilinear-0.3mm", {K::Trilinear, false, false}},
        {"mip/plane-0.3mm", {K::Plane, false, false}},
        {"mip/plane-crossings", {K::Plane, true, false}},
        {"mip/plane-knots", {K::Plane, false, true}},
        {"mip-skipping/trilinear-0.3mm", {K::Trilinear, false, false, false, 0.3, "", true}},
        {"mip-skipping/plane-knots", {K::Plane, false, true, false, 0.3, "", true}},
        {"mip-skipping/plane-crossings", {K::Plane, true, false, false, 0.3, "", true}},
        {"mip-cached/trilinear-1.2mm", {K::Trilinear, false, false, true, 1.2}},
        {"mip-cached/plane-knots", {K::Plane, false, true, true}}};
    for (const auto& c : configs) {
        Config cc = c.c;
        cc.name = c.name;
        benchmark::RegisterBenchmark(c.name, mip, cc)
            ->Iterations(3)
            ->UseManualTime()
            ->Unit(benchmark::kMillisecond);
    }
#if KB_X86
    if (__builtin_cpu_supports("avx2")) {
        benchmark::RegisterBenchmark("roofline/read_bandwidth", bandwidth)
            ->Iterations(5)
            ->UseManualTime()
            ->Unit(benchmark::kMillisecond);
        benchmark::RegisterBenchmark("roofline/gather32x8", gathers)
            ->Arg(0)
            ->Arg(1)
            ->Iterations(200)
            ->UseManualTime()
            ->Unit(benchmark::kMicrosecond);
        benchmark::RegisterBenchmark("roofline/loads32x8", loads)
            ->Arg(0)
            ->Arg(1)
            ->Iterations(200)
            ->UseManualTime()
            ->Unit(benchmark::kMicrosecond);
    }
#endif
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    print_summary();
    benchmark::Shutdown();
    return 0;
}
