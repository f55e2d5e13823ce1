// SPDX-License-Identifier: Apache-2.0 — libs/volume/bench/resample_bench_itk.cpp: time and peak
// memory of resampling head-paper (512×512×295, 0.486×0.486×0.7 mm) with a 15° gantry tilt, by
// planecast::volume::resample and by plain itk::ResampleImageFilter defaults on the same input.
// One engine per process, so the peak resident memory (VmHWM) belongs to that engine.
//   planecast_bench_resample --engine planecast|itk --spacing iso|keep [--threads N] [--repeat R]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <itkImage.h>
#include <itkResampleImageFilter.h>

#include <planecast/core/parallel.hpp>
#include <planecast/phantom/phantom.hpp>
#include <planecast/testing/slice_truth.hpp>
#include <planecast/volume/resample.hpp>

namespace {

namespace fs = std::filesystem;
using planecast::core::Geometry;
using planecast::core::Vec3;
using planecast::core::Volume;

// Current and peak resident set size in MiB, from /proc/self/status.
double status_mib(const char* key) {
    std::ifstream f("/proc/self/status");
    std::string line;
    while (std::getline(f, line))
        if (line.rfind(key, 0) == 0) return std::atof(line.c_str() + std::strlen(key)) / 1024.0;
    return 0.0;
}

// The tilted head-paper stack: axial slices, IPPs along the tilted axis (0, sin, cos), 0.7 mm
// apart on the slice normal. Cached as raw int16 in the build tree (hu_at per voxel is slow).
Volume head_paper_tilted(const fs::path& cache) {
    Geometry g;
    g.extent = {512, 512, 295};
    const double t = 15.0 * M_PI / 180.0;
    g.spacing = {0.486, 0.486, 0.7 / std::cos(t)};
    g.direction(1, 2) = std::sin(t);
    g.direction(2, 2) = std::cos(t);
    g.origin = {-0.486 * 255.5, -0.486 * 255.5 - 0.5 * 294 * 0.7 * std::tan(t), -0.7 * 147};
    Volume v = Volume::make_int16(g);
    auto data = v.int16();
    if (std::ifstream f{cache, std::ios::binary}) {
        f.read(reinterpret_cast<char*>(data.data()), std::streamsize(v.bytes()));
        if (f.gcount() == std::streamsize(v.bytes())) return v;
    }
    std::fprintf(stderr, "generating %s (once)...\n", cache.c_str());
    const auto to_patient = g.index_to_patient();
    planecast::core::parallel_for(g.extent[2], 0, [&](std::int64_t k) {
        for (std::int64_t j = 0; j < g.extent[1]; ++j)
            for (std::int64_t i = 0; i < g.extent[0]; ++i) {
                const double hu =
                    planecast::phantom::hu_at(planecast::phantom::Anatomy::Head,
                                              to_patient.apply({double(i), double(j), double(k)}));
                data[v.linear_index(i, j, k)] = static_cast<std::int16_t>(std::lround(hu));
            }
    });
    fs::create_directories(cache.parent_path());
    std::ofstream(cache, std::ios::binary)
        .write(reinterpret_cast<const char*>(data.data()), std::streamsize(v.bytes()));
    return v;
}

// Plain ITK: ResampleImageFilter with its defaults (identity transform, linear interpolator,
// default pixel value 0), only the output grid set (the same grid planecast plans).
double itk_resample_default(const Volume& in, const Geometry& out, int threads, Volume* keep) {
    using Image = itk::Image<std::int16_t, 3>;
    auto image = Image::New();
    Image::SizeType size;
    Image::SpacingType spacing;
    Image::PointType origin;
    Image::DirectionType dir;
    for (int a = 0; a < 3; ++a) {
        size[a] = itk::SizeValueType(in.geometry().extent[a]);
        spacing[a] = in.geometry().spacing[a];
        origin[a] = in.geometry().origin[a];
        for (int c = 0; c < 3; ++c) dir(a, c) = in.geometry().direction(a, c);
    }
    image->SetRegions(Image::RegionType(size));
    image->SetSpacing(spacing);
    image->SetOrigin(origin);
    image->SetDirection(dir);
    image->GetPixelContainer()->SetImportPointer(const_cast<std::int16_t*>(in.int16().data()),
                                                 in.size(), false);
    const auto t0 = std::chrono::steady_clock::now();
    auto filter = itk::ResampleImageFilter<Image, Image>::New();
    filter->SetInput(image);
    for (int a = 0; a < 3; ++a) {
        size[a] = itk::SizeValueType(out.extent[a]);
        spacing[a] = out.spacing[a];
        origin[a] = out.origin[a];
        for (int c = 0; c < 3; ++c) dir(a, c) = out.direction(a, c);
    }
    filter->SetSize(size);
    filter->SetOutputSpacing(spacing);
    filter->SetOutputOrigin(origin);
    filter->SetOutputDirection(dir);
    filter->SetNumberOfWorkUnits(itk::ThreadIdType(threads));
    filter->GetMultiThreader()->SetMaximumNumberOfThreads(itk::ThreadIdType(threads));
    filter->Update();
    const auto t1 = std::chrono::steady_clock::now();
    // Copied out only for the accuracy check, after the peak memory has been read
    if (keep) {
        *keep = Volume::make_int16(out);
        const std::int16_t* p = filter->GetOutput()->GetBufferPointer();
        std::copy(p, p + out.voxel_count(), keep->int16().begin());
    }
    return std::chrono::duration<double>(t1 - t0).count();
}

// BUILD/bench-cache (this binary is BUILD/bin/...), found at run time: a build path compiled in
// would make this file a compiler-cache miss in every fresh clone
fs::path bench_cache() {
    return fs::canonical("/proc/self/exe").parent_path().parent_path() / "bench-cache";
}

}  // namespace

int main(int argc, char** argv) {
    std::string engine = "planecast", spacing = "iso";
    int threads = 2, repeat = 3;
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string k = argv[i], v = argv[i + 1];
        if (k == "--engine")
            engine = v;
        else if (k == "--spacing")
            spacing = v;
        else if (k == "--threads")
            threads = std::atoi(v.c_str());
        else if (k == "--repeat")
            repeat = std::max(1, std::atoi(v.c_str()));
        else {
            std::fprintf(
                stderr,
                "usage: %s --engine planecast|itk --spacing iso|keep [--threads N] [--repeat R]\n",
                argv[0]);
            return 2;
        }
    }
    planecast::volume::Stack stack{head_paper_tilted(bench_cache() / "head-paper-tilt15.i16"), {}};
    const Volume& in = stack.volume;
    planecast::volume::ResampleOptions o;
    o.spacing = *planecast::volume::parse_spacing(spacing);
    o.threads = threads;
    const Geometry out = planecast::volume::plan_output_geometry(stack, o);
    const double rss_before = status_mib("VmRSS:");
    std::vector<double> times;
    Volume ours;
    for (int r = 0; r < repeat; ++r) {
        if (engine == "itk") {
            times.push_back(itk_resample_default(in, out, threads, nullptr));
        } else {
            const auto t0 = std::chrono::steady_clock::now();
            ours = planecast::volume::resample(stack, o).volume;
            times.push_back(
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
            ours = Volume();
        }
    }
    std::sort(times.begin(), times.end());
    const double peak = status_mib("VmHWM:");

    // Accuracy against the acquired slices (planecast/testing/slice_truth.hpp) on every 7th voxel
    // per axis: RMS over tissue (> −500 HU), and voxels outside the field not at −1024 HU
    Volume result;
    if (engine == "itk")
        itk_resample_default(in, out, threads, &result);
    else
        result = planecast::volume::resample(stack, o).volume;
    std::vector<planecast::core::Vec3> positions;
    for (std::int64_t k = 0; k < in.geometry().extent[2]; ++k)
        positions.push_back(in.geometry().origin + (double(k) * in.geometry().spacing[2]) *
                                                       in.geometry().direction.column(2));
    const auto slices = planecast::testing::slices_of(in, std::move(positions));
    const auto to_patient = out.index_to_patient();
    double sum2 = 0.0;
    std::int64_t tissue = 0, outside = 0, outside_not_pad = 0;
    for (std::int64_t k = 0; k < out.extent[2]; k += 7)
        for (std::int64_t j = 0; j < out.extent[1]; j += 7)
            for (std::int64_t i = 0; i < out.extent[0]; i += 7) {
                const auto t = planecast::testing::truth_at(
                    slices, to_patient.apply({double(i), double(j), double(k)}));
                if (!t) {
                    ++outside;
                    outside_not_pad += result.at(i, j, k) != -1024.0;
                    continue;
                }
                if (*t <= -500.0) continue;
                const double d = result.at(i, j, k) - *t;
                sum2 += d * d;
                ++tissue;
            }
    const double rms = tissue ? std::sqrt(sum2 / double(tissue)) : 0.0;
    std::printf(
        "{\"engine\": \"%s\", \"spacing\": \"%s\", \"threads\": %d, \"input\": [512, 512, 295], "
        "\"output\": [%lld, %lld, %lld], \"output_mvoxels\": %.1f, \"median_s\": %.3f, "
        "\"min_s\": %.3f, \"repeats\": %d, \"input_mib\": %.0f, \"peak_rss_mib\": %.0f, "
        "\"peak_minus_input_mib\": %.0f, \"rms_vs_slices_hu\": %.2f, \"tissue_checked\": %lld, "
        "\"outside_not_pad\": %lld, \"outside_checked\": %lld}\n",
        engine.c_str(), spacing.c_str(), threads, (long long)out.extent[0],
        (long long)out.extent[1], (long long)out.extent[2], double(out.voxel_count()) / 1e6,
        times[times.size() / 2], times.front(), repeat, rss_before, peak, peak - rss_before, rms,
        (long long)tissue, (long long)outside_not_pad, (long long)outside);
    return 0;
}
