// SPDX-License-Identifier: Apache-2.0 — testing/render/render_app_slow_test.cpp: planecast-render
// writes PNG and EXR with stats, and identical images on 1 and 2 threads.
#include "render_app_fixture.hpp"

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
    EXPECT_NE(out.find("\"samples\""), std::string::npos) << out;
    EXPECT_NE(out.find("\"sampler\": \"plane\""), std::string::npos) << out;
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

}  // namespace
}  // namespace planecast_render_app
