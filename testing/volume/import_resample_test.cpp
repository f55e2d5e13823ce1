// SPDX-License-Identifier: Apache-2.0 — testing/volume/import_resample_test.cpp: DICOM → import →
// resample. Phantom scenes (written by planecast::dicom) against the analytic phantom and the
// slice truth; the real tilted and gap series in shared/dicom against the slice truth.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include <planecast/dicom/series.hpp>
#include <planecast/dicom/write.hpp>
#include <planecast/phantom/phantom.hpp>
#include <planecast/phantom/scene.hpp>
#include <planecast/testing/dicom_series.hpp>
#include <planecast/volume/resample.hpp>

namespace fs = std::filesystem;
using planecast::core::Vec3;
namespace dicom = planecast::dicom;
namespace volume = planecast::volume;

namespace {

using namespace planecast::testing;  // import_largest, describe, truth_at

struct Stats {
    double rms = 0.0, max = 0.0;
    std::int64_t count = 0;
};

// Edge mask for the analytic comparison (as in libs/volume/test/resample_test.cpp): the phantom's
// range over a cube of half-size `half_mm` (5×5×5 lattice) is at most 10 HU.
bool flat_around(planecast::phantom::Anatomy a, Vec3 p, double half_mm) {
    double lo = 1e300, hi = -1e300;
    for (int x = 0; x < 5; ++x)
        for (int y = 0; y < 5; ++y)
            for (int z = 0; z < 5; ++z) {
                const double v = planecast::phantom::hu_at(
                    a, p + Vec3{(x / 2.0 - 1.0) * half_mm, (y / 2.0 - 1.0) * half_mm,
                                (z / 2.0 - 1.0) * half_mm});
                lo = std::min(lo, v), hi = std::max(hi, v);
                if (hi - lo > 10.0) return false;
            }
    return true;
}

// Output corners contain every acquired slice's corner voxel centres; the grid is orthogonal.
void expect_contains_slices(const planecast::testing::AcquiredSlices& s,
                            const planecast::core::Geometry& out) {
    ASSERT_TRUE(out.is_orthonormal(1e-9));
    const auto to_index = out.patient_to_index();
    for (const Vec3& ipp : s.positions)
        for (int c = 0; c < 4; ++c) {
            const Vec3 p = ipp +
                           ((c & 1) ? double(s.columns - 1) * s.row_spacing_mm : 0.0) * s.row +
                           ((c & 2) ? double(s.rows - 1) * s.column_spacing_mm : 0.0) * s.column;
            const Vec3 idx = to_index.apply(p);
            for (int a = 0; a < 3; ++a) {
                EXPECT_GE(idx[a], -1e-6);
                EXPECT_LE(idx[a], double(out.extent[a] - 1) + 1e-6);
            }
        }
}

volume::Stack to_stack(const Imported& im) {
    std::vector<Vec3> positions;
    for (const auto& s : im.info.slices) positions.push_back(s.position);
    return volume::stack_from_positions(im.series.volume, positions);
}

class PhantomChain : public ::testing::TestWithParam<const char*> {};

}  // namespace

TEST_P(PhantomChain, ImportedAndResampledEqualsThePhantomAndTheSlices) {
    const auto scene =
        planecast::phantom::read_scene(fs::path(PLANECAST_SOURCE_DIR) / "data-synthetic" /
                                       "scenes" / (std::string(GetParam()) + ".json"));
    const fs::path dir =
        fs::temp_directory_path() /
        ("planecast_volume_chain_" + std::to_string(::getpid()) + "_" + GetParam());
    fs::remove_all(dir);
    fs::create_directories(dir);
    dicom::write_study(scene, dir);
    const Imported im = import_largest(dir);
    fs::remove_all(dir);
    ASSERT_EQ(std::size_t(im.series.volume.geometry().extent[2]), im.info.slices.size());
    const auto slices = describe(im);
    // The oblique scene is orthonormal: keep would be the identity, so reorient it to LPS
    volume::ResampleOptions o;
    if (std::string(GetParam()) == "oblique") o.orientation = volume::Orientation::Lps;
    const volume::ResampleResult r = volume::resample(to_stack(im), o);
    expect_contains_slices(slices, r.volume.geometry());

    // Against the slice truth: every voxel (edges included), tissue only
    const TruthStats t = against_truth(slices, r.volume, 1);
    // Against the analytic phantom, away from its edges (the stencil box: pixel or largest gap)
    double max_gap = 0.0;
    {
        std::vector<double> h;
        const Vec3 n =
            planecast::core::normalized(planecast::core::cross(slices.row, slices.column));
        for (const Vec3& p : slices.positions) h.push_back(planecast::core::dot(p, n));
        std::sort(h.begin(), h.end());
        for (std::size_t k = 1; k < h.size(); ++k) max_gap = std::max(max_gap, h[k] - h[k - 1]);
    }
    const double half = std::max(max_gap, slices.row_spacing_mm) + 0.25;
    const auto to_patient = r.volume.geometry().index_to_patient();
    Stats a;
    double sum2 = 0.0;
    const auto& e = r.volume.geometry().extent;
    for (std::int64_t k = 0; k < e[2]; ++k)
        for (std::int64_t j = 0; j < e[1]; ++j)
            for (std::int64_t i = 0; i < e[0]; ++i) {
                const Vec3 p = to_patient.apply({double(i), double(j), double(k)});
                if (!planecast::testing::truth_at(slices, p)) continue;
                if (!flat_around(scene.anatomy, p, half)) continue;
                const double d = r.volume.at(i, j, k) - planecast::phantom::hu_at(scene.anatomy, p);
                sum2 += d * d, a.max = std::max(a.max, std::abs(d)), ++a.count;
            }
    a.rms = a.count ? std::sqrt(sum2 / double(a.count)) : 0.0;
    std::printf(
        "[ chain    ] %s: vs slices rms %.3f max %.3f HU (%lld); vs phantom rms %.3f max %.3f HU "
        "(%lld)\n",
        GetParam(), t.rms, t.max, (long long)t.count, a.rms, a.max, (long long)a.count);
    EXPECT_GT(t.count, 2000);
    EXPECT_LE(t.rms, 2.0);
    EXPECT_GT(a.count, 200);
    EXPECT_LE(a.rms, 2.0);
    EXPECT_LE(a.max, 15.0);
}

INSTANTIATE_TEST_SUITE_P(Scenes, PhantomChain,
                         ::testing::Values("tilt-plus15", "tilt-minus15", "tilt-plus25",
                                           "tilt-minus25", "irregular-spacing", "missing-slice",
                                           "oblique"),
                         [](const auto& param_info) {
                             std::string s = param_info.param;
                             std::replace(s.begin(), s.end(), '-', '_');
                             return s;
                         });

class RealSeries : public ::testing::TestWithParam<const char*> {};

TEST_P(RealSeries, ResamplesOntoAnOrthogonalGridEqualToTheAcquiredSlices) {
    const fs::path dir = fs::path(PLANECAST_SHARED_DIR) / "dicom" / GetParam();
    if (!fs::exists(dir)) GTEST_SKIP() << dir << " not present";
    const Imported im = import_largest(dir);
    ASSERT_EQ(std::size_t(im.series.volume.geometry().extent[2]), im.info.slices.size());
    const auto slices = describe(im);
    volume::ResampleOptions o;
    o.threads = 2;
    const volume::ResampleResult r = volume::resample(to_stack(im), o);
    expect_contains_slices(slices, r.volume.geometry());
    const TruthStats t = against_truth(slices, r.volume, 3);
    const auto& e = r.volume.geometry().extent;
    std::printf(
        "[ real     ] %s: output %lldx%lldx%lld, tilt %.2f deg, %zu warnings; vs slices rms %.3f "
        "max %.3f HU over %lld tissue voxels\n",
        GetParam(), (long long)e[0], (long long)e[1], (long long)e[2], r.transform.tilt_deg,
        r.warnings.size(), t.rms, t.max, (long long)t.count);
    for (const auto& w : r.warnings) std::printf("[ real     ]   warning: %s\n", w.c_str());
    EXPECT_GT(t.count, 10000);
    EXPECT_LE(t.rms, 2.0);
    if (std::string(GetParam()).find("missing") != std::string::npos) {
        ASSERT_EQ(r.transform.gaps.size(), 1u);
        EXPECT_NEAR(r.transform.gaps[0].gap_mm, 6.0, 0.01);
    }
    if (std::string(GetParam()).find("tilt") != std::string::npos) {
        EXPECT_NEAR(r.transform.tilt_deg, 18.5, 0.05);
    }
}

INSTANTIATE_TEST_SUITE_P(Shared, RealSeries,
                         ::testing::Values("ct_philips_head_tilt_minus18p5",
                                           "ct_tcia_pancreas_reversed_missing_slice"));
