// SPDX-License-Identifier: Apache-2.0 — testing/render/render_app_test.cpp: planecast-render on
// bad input: one clear line, a non-zero exit, no partial image.
#include "render_app_fixture.hpp"

namespace planecast_render_app {
namespace {

TEST_F(RenderApp, MalformedJsonNamesLineAndColumn) {
    write("bad.json", "{\n  \"volume\": \"vol.nrrd\",\n  \"step\": 0.3,,\n}\n");
    std::string err;
    EXPECT_NE(
        run("--scene " + (dir / "bad.json").string() + " --out " + (dir / "x.png").string(), &err),
        0);
    expect_one_line(err, "line 3, column 15");
    EXPECT_FALSE(fs::exists(dir / "x.png"));
}

TEST_F(RenderApp, UnknownKeyIsNamed) {
    write("s.json", scene(R"(, "effects": {"shadows": true})"));
    std::string err;
    EXPECT_EQ(
        run("--scene " + (dir / "s.json").string() + " --out " + (dir / "x.png").string(), &err),
        7);
    expect_one_line(err, "effects.shadows");
    EXPECT_FALSE(fs::exists(dir / "x.png"));
}

TEST_F(RenderApp, NonPositiveStepIsRefused) {
    write("s.json", scene());
    std::string err;
    EXPECT_NE(run("--scene " + (dir / "s.json").string() + " --out " + (dir / "x.png").string() +
                      " --step 0",
                  &err),
              0);
    expect_one_line(err, "--step");
    write("z.json", R"({"volume": "vol.nrrd", "transfer_function": "CT-Bone", "step": -1})");
    EXPECT_NE(
        run("--scene " + (dir / "z.json").string() + " --out " + (dir / "x.png").string(), &err),
        0);
    expect_one_line(err, "step");
    EXPECT_FALSE(fs::exists(dir / "x.png"));
}

TEST_F(RenderApp, ImageLargerThanTheLimitIsRefused) {
    write("s.json", scene());
    std::string err;
    EXPECT_EQ(run("--scene " + (dir / "s.json").string() + " --out " + (dir / "x.png").string() +
                      " --size 20000x20000",
                  &err),
              8);
    expect_one_line(err, "exceeds the limit");
    write("big.json", R"({"volume": "vol.nrrd", "transfer_function": "CT-Bone",
                          "image": {"width": 16384, "height": 16385}})");
    EXPECT_EQ(
        run("--scene " + (dir / "big.json").string() + " --out " + (dir / "x.png").string(), &err),
        8);
    expect_one_line(err, "exceeds the limit");
    EXPECT_FALSE(fs::exists(dir / "x.png"));
}

TEST_F(RenderApp, AVolumeFileThatIsNotAGriddedVolumeIsRefused) {
    write("vol2.nrrd", "this is not a volume\n");
    write("s.json", R"({"volume": "vol2.nrrd", "transfer_function": "CT-Bone"})");
    std::string err;
    EXPECT_NE(
        run("--scene " + (dir / "s.json").string() + " --out " + (dir / "x.png").string(), &err),
        0);
    expect_one_line(err, "vol2.nrrd");
    EXPECT_FALSE(fs::exists(dir / "x.png"));
    write("m.json", R"({"volume": "missing.nrrd", "transfer_function": "CT-Bone"})");
    EXPECT_NE(
        run("--scene " + (dir / "m.json").string() + " --out " + (dir / "x.png").string(), &err),
        0);
    expect_one_line(err, "missing.nrrd");
    EXPECT_NE(
        run("--scene " + (dir / "nothere.json").string() + " --out " + (dir / "x.png").string(),
            &err),
        0);
    expect_one_line(err, "nothere.json");
    EXPECT_FALSE(fs::exists(dir / "x.png"));
}

}  // namespace
}  // namespace planecast_render_app
