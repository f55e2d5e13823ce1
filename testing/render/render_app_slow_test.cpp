// SPDX-License-Identifier: Apache-2.0 — testing/render/render_app_slow_test.cpp: planecast-render
// writes PNG and EXR with stats, identical images on 1 and 2 threads, and renders a DICOM folder.
#include "render_app_fixture.hpp"
#include <nlohmann/json.hpp>

namespace planecast_render_app {
namespace {

TEST_F(RenderApp, RendersPngAndExrWithStats) {
    write("s.json",
          scene(R"(, "effects": {"empty_space_skipping": true, "early_termination": 0.99})"));
    std::string out;
    ASSERT_EQ(run("--scene " + (dir / "s.json").string() + " --out " + (dir / "a.png").string() +
                      " --json --sampler plane",
                  nullptr, &out),
              0);
    EXPECT_TRUE(fs::exists(dir / "a.png"));
    const auto stats = nlohmann::json::parse(out);
    EXPECT_TRUE(stats.contains("samples")) << out;
    EXPECT_EQ(stats.at("sampler"), "plane") << out;
    ASSERT_EQ(run("--scene " + (dir / "s.json").string() + " --out " + (dir / "a.exr").string() +
                  " --step crossings --sampler plane --plane-interp paper --plane-family fewest"),
              0);
    EXPECT_TRUE(fs::exists(dir / "a.exr"));
}

TEST_F(RenderApp, OneAndTwoThreadsWriteIdenticalFiles) {
    write("s.json", scene(R"(, "effects": {"shading": true, "jitter": {"seed": 3}})"));
    for (const char* sampler : {"trilinear", "plane"}) {
        const std::string base = "--scene " + (dir / "s.json").string() + " --sampler " + sampler;
        ASSERT_EQ(run(base + " --threads 1 --out " + (dir / "t1.exr").string()), 0);
        ASSERT_EQ(run(base + " --threads 2 --out " + (dir / "t2.exr").string()), 0);
        ASSERT_EQ(run(base + " --threads 2 --out " + (dir / "t2.png").string()), 0);
        ASSERT_EQ(run(base + " --threads 1 --out " + (dir / "t1.png").string()), 0);
        // EXR headers carry a capture date: compare its pixels; PNG files byte for byte
        const auto a = planecast::imageio::read_image(dir / "t1.exr");
        const auto b = planecast::imageio::read_image(dir / "t2.exr");
        EXPECT_FALSE(a.f32.empty());
        EXPECT_TRUE(a.f32 == b.f32) << sampler;
        EXPECT_TRUE(bytes(dir / "t1.png") == bytes(dir / "t2.png")) << sampler;
    }
}

TEST_F(RenderApp, DicomFolderIsImportedAndResampledOnTheFly) {
    // A gantry-tilted CT: the scene's folder is de-sheared on the fly, and the image equals the
    // one rendered from planecast-import + planecast-resample --orient lps, byte for byte.
    const fs::path series =
        fs::path(PLANECAST_SHARED_DIR) / "dicom" / "ct_philips_head_tilt_minus18p5";
    if (!fs::is_directory(series)) GTEST_SKIP() << "no shared DICOM data at " << series;
    const fs::path bin = fs::path(PLANECAST_BINARY_DIR) / "bin";
    auto scene_for = [&](const fs::path& volume) {
        return planecast::testing::scene_json(volume.string(), 64, 64, R"(, "step": 0.8)");
    };
    write("folder.json", scene_for(series));
    std::string err;
    ASSERT_EQ(
        run("--scene " + (dir / "folder.json").string() + " --out " + (dir / "folder.png").string(),
            &err),
        0)
        << err;
    EXPECT_NE(err.find("imported and resampled"), std::string::npos) << err;
    EXPECT_NE(err.find("de-sheared a gantry tilt"), std::string::npos) << err;

    const std::string chain = (bin / "planecast-import").string() + " " + series.string() +
                              " --out " + (dir / "t.nrrd").string() + " 2>/dev/null && " +
                              (bin / "planecast-resample").string() + " " +
                              (dir / "t.nrrd").string() + " --orient lps --out " +
                              (dir / "lps.nrrd").string() + " 2>/dev/null";
    ASSERT_EQ(std::system(chain.c_str()), 0) << chain;
    write("file.json", scene_for(dir / "lps.nrrd"));
    ASSERT_EQ(
        run("--scene " + (dir / "file.json").string() + " --out " + (dir / "file.png").string()),
        0);
    const std::string a = bytes(dir / "folder.png"), b = bytes(dir / "file.png");
    EXPECT_FALSE(a.empty());
    EXPECT_TRUE(a == b) << "the on-the-fly import differs from the import + resample chain";
}

}  // namespace
}  // namespace planecast_render_app
