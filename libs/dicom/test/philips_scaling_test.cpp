// SPDX-License-Identifier: Apache-2.0 — libs/dicom/test/philips_scaling_test.cpp: Philips MR
// scaling (issue 11 point 5). Display (the default) is the public rescale; Float is the private
// precise value (stored · RS + RI) / (RS · SS), SS = MRScaleSlope (2005,100E), as dcm2niix
// writes it; the choice is recorded in the sidecar. A phantom given Philips' private tag, and the
// shared Philips enhanced MR against dcm2niix's reference NIfTI.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "synthetic_fixture.hpp"
#include <dcmtk/dcmdata/dctk.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <planecast/dicom/report_json.hpp>
#include <planecast/dicom/series.hpp>
#include <planecast/dicom/write.hpp>
#include <planecast/phantom/scene.hpp>

namespace {

namespace fs = std::filesystem;
using namespace planecast;
using namespace planecast::dicom;

std::vector<float> values(const ImportedSeries& im) {
    std::vector<float> v;
    const auto& e = im.volume.geometry().extent;
    for (std::int64_t k = 0; k < e[2]; ++k)
        for (std::int64_t j = 0; j < e[1]; ++j)
            for (std::int64_t i = 0; i < e[0]; ++i)
                v.push_back(static_cast<float>(im.volume.at(i, j, k)));
    return v;
}

}  // namespace

TEST(PhilipsScaling, PhantomWithPrivateScaleSlopeIsDisplayByDefaultAndFloatOnRequest) {
    test::TempDir dir;
    const auto scene = phantom::parse_scene(
        R"({"phantom": "head", "geometry": {"extent": [16, 16, 4], "spacing": [12, 12, 10]},
            "storage": {"rescale_intercept": -1024, "rescale_slope": 2}})",
        "philips", "philips-scale");
    write_study(scene, dir.path(), 2);
    // Philips MR: Manufacturer, the private creator and MRScaleSlope SS = 0.25
    for (const auto& e : fs::directory_iterator(dir.path())) {
        DcmFileFormat f;
        ASSERT_TRUE(f.loadFile(e.path().c_str()).good());
        ASSERT_TRUE(f.loadAllDataIntoMemory().good());  // saved over the file it came from
        DcmDataset& ds = *f.getDataset();
        ASSERT_TRUE(ds.putAndInsertString(DCM_Manufacturer, "Philips Medical Systems").good());
        ASSERT_TRUE(
            ds.putAndInsertString(DcmTag(0x2005, 0x0010, EVR_LO), "Philips MR Imaging DD 001")
                .good());
        auto* ss = new DcmFloatingPointSingle(DcmTag(0x2005, 0x100E, EVR_FL));
        ASSERT_TRUE(ss->putFloat32(0.25f).good());
        ASSERT_TRUE(ds.insert(ss, true).good());
        ASSERT_TRUE(f.saveFile(e.path().c_str(), EXS_LittleEndianExplicit).good());
    }
    ScanReport report;
    const auto all = scan(dir.path(), report);
    ASSERT_EQ(all.size(), 1u);
    const auto display = import_series(all.front());
    ImportOptions o;
    o.philips_scaling = PhilipsScaling::Float;
    const auto floated = import_series(all.front(), o);
    EXPECT_EQ(display.philips_scaling, "display");
    EXPECT_EQ(floated.philips_scaling, "float");
    // FP = (PV·RS + RI) / (RS·SS) = display / (2 · 0.25) = 2 × display
    const auto a = values(display), b = values(floated);
    ASSERT_EQ(a.size(), b.size());
    double worst = 0.0;
    for (std::size_t n = 0; n < a.size(); ++n)
        worst = std::max(worst, std::abs(double(b[n]) - 2.0 * double(a[n])));
    std::printf("[ philips  ] phantom: float = 2 x display within %.3g\n", worst);
    EXPECT_LE(worst, 1e-3);
    EXPECT_EQ(nlohmann::json::parse(sidecar_json(display))["philips_scaling"], "display");
    EXPECT_EQ(nlohmann::json::parse(sidecar_json(floated))["philips_scaling"], "float");
}

TEST(PhilipsScaling, SharedEnhancedMrFloatEqualsDcm2niix) {
    const fs::path dir =
        fs::path(PLANECAST_SHARED_DIR) / "dicom" / "mr_philips_enhanced_multiframe_fmap";
    const fs::path ref = fs::path(PLANECAST_SHARED_DIR) / "reference" /
                         "mr_philips_enhanced_multiframe_fmap" /
                         "mr_philips_enhanced_multiframe_fmap_WIP_B0_NS_20180526150245_801_e1.nii";
    if (!fs::exists(dir) || !fs::exists(ref)) GTEST_SKIP() << "shared Philips series not present";
    // dcm2niix's magnitude image: int16 voxels with scl_slope/scl_inter (NIfTI-1, little endian)
    std::ifstream f(ref, std::ios::binary);
    const std::string bytes{std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
    ASSERT_GT(bytes.size(), 352u);
    float vox_offset = 0, slope = 0, inter = 0;
    short datatype = 0, dim[8];
    std::memcpy(dim, bytes.data() + 40, sizeof dim);
    std::memcpy(&datatype, bytes.data() + 70, 2);
    std::memcpy(&vox_offset, bytes.data() + 108, 4);
    std::memcpy(&slope, bytes.data() + 112, 4);
    std::memcpy(&inter, bytes.data() + 116, 4);
    ASSERT_EQ(datatype, 4);  // int16
    const std::size_t n = std::size_t(dim[1]) * dim[2] * dim[3];
    ASSERT_GE(bytes.size(), std::size_t(vox_offset) + 2 * n);
    std::vector<float> theirs(n);
    for (std::size_t i = 0; i < n; ++i) {
        std::int16_t v;
        std::memcpy(&v, bytes.data() + std::size_t(vox_offset) + 2 * i, 2);
        theirs[i] = float(v * double(slope) + inter);
    }

    ScanReport report;
    const auto all = scan(dir, report);
    // The magnitude series: dcm2niix's e1 (public rescale slope 1.27985)
    const auto it = std::find_if(all.begin(), all.end(), [](const SeriesInfo& s) {
        return std::abs(s.meta.rescale_slope - 1.27985) < 1e-4;
    });
    ASSERT_NE(it, all.end());
    ImportOptions o;
    o.philips_scaling = PhilipsScaling::Float;
    const auto floated = import_series(*it, o);
    const auto display = import_series(*it);
    auto ours = values(floated), shown = values(display);
    ASSERT_EQ(ours.size(), theirs.size());
    std::sort(ours.begin(), ours.end());
    std::sort(theirs.begin(), theirs.end());
    double worst = 0.0;
    for (std::size_t i = 0; i < n; ++i)
        worst = std::max(worst, std::abs(double(ours[i]) - theirs[i]) /
                                    std::max(1.0, std::abs(double(theirs[i]))));
    const double max_display = *std::max_element(shown.begin(), shown.end());
    std::printf(
        "[ philips  ] %s series %d: float vs dcm2niix (sorted values) max relative difference "
        "%.3g; max float %.6g vs display %.6g (factor %.4g); sidecar philips_scaling \"%s\"\n",
        dir.filename().c_str(), it->index, worst, double(ours.back()), max_display,
        double(ours.back()) / max_display, floated.philips_scaling.c_str());
    EXPECT_LE(worst, 1e-4);
    EXPECT_EQ(display.philips_scaling, "display");
}
