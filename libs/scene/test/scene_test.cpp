// SPDX-License-Identifier: Apache-2.0 — libs/scene/test/scene_test.cpp: strict scene parsing.
#include <string>

#include <gtest/gtest.h>

#include <planecast/core/error.hpp>
#include <planecast/scene/scene.hpp>

namespace planecast::scene {
namespace {

const char* kFull = R"({
  "volume": "head.nrrd",
  "camera": {"view": "anterior", "azimuth": 30, "elevation": 20, "projection": "orthographic"},
  "image": {"width": 64, "height": 48, "background": [0.1, 0.2, 0.3]},
  "transfer_function": "CT-Bone",
  "classification": "pre",
  "sampler": "plane", "plane_interp": "paper", "plane_family": "y",
  "step": 0.3,
  "mode": "composite",
  "effects": {
    "shading": {"ambient": 0.2, "diffuse": 0.7, "specular": 0.3, "power": 15},
    "gradient_opacity": true,
    "early_termination": 0.98,
    "empty_space_skipping": true,
    "jitter": {"seed": 5},
    "clip": {"box": {"min": [-50, -50, -50], "max": [50, 50, 50]},
             "planes": [{"point": [0, 0, 0], "normal": [1, 0, 0]}]}
  },
  "threads": 2
})";

Errc code_of(const std::string& text, std::string* msg = nullptr) {
    try {
        parse_scene(text, "s.json", "/data");
    } catch (const Error& e) {
        if (msg) *msg = e.what();
        return e.code();
    }
    return Errc::Internal;
}

TEST(Scene, ParsesEveryKey) {
    const Scene s = parse_scene(kFull, "s.json", "/data");
    EXPECT_EQ(s.volume, std::filesystem::path("/data/head.nrrd"));
    EXPECT_EQ(s.settings.width, 64);
    EXPECT_EQ(s.settings.height, 48);
    EXPECT_DOUBLE_EQ(s.settings.background[3], 1.0);
    EXPECT_EQ(s.settings.sampler, render::SamplerKind::Plane);
    EXPECT_EQ(s.settings.plane_interp, render::PlaneInterp::Paper);
    EXPECT_EQ(s.settings.plane_family, render::PlaneFamily::Y);
    EXPECT_EQ(s.settings.classification, render::Classification::Pre);
    EXPECT_DOUBLE_EQ(s.settings.step_mm, 0.3);
    EXPECT_TRUE(s.settings.effects.shading);
    EXPECT_DOUBLE_EQ(s.tf.shading.power, 15.0);
    EXPECT_EQ(*s.settings.effects.early_termination, 0.98);
    EXPECT_TRUE(s.settings.effects.empty_space_skipping);
    EXPECT_EQ(*s.settings.effects.jitter_seed, 5u);
    ASSERT_TRUE(s.settings.effects.clip_box);
    ASSERT_EQ(s.settings.effects.clip_planes.size(), 1u);
    EXPECT_EQ(s.settings.threads, 2);
    ASSERT_TRUE(s.camera.view);
    EXPECT_EQ(s.camera.projection, render::Projection::Orthographic);
}

// The scene text the report writes parses back to what it says
TEST(Scene, WrittenSceneTextParsesBack) {
    const std::string text = scene_json("volume.nrrd", "CT-Bone", "plane", 96, 0.5, true);
    const Scene s = parse_scene(text, "render-plane.json", "/r/scenes");
    EXPECT_EQ(s.volume, std::filesystem::path("/r/scenes/volume.nrrd"));
    EXPECT_EQ(s.settings.width, 96);
    EXPECT_EQ(s.settings.height, 96);
    EXPECT_EQ(s.settings.sampler, render::SamplerKind::Plane);
    EXPECT_DOUBLE_EQ(s.settings.step_mm, 0.5);
    EXPECT_TRUE(s.settings.effects.shading);
    EXPECT_EQ(*s.settings.effects.early_termination, 0.99);
    ASSERT_TRUE(s.camera.view);
    EXPECT_EQ(*s.camera.view, render::PatientView::Anterior);
    EXPECT_DOUBLE_EQ(s.camera.azimuth_deg, 30.0);
    EXPECT_DOUBLE_EQ(s.camera.elevation_deg, 20.0);
    // No shading, and an inline transfer function (a JSON object) as is
    const std::string inline_tf = R"({"name": "ramp", "scalar_opacity": [[100, 0], [900, 0.6]], )"
                                  R"("color": [[100, 0.25, 0.25, 0.25], [900, 1, 1, 1]]})";
    const Scene b = parse_scene(scene_json("v.nrrd", inline_tf, "trilinear", 32, 0.25, false),
                                "bench.json", "/b");
    EXPECT_EQ(b.settings.sampler, render::SamplerKind::Trilinear);
    EXPECT_DOUBLE_EQ(b.settings.step_mm, 0.25);
    EXPECT_FALSE(b.settings.effects.shading);
}

TEST(Scene, ConstantGradientOpacityIsDroppedWithANote) {
    // CT-Bone's gradient opacity is the constant 1 (Slicer's "4 0 1 255 1")
    const Scene s = parse_scene(kFull, "s.json", "/data");
    EXPECT_FALSE(s.settings.effects.gradient_opacity);
    EXPECT_FALSE(s.notes.empty());
}

TEST(Scene, UnknownKeysAreErrorsNamingTheKey) {
    std::string msg;
    EXPECT_EQ(code_of(R"({"volume": "v.nrrd", "transfer_function": "CT-Bone", "colour": 1})", &msg),
              Errc::BadInput);
    EXPECT_NE(msg.find("\"colour\""), std::string::npos) << msg;
    EXPECT_EQ(code_of(R"({"volume": "v.nrrd", "transfer_function": "CT-Bone",
                          "effects": {"clip": {"box": {"min": [0,0,0], "max": [1,1,1], "mid": 2}}}})",
                      &msg),
              Errc::BadInput);
    EXPECT_NE(msg.find("effects.clip.box.mid"), std::string::npos) << msg;
    EXPECT_EQ(
        code_of(R"({"volume": "v", "transfer_function": "CT-Bone", "camera": {"veiw": "left"}})",
                &msg),
        Errc::BadInput);
    EXPECT_NE(msg.find("camera.veiw"), std::string::npos) << msg;
}

TEST(Scene, MalformedJsonReportsLineAndColumn) {
    std::string msg;
    EXPECT_EQ(code_of("{\n  \"volume\": \"v.nrrd\",\n  \"step\": 0.3,,\n}", &msg), Errc::BadInput);
    EXPECT_NE(msg.find("s.json: line 3, column 15"), std::string::npos) << msg;
}

TEST(Scene, BadValuesAreRefused) {
    const std::string head = R"({"volume": "v.nrrd", "transfer_function": "CT-Bone", )";
    std::string msg;
    EXPECT_EQ(code_of(head + R"("step": 0})", &msg), Errc::BadInput);
    EXPECT_NE(msg.find("step"), std::string::npos);
    EXPECT_EQ(code_of(head + R"("step": -0.5})"), Errc::BadInput);
    EXPECT_EQ(code_of(head + R"("step": "crossings"})"), Errc::BadInput);  // needs plane
    EXPECT_EQ(code_of(head + R"("image": {"width": 20000, "height": 10}})"), Errc::LimitExceeded);
    EXPECT_EQ(code_of(head + R"("image": {"width": 16384, "height": 16385}})"),
              Errc::LimitExceeded);
    EXPECT_EQ(code_of(head + R"("sampler": "cubic"})", &msg), Errc::BadInput);
    EXPECT_NE(msg.find("cubic"), std::string::npos);
    EXPECT_EQ(code_of(R"({"volume": "v", "transfer_function": "CT-Nothing"})"), Errc::BadInput);
    EXPECT_EQ(code_of(R"({"transfer_function": "CT-Bone"})"), Errc::BadInput);
    EXPECT_EQ(code_of(head + R"("effects": {"early_termination": 1.5}})"), Errc::BadInput);
    EXPECT_EQ(code_of(head + R"("camera": {"eye": [0,0,0]}})"), Errc::BadInput);
}

// "mask": "body" asks the app for the body-masked copy (issue 30); "none" or absent: as is
TEST(Scene, MaskKey) {
    const std::string head = R"({"volume": "v.nrrd", "transfer_function": "CT-Bone", )";
    EXPECT_EQ(parse_scene(head + R"("mask": "body"})", "s.json", "/d").mask, "body");
    EXPECT_EQ(parse_scene(head + R"("mask": "none"})", "s.json", "/d").mask, "");
    EXPECT_EQ(parse_scene(kFull, "s.json", "/d").mask, "");
    std::string msg;
    EXPECT_EQ(code_of(head + R"("mask": "skin"})", &msg), Errc::BadInput);
    EXPECT_NE(msg.find("mask"), std::string::npos);
}

TEST(Scene, LookAtCameraResolves) {
    const Scene s = parse_scene(
        R"({"volume": "v", "transfer_function": "CT-MIP", "mode": "mip", "step": "crossings",
            "sampler": "plane",
            "camera": {"eye": [0, -400, 0], "target": [0, 0, 0], "up": [0, 0, 1], "fov": 40}})",
        "s.json", "/d");
    EXPECT_EQ(s.settings.step_mode, render::StepMode::Crossings);
    const render::Camera c = resolve_camera(s.camera, core::Geometry{});
    EXPECT_DOUBLE_EQ(c.eye.y, -400.0);
    EXPECT_DOUBLE_EQ(c.fov_y_deg, 40.0);
}

// Found by planecast_fuzz_scene's sibling: a number beyond double made nlohmann throw
// out_of_range.406, which escaped as an internal error (exit 70) instead of bad input.
TEST(Scene, NumberBeyondDoubleIsBadInputNamingTheFile) {
    std::string msg;
    EXPECT_EQ(
        code_of(R"({"volume": "v.nrrd", "transfer_function": "CT-Bone", "step": 1e400})", &msg),
        Errc::BadInput);
    EXPECT_NE(msg.find("s.json"), std::string::npos) << msg;
}

}  // namespace
}  // namespace planecast::scene
