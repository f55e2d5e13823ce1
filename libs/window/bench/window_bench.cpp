// SPDX-License-Identifier: Apache-2.0 — libs/window/bench/window_bench.cpp: windowing a full
// head-paper volume (512 × 512 × 295 int16, SPEC §8) to 8-bit with a preset, on 1 and 2 threads,
// against a memcpy of the same volume as the memory-bandwidth yardstick (docs/window.md).
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include <planecast/core/volume.hpp>
#include <planecast/window/presets.hpp>
#include <planecast/window/voi.hpp>

namespace {

namespace pc = planecast::core;
namespace pw = planecast::window;

// The head-paper workload, filled once with deterministic CT-like values in [-1024, 2000] HU.
const pc::Volume& head_volume() {
    static const pc::Volume kVolume = [] {
        pc::Geometry g;
        g.extent = {512, 512, 295};
        g.spacing = {0.486, 0.486, 0.7};
        auto v = pc::Volume::make_int16(g);
        std::mt19937 rng(42);
        std::uniform_int_distribution<int> hu(-1024, 2000);
        for (auto& x : v.int16()) x = static_cast<std::int16_t>(hu(rng));
        return v;
    }();
    return kVolume;
}

void BM_WindowHeadToU8(benchmark::State& state) {
    const auto& vol = head_volume();
    const auto& p = pw::WindowPresets().get("brain");
    const pw::VoiWindow w{p.level, p.width, pw::VoiFunction::Linear};
    std::vector<std::uint8_t> out(vol.size());
    const int threads = static_cast<int>(state.range(0));
    for (auto _ : state) {
        pw::window_volume_u8(vol, w, out, threads);
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    const auto n = static_cast<std::int64_t>(vol.size());
    state.SetItemsProcessed(state.iterations() * n);
    state.SetBytesProcessed(state.iterations() * n * 3);  // 2 bytes read + 1 written per voxel
}
BENCHMARK(BM_WindowHeadToU8)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// Bandwidth yardstick: copy the same 155 MB int16 volume (bytes = read + written).
void BM_MemcpyHeadVolume(benchmark::State& state) {
    const auto& vol = head_volume();
    std::vector<std::int16_t> dst(vol.size());
    for (auto _ : state) {
        std::memcpy(dst.data(), vol.int16().data(), vol.bytes());
        benchmark::DoNotOptimize(dst.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(vol.size()));
    state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(vol.bytes()) * 2);
}
BENCHMARK(BM_MemcpyHeadVolume)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
