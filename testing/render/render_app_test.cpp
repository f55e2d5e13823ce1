// SPDX-License-Identifier: Apache-2.0 — testing/render/render_app_test.cpp: planecast-render on
// bad input: one clear line, a non-zero exit, no partial image.
#include <algorithm>

#include "render_app_fixture.hpp"
#include <nlohmann/json.hpp>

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

TEST_F(RenderApp, JsonStatsEscapeAQuoteAndABackslashInTheOutputPath) {
    // issue 13: the --json line is built by the JSON library, so an output path holding a quote
    // and a backslash comes out as valid JSON, the same path when parsed back
    write("s.json", scene());
    const fs::path out = dir / "a\"b\\c.png";
    std::string err, so;
    ASSERT_EQ(run("--scene " + (dir / "s.json").string() + " --out '" + out.string() + "' --json",
                  &err, &so),
              0)
        << err;
    ASSERT_TRUE(fs::exists(out));
    nlohmann::json j;
    ASSERT_NO_THROW(j = nlohmann::json::parse(so)) << so;
    EXPECT_EQ(j.at("out").get<std::string>(), out.string()) << so;
    EXPECT_EQ(j.at("width").get<int>(), 48);
    EXPECT_EQ(j.at("seconds_all").size(), 1u);
    EXPECT_EQ(std::count(so.begin(), so.end(), '\n'), 1) << "one line: " << so;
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

// Issue 19, point 11: --threads has the range of the scene's "threads" key
TEST_F(RenderApp, ThreadsFlagBeyondTheSceneKeyRangeIsRefused) {
    write("s.json", scene());
    std::string err;
    for (const char* t : {"100000", "1025", "-2"}) {
        EXPECT_EQ(run("--scene " + (dir / "s.json").string() + " --out " +
                          (dir / "x.png").string() + " --threads " + t + " --json",
                      &err),
                  2)
            << t;
        expect_one_line(err, "--threads: must be in [0, 1024]");
        EXPECT_FALSE(fs::exists(dir / "x.png")) << t;
    }
    // The scene key refuses the same value
    write("t.json", scene(R"(, "threads": 100000)"));
    EXPECT_EQ(
        run("--scene " + (dir / "t.json").string() + " --out " + (dir / "x.png").string(), &err),
        7);
    expect_one_line(err, "\"threads\" must be in [0, 1024]");
    std::string out;
    ASSERT_EQ(run("--scene " + (dir / "s.json").string() + " --out " + (dir / "x.png").string() +
                      " --threads 2 --json",
                  &err, &out),
              0)
        << err;
    EXPECT_EQ(nlohmann::json::parse(out).at("threads").get<int>(), 2) << out;
}

// Issue 19, point 9: a top-down look-at with the default up renders (anterior up); an up given
// parallel to the view and an absurd zoom are scene errors (exit 7) naming the file and key
TEST_F(RenderApp, TopDownLookAtWithTheDefaultUpRendersAndCameraErrorsNameTheKey) {
    const std::string body = R"({"volume": "vol.nrrd", "transfer_function": "CT-Bone",
        "image": {"width": 32, "height": 32}, "step": 0.5, "camera": )";
    write("top.json", body + R"({"eye": [11.5, 11.4, 400], "target": [11.5, 11.4, 0]}})");
    std::string err;
    ASSERT_EQ(run("--scene " + (dir / "top.json").string() + " --out " + (dir / "top.png").string(),
                  &err),
              0)
        << err;
    EXPECT_TRUE(fs::exists(dir / "top.png"));
    // The same as asking for anterior (-P) up explicitly
    write("up.json", body + R"({"eye": [11.5, 11.4, 400], "target": [11.5, 11.4, 0],
                                "up": [0, -1, 0]}})");
    ASSERT_EQ(
        run("--scene " + (dir / "up.json").string() + " --out " + (dir / "up.png").string(), &err),
        0)
        << err;
    EXPECT_EQ(bytes(dir / "top.png"), bytes(dir / "up.png"));
    write("par.json", body + R"({"eye": [0, 0, 400], "target": [0, 0, 0], "up": [0, 0, 2]}})");
    EXPECT_EQ(
        run("--scene " + (dir / "par.json").string() + " --out " + (dir / "x.png").string(), &err),
        7);
    expect_one_line(err, "par.json");
    EXPECT_NE(err.find("camera.up"), std::string::npos) << err;
    write("same.json", body + R"({"eye": [1, 2, 3], "target": [1, 2, 3]}})");
    EXPECT_EQ(
        run("--scene " + (dir / "same.json").string() + " --out " + (dir / "x.png").string(), &err),
        7);
    expect_one_line(err, "camera.eye");
    write("zoom.json", body + R"({"view": "anterior", "zoom": 1e-300}})");
    EXPECT_EQ(
        run("--scene " + (dir / "zoom.json").string() + " --out " + (dir / "x.png").string(), &err),
        7);
    expect_one_line(err, "\"camera.zoom\" must be in [0.001, 1000]");
    EXPECT_FALSE(fs::exists(dir / "x.png"));
}

}  // namespace
}  // namespace planecast_render_app
