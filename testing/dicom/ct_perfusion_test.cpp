// SPDX-License-Identifier: Apache-2.0 — testing/dicom/ct_perfusion_test.cpp: a 4-D CT perfusion
// phantom (issue 31) through scan and import: every time point equal, voxel for voxel, to
// dcm2niix's 4-D NIfTI (run at test time, argv, no shell), and the arterial and tissue
// time–attenuation curves recovered.
#include "ct_perfusion.hpp"

#include <string>

#include "reference_compare.hpp"
#include "synthetic_fixture.hpp"
#include <gtest/gtest.h>

#include <planecast/dicom/series.hpp>
#include <planecast/testing/process.hpp>

namespace {

namespace fs = std::filesystem;
using namespace planecast::dicom;
using namespace planecast::dicom::test;

TEST(CtPerfusionPhantom, EveryTimePointEqualsDcm2niixAndTheCurvesAreRecovered) {
    if (planecast::testing::run_argv({"dcm2niix", "-v"}, "/dev/null") < 0)
        GTEST_SKIP() << "dcm2niix absent";
    TempDir in, out;
    CtPerfusion p;
    write_ct_perfusion(in.path(), p);
    ScanReport report;
    const auto series = scan(in.path(), report);
    ASSERT_EQ(series.size(), 1u);
    ASSERT_EQ(series[0].time_points.size(), static_cast<std::size_t>(p.times));
    ImportOptions opt;
    opt.time_point = kAllTimePoints;
    const ImportedSeries im = import_series(series[0], opt);

    ASSERT_EQ(planecast::testing::run_argv({"dcm2niix", "-z", "n", "-b", "n", "-f", "ref", "-o",
                                            out.path().string(), in.path().string()},
                                           "/dev/null"),
              0);
    const Nifti ref = read_nifti(out.path() / "ref.nii");
    ASSERT_EQ(ref.volumes, p.times);
    for (int t = 0; t < p.times; ++t) {
        SCOPED_TRACE("time point " + std::to_string(t));
        const planecast::core::Volume v = time_point_volume(im, t);
        expect_matches(v, ref.volume(t), Compare::Full);
        // Time–attenuation curves: the artery's and the tissue's mean, within 0.5 HU (the
        // stored values are the curves rounded to whole HU)
        double artery = 0, tissue = 0;
        int na = 0, nt = 0;
        for (std::int64_t k = 0; k < p.slices; ++k)
            for (int y = 0; y < p.size; ++y)
                for (int x = 0; x < p.size; ++x) {
                    const double hu = v.at(x, y, k);
                    if (p.in_artery(x, y))
                        artery += hu, ++na;
                    else if (p.hu(x, y, 0.0) > -500)
                        tissue += hu, ++nt;
                }
        const double ts = *im.time_points[static_cast<std::size_t>(t)].time_s;
        EXPECT_NEAR(ts, p.interval_s * t, 1e-6);
        EXPECT_NEAR(artery / na, p.artery_hu + p.artery(ts), 0.5);
        EXPECT_NEAR(tissue / nt, p.tissue_hu + p.tissue(ts), 0.5);
    }
}

}  // namespace
