// SPDX-License-Identifier: Apache-2.0 — testing/render/golden_test.cpp: golden images (issue 13
// point 4). Small renders of the head phantom — both samplers, every mode (composite plain and
// shaded, MIP, MinIP, average), 64 × 64 — compared with the linear float EXRs committed in
// testing/render/goldens/ at max |Δ| ≤ 1e-5 per channel, so a silent change of the image shows.
// The renderer's kernels may be rewritten (SIMD, scheduling) but must keep these images: 1e-5 is
// float rounding, not a visible difference. After an intended change of the image:
//   cmake --build build --target update-goldens    (rewrites the files; review and commit them)
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include <planecast/core/volume.hpp>
#include <planecast/imageio/image.hpp>
#include <planecast/phantom/phantom.hpp>
#include <planecast/render/camera.hpp>
#include <planecast/render/render.hpp>

namespace {

namespace fs = std::filesystem;
namespace render = planecast::render;
namespace imageio = planecast::imageio;
using planecast::core::Volume;

constexpr double kTolerance = 1e-5;  // max |Δ| per linear float channel
constexpr int kSize = 64;

const Volume& head() {
    static const Volume v = [] {
        planecast::core::Geometry g;
        g.extent = {40, 44, 40};
        g.spacing = {5.0, 5.0, 5.5};
        g.origin = {-0.5 * 39 * 5.0, -0.5 * 43 * 5.0, -0.5 * 39 * 5.5};
        return planecast::phantom::sample(planecast::phantom::Anatomy::Head, g);
    }();
    return v;
}

planecast::window::TransferFunction soft_tf() {
    planecast::window::TransferFunction tf;
    tf.opacity = {{-150, 0.0}, {20, 0.02}, {60, 0.04}, {150, 0.1}, {300, 0.35}, {1000, 0.8}};
    tf.color = {{-1000, 0.0, 0.0, 0.0},
                {-150, 0.55, 0.25, 0.15},
                {20, 0.85, 0.55, 0.45},
                {300, 0.9, 0.25, 0.2},
                {1000, 1, 1, 0.95}};
    tf.shading = {true, 0.2, 0.7, 0.3, 15.0};
    return tf;
}

struct Golden {
    std::string name;
    render::SamplerKind sampler;
    render::Mode mode;
    bool shading = false;
};

class Goldens : public ::testing::TestWithParam<Golden> {};

TEST_P(Goldens, ImageMatchesTheCommittedGolden) {
    const Golden& g = GetParam();
    render::Renderer r(head());
    const render::Camera cam = render::patient_view_camera(
        head().geometry(), render::PatientView::Anterior, 30, 20, render::Projection::Orthographic);
    render::RenderSettings s;
    s.width = s.height = kSize;
    s.sampler = g.sampler;
    s.mode = g.mode;
    s.step_mm = 1.0;
    s.effects.shading = g.shading;
    // MinIP over the whole box is the air around the head: look inside the skull instead.
    if (g.mode == render::Mode::Minip)
        s.effects.clip_box = render::ClipBox{{-35, -35, -35}, {35, 35, 35}};
    s.threads = 2;
    const render::RenderResult img = r.render(cam, soft_tf(), s);

    const fs::path file =
        fs::path(PLANECAST_SOURCE_DIR) / "testing" / "render" / "goldens" / (g.name + ".exr");
    if (const char* u = std::getenv("PLANECAST_UPDATE_GOLDENS"); u && std::string(u) == "1") {
        imageio::Image out = imageio::Image::make(kSize, kSize, 4, imageio::PixelType::F32);
        out.f32 = img.rgba;
        fs::create_directories(file.parent_path());
        imageio::write_image(file, out);
        std::printf("golden %s: written %s\n", g.name.c_str(), file.c_str());
        return;
    }
    ASSERT_TRUE(fs::exists(file)) << file
                                  << " missing: cmake --build BUILD --target update-goldens";
    const imageio::Image want = imageio::read_image(file);
    ASSERT_EQ(want.type, imageio::PixelType::F32);
    ASSERT_EQ(want.width, kSize);
    ASSERT_EQ(want.height, kSize);
    ASSERT_EQ(want.channels, 4);
    ASSERT_EQ(want.f32.size(), img.rgba.size());
    double worst = 0, energy = 0;
    std::size_t at = 0;
    for (std::size_t i = 0; i < img.rgba.size(); ++i) {
        const double d = std::abs(static_cast<double>(img.rgba[i]) - want.f32[i]);
        if (d > worst) worst = d, at = i;
        energy += std::abs(want.f32[i]);
    }
    // A golden that is all zeros would compare equal to any blank image: it must show the head.
    EXPECT_GT(energy, 10.0) << file << " is (nearly) blank";
    std::printf("golden %s: max |diff| %.3g (tolerance %.0e)\n", g.name.c_str(), worst, kTolerance);
    EXPECT_LE(worst, kTolerance) << g.name << ": pixel (" << (at / 4) % kSize << ", "
                                 << (at / 4) / kSize << ") channel " << at % 4 << " differs from "
                                 << file << "; if the change is intended: cmake --build BUILD "
                                 << "--target update-goldens, then review and commit the images";
}

INSTANTIATE_TEST_SUITE_P(
    BothSamplersEveryMode, Goldens,
    ::testing::Values(
        Golden{"trilinear_composite", render::SamplerKind::Trilinear, render::Mode::Composite},
        Golden{"trilinear_composite_shaded", render::SamplerKind::Trilinear,
               render::Mode::Composite, true},
        Golden{"trilinear_mip", render::SamplerKind::Trilinear, render::Mode::Mip},
        Golden{"trilinear_minip", render::SamplerKind::Trilinear, render::Mode::Minip},
        Golden{"trilinear_average", render::SamplerKind::Trilinear, render::Mode::Average},
        Golden{"plane_composite", render::SamplerKind::Plane, render::Mode::Composite},
        Golden{"plane_composite_shaded", render::SamplerKind::Plane, render::Mode::Composite, true},
        Golden{"plane_mip", render::SamplerKind::Plane, render::Mode::Mip},
        Golden{"plane_minip", render::SamplerKind::Plane, render::Mode::Minip},
        Golden{"plane_average", render::SamplerKind::Plane, render::Mode::Average}),
    [](const auto& p) { return p.param.name; });

}  // namespace
