// SPDX-License-Identifier: Apache-2.0 — libs/dicom/test/slow/write_scenes_test.cpp: every shipped
// noise-free scene (except the paper-size ones) reads back, voxel by voxel, to the analytic
// phantom after the declared rescale and quantisation (issue 2, acceptance 3).
#include <filesystem>
#include <set>
#include <string>

#include "../write_readback.hpp"
#include <gtest/gtest.h>

#include <planecast/dicom/write.hpp>
#include <planecast/phantom/scene.hpp>

namespace {

namespace fs = std::filesystem;

std::vector<std::string> scene_names() {
    std::vector<std::string> out;
    for (const auto& e :
         fs::directory_iterator(fs::path(PLANECAST_SOURCE_DIR) / "data-synthetic" / "scenes")) {
        const std::string name = e.path().stem().string();
        if (e.path().extension() == ".json" && name.find("-paper") == std::string::npos)
            out.push_back(name);
    }
    std::sort(out.begin(), out.end());
    return out;
}

class WriteScene : public ::testing::TestWithParam<std::string> {};

TEST_P(WriteScene, ReadsBackToTheAnalyticPhantom) {
    const fs::path file =
        fs::path(PLANECAST_SOURCE_DIR) / "data-synthetic" / "scenes" / (GetParam() + ".json");
    const planecast::phantom::Scene scene = planecast::phantom::read_scene(file);
    if (scene.acquisition.noise_sd_hu > 0.0) GTEST_SKIP() << "noise: not a reproduction scene";
    const fs::path dir =
        fs::path(PLANECAST_BINARY_DIR) / "libs" / "dicom" / "write_scenes" / GetParam();
    fs::remove_all(dir);
    fs::create_directories(dir);
    const auto summary = planecast::dicom::write_study(scene, dir);

    // Every image of the main series (and the thick second series) is the phantom, exactly.
    std::size_t images = 0;
    std::set<std::string> sops;
    for (const auto& f : summary.files)
        for (const auto& img : planecast::test::read_images(dir / f.name)) {
            sops.insert(img.sop_uid + "/" + std::to_string(img.frame));
            if (img.image_type.find("LOCALIZER") != std::string::npos) continue;
            EXPECT_EQ(planecast::test::check_against_phantom(scene, img), 0) << f.name;
            ++images;
        }
    std::size_t expected = planecast::phantom::plan_slices(scene).size();
    if (scene.extras.second_series) expected += (scene.geometry.extent[2] + 1) / 2;
    EXPECT_EQ(images, expected);
    fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Shipped, WriteScene, ::testing::ValuesIn(scene_names()),
                         [](const ::testing::TestParamInfo<std::string>& param) {
                             std::string n = param.param;
                             for (char& c : n)
                                 if (c == '-') c = '_';
                             return n;
                         });

}  // namespace
