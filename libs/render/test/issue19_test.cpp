// SPDX-License-Identifier: Apache-2.0 — libs/render/test/issue19_test.cpp: regression tests of
// issue 19 points 3–6: empty-space skipping on a one-slice (and 1×1×1) volume and with the
// paper's formula keeps the image, paper + pre-classification writes valid premultiplied pixels,
// a TF with far end nodes keeps a fine lookup table, an empty TF is refused.
#include <cmath>
#include <cstdint>
#include <cstring>

#include "test_util.hpp"
#include <gtest/gtest.h>

#include <planecast/core/error.hpp>

namespace planecast::render::test {
namespace {

float max_diff(const RenderResult& a, const RenderResult& b) {
    float m = 0;
    for (std::size_t i = 0; i < a.rgba.size(); ++i)
        m = std::max(m, std::abs(a.rgba[i] - b.rgba[i]));
    return m;
}

// A deterministic value in [0, 1) per voxel.
double hash01(double i, double j, double k) {
    std::uint64_t z = static_cast<std::uint64_t>(i) * 73856093u ^
                      static_cast<std::uint64_t>(j) * 19349663u ^
                      static_cast<std::uint64_t>(k) * 83492791u;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * (1.0 / 9007199254740992.0);
}

const PatientView kViews[] = {PatientView::Superior, PatientView::Inferior, PatientView::Anterior,
                              PatientView::Left};

// Issue 19.3: a volume one slice thick (and a 1×1×1 volume) renders the same with skipping,
// from every side, for every sampler configuration.
TEST(Issue19, SkippingKeepsAOneSliceVolume) {
    const core::Volume slice =
        make_field({40, 36, 1}, {0.7, 0.7, 2.0}, [](double i, double j, double) {
            const double r = std::hypot(i - 19.5, j - 17.0);
            return 1400.0 * std::exp(-r * r / 80.0) - 1000.0;
        });
    const core::Volume one =
        make_field({1, 1, 1}, {1.0, 1.0, 1.0}, [](double, double, double) { return 300.0; });
    const window::TransferFunction tf = ramp_tf(-200.0, 400.0, 0.8);
    for (const core::Volume* vol : {&slice, &one}) {
        Renderer r(*vol);
        for (const SamplerConfig& cfg : all_configs()) {
            for (PatientView view : kViews) {
                for (double az : {0.0, 25.0}) {
                    for (Mode mode : {Mode::Composite, Mode::Mip}) {
                        RenderSettings s = cfg.settings(0.1);
                        s.width = 24, s.height = 20;
                        s.mode = mode;
                        const Camera cam = patient_view_camera(vol->geometry(), view, az, 15.0,
                                                               Projection::Perspective);
                        const RenderResult plain = r.render(cam, tf, s);
                        s.effects.empty_space_skipping = true;
                        const RenderResult skip = r.render(cam, tf, s);
                        EXPECT_LT(max_diff(plain, skip), 2e-4f)
                            << cfg.name << " " << to_string(view) << " az " << az << " "
                            << to_string(mode) << " extent " << vol->geometry().extent[0];
                    }
                }
            }
        }
    }
}

// A fat/air volume (values -1000 and -100 at random): every macro cell's max is -100 HU, but the
// 3-vertex formula reaches 2·max − min = +800 HU inside it.
core::Volume fat_air() {
    return make_field({30, 28, 26}, {1.0, 1.0, 1.2}, [](double i, double j, double k) {
        return hash01(i, j, k) < 0.5 ? -1000.0 : -100.0;
    });
}

// Issue 19.4: skipping with `plane_interp: paper` keeps the image (composite within 2e-4; MIP and
// MinIP skipping are exact).
TEST(Issue19, SkippingWithPaperInterpolationKeepsTheImage) {
    const core::Volume vol = fat_air();
    Renderer r(vol);
    window::TransferFunction tf;
    tf.name = "dense";
    tf.opacity = {{0.0, 0.0}, {200.0, 0.6}};
    tf.color = {{0.0, 1.0, 0.5, 0.2}, {200.0, 1.0, 1.0, 1.0}};
    for (bool crossings : {false, true}) {
        for (Mode mode : {Mode::Composite, Mode::Mip, Mode::Minip}) {
            RenderSettings s;
            s.width = 32, s.height = 28;
            s.sampler = SamplerKind::Plane;
            s.plane_interp = PlaneInterp::Paper;
            s.step_mode = crossings ? StepMode::Crossings : StepMode::Millimetres;
            s.step_mm = 0.25;
            s.mode = mode;
            const Camera cam = patient_view_camera(vol.geometry(), PatientView::Anterior, 30.0,
                                                   20.0, Projection::Perspective);
            const RenderResult plain = r.render(cam, tf, s);
            s.effects.empty_space_skipping = true;
            const RenderResult skip = r.render(cam, tf, s);
            if (mode == Mode::Composite) {
                EXPECT_LT(max_diff(plain, skip), 2e-4f) << "crossings " << crossings;
                // The case is real: the formula does reach the opaque range here
                float amax = 0;
                for (std::size_t i = 3; i < plain.rgba.size(); i += 4)
                    amax = std::max(amax, plain.rgba[i]);
                EXPECT_GT(amax, 0.0f);
            } else {
                EXPECT_TRUE(same_bits(plain, skip)) << to_string(mode) << " " << crossings;
            }
        }
    }
}

// Issue 19.5: paper + pre-classification: every pixel a valid premultiplied colour
// (0 <= rgb <= alpha <= 1), on voxels alternating between red and blue opaque tissue.
TEST(Issue19, PaperWithPreClassificationWritesValidPixels) {
    const core::Volume vol =
        make_field({30, 28, 26}, {1.0, 1.0, 1.2}, [](double i, double j, double k) {
            const double h = hash01(i, j, k);
            return h < 0.4 ? 0.0 : (h < 0.8 ? 1000.0 : 500.0);
        });
    Renderer r(vol);
    window::TransferFunction tf;
    tf.name = "red-blue";
    tf.opacity = {{0.0, 0.9}, {500.0, 0.05}, {1000.0, 0.9}};
    tf.color = {{0.0, 1.0, 0.0, 0.0}, {500.0, 0.0, 1.0, 0.0}, {1000.0, 0.0, 0.0, 1.0}};
    for (bool crossings : {false, true}) {
        RenderSettings s;
        s.width = 32, s.height = 28;
        s.sampler = SamplerKind::Plane;
        s.plane_interp = PlaneInterp::Paper;
        s.classification = Classification::Pre;
        s.step_mode = crossings ? StepMode::Crossings : StepMode::Millimetres;
        s.step_mm = 0.3;
        s.background = {0, 0, 0, 0};
        const Camera cam = patient_view_camera(vol.geometry(), PatientView::Anterior, 30.0, 20.0,
                                               Projection::Perspective);
        const RenderResult res = r.render(cam, tf, s);
        int bad = 0;
        for (std::size_t p = 0; p < res.rgba.size(); p += 4) {
            const float a = res.rgba[p + 3];
            bool ok = std::isfinite(a) && a >= 0.0f && a <= 1.0f + 1e-6f;
            for (int c = 0; c < 3; ++c)
                ok = ok && std::isfinite(res.rgba[p + c]) && res.rgba[p + c] >= 0.0f &&
                     res.rgba[p + c] <= a + 1e-5f;
            bad += ok ? 0 : 1;
        }
        EXPECT_EQ(bad, 0) << "crossings " << crossings;
    }
}

// Issue 19.6: end nodes at ±1e9 HU (constant beyond the real ramp) give the image of the same TF
// without them, and no warning; a TF that really varies over 2e9 HU warns.
TEST(Issue19, FarTransferFunctionEndNodesKeepAFineLookupTable) {
    const core::Volume vol =
        make_field({24, 22, 20}, {1.0, 1.1, 1.3}, [](double i, double j, double k) {
            const double r = std::hypot(i - 11.5, j - 10.0, k - 9.0);
            return 1600.0 * std::exp(-r * r / 60.0) - 1000.0;
        });
    Renderer r(vol);
    window::TransferFunction near;
    near.name = "near";
    near.opacity = {{-100.0, 0.0}, {150.0, 0.3}, {300.0, 0.9}};
    near.color = {{-100.0, 0.8, 0.4, 0.3}, {300.0, 1.0, 0.95, 0.9}};
    window::TransferFunction far = near;
    far.name = "far";
    far.opacity.insert(far.opacity.begin(), {-1e9, 0.0});
    far.opacity.push_back({1e9, 0.9});
    far.color.insert(far.color.begin(), {-1e9, 0.8, 0.4, 0.3});
    far.color.push_back({1e9, 1.0, 0.95, 0.9});
    EXPECT_FALSE(window::build_lut(far).coarse);
    EXPECT_LE(1.0 / window::build_lut(far).inv_step, 1.0);
    for (SamplerKind k : {SamplerKind::Trilinear, SamplerKind::Plane}) {
        RenderSettings s;
        s.sampler = k;
        s.width = 32, s.height = 28;
        s.step_mm = 0.3;
        const Camera cam = patient_view_camera(vol.geometry(), PatientView::Anterior, 30.0, 20.0,
                                               Projection::Perspective);
        const RenderResult a = r.render(cam, near, s);
        const RenderResult b = r.render(cam, far, s);
        EXPECT_LT(max_diff(a, b), 1e-4f) << to_string(k);
        EXPECT_TRUE(b.warnings.empty());
    }
    window::TransferFunction wide;
    wide.name = "wide";
    wide.opacity = {{-1e9, 0.0}, {0.0, 0.5}, {1e9, 0.0}};
    wide.color = {{-1e9, 1.0, 1.0, 1.0}};
    EXPECT_TRUE(window::build_lut(wide).coarse);
    RenderSettings s;
    s.width = s.height = 4;
    const RenderResult w = r.render(
        patient_view_camera(vol.geometry(), PatientView::Anterior, 0, 0, Projection::Perspective),
        wide, s);
    ASSERT_EQ(w.warnings.size(), 1u);
    EXPECT_NE(w.warnings[0].find("wide"), std::string::npos);
}

// Issue 19.6: an empty TF is refused by the JSON parser (naming the key) and by the renderer.
TEST(Issue19, EmptyTransferFunctionIsRefused) {
    try {
        (void)window::parse_tf_json(R"({"scalar_opacity": [], "color": []})", "tf.json");
        ADD_FAILURE() << "empty TF accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("scalar_opacity"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("tf.json"), std::string::npos) << e.what();
    }
    try {
        (void)window::parse_tf_json(R"({"scalar_opacity": [[0, 1]], "color": []})", "tf.json");
        ADD_FAILURE() << "empty colour list accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("color"), std::string::npos) << e.what();
    }
    const core::Volume vol =
        make_field({4, 4, 4}, {1, 1, 1}, [](double, double, double) { return 0.0; });
    Renderer r(vol);
    window::TransferFunction empty;
    RenderSettings s;
    s.width = s.height = 4;
    EXPECT_THROW((void)r.render(patient_view_camera(vol.geometry(), PatientView::Anterior, 0, 0,
                                                    Projection::Perspective),
                                empty, s),
                 Error);
}

}  // namespace
}  // namespace planecast::render::test
