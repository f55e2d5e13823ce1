// SPDX-License-Identifier: Apache-2.0 — libs/render/test/simd_test.cpp: the AVX2 int16 kernels
// against the scalar code (RenderSettings::simd = false): identical pixels and samples for every
// sampler configuration, mode and plane family, and int16 rendering equal to float rendering.
#include <cmath>
#include <cstdio>
#include <cstring>

#include "test_util.hpp"
#include <gtest/gtest.h>

namespace planecast::render::test {
namespace {

core::Volume as_float(const core::Volume& v) {
    core::Volume f = core::Volume::make_float(v.geometry());
    for (std::size_t i = 0; i < v.size(); ++i) f.float32()[i] = v.int16()[i];
    return f;
}

window::TransferFunction tissue() {
    window::TransferFunction tf;
    tf.opacity = {{-300, 0.0}, {100, 0.2}, {400, 0.8}};
    tf.color = {{-300, 0.7, 0.3, 0.2}, {400, 1.0, 0.95, 0.9}};
    tf.shading = {true, 0.2, 0.7, 0.3, 15.0};
    return tf;
}

struct Case {
    const char* name;
    Mode mode;
    bool ess_et;
    bool shading;
    Classification cls;
};
const Case kCases[] = {{"mip", Mode::Mip, false, false, Classification::Post},
                       {"mip_ess", Mode::Mip, true, false, Classification::Post},
                       {"average", Mode::Average, false, false, Classification::Post},
                       {"composite", Mode::Composite, false, false, Classification::Post},
                       {"composite_ess_et", Mode::Composite, true, false, Classification::Post},
                       {"composite_shaded", Mode::Composite, true, true, Classification::Post},
                       {"composite_pre", Mode::Composite, true, false, Classification::Pre}};

// Views whose rays run mostly along y (x in the plane), z (x in the plane) and x (x normal)
const PatientView kViews[] = {PatientView::Anterior, PatientView::Superior, PatientView::Left};

TEST(Simd, Int16KernelsGiveTheScalarPixelsForEveryConfiguration) {
    PLANECAST_SKIP_WITHOUT_AVX2();
    int pairs = 0, packets = 0;
    const core::Volume vol = int16_blob({37, 33, 29});
    Renderer r(vol);
    const auto tf = tissue();
    for (PatientView view : kViews) {
        const Camera cam =
            patient_view_camera(vol.geometry(), view, 25, 15, Projection::Perspective);
        for (const SamplerConfig& c : all_configs()) {
            for (const Case& k : kCases) {
                RenderSettings s = c.settings(0.37);
                s.width = 33, s.height = 29;
                s.mode = k.mode;
                s.classification = k.cls;
                s.effects.shading = k.shading;
                s.effects.empty_space_skipping = k.ess_et;
                if (k.ess_et) s.effects.early_termination = 0.95;
                s.simd = true;
                const RenderResult a = r.render(cam, tf, s);
                s.simd = false;
                const RenderResult b = r.render(cam, tf, s);
                EXPECT_TRUE(ran_simd_and_scalar(a, b)) << c.name << " " << k.name;
                ++pairs, packets += a.packets ? 1 : 0;
                EXPECT_TRUE(same_bits(a, b))
                    << c.name << " " << k.name << " view " << to_string(view);
                // MIP skipping: the packets skip chunks, the scalar code cells (the same
                // image, other sample counts)
                if (!(k.mode == Mode::Mip && k.ess_et)) {
                    EXPECT_EQ(a.samples, b.samples) << c.name << " " << k.name;
                }
                EXPECT_GT(a.samples, 0) << c.name << " " << k.name;
            }
        }
    }
    // Which paths ran: every MIP/MinIP of an int16 volume goes in 8-lane packets
    std::printf("[ path ] %d SIMD/scalar pairs: %d in 8-lane packets, %d by vector steps\n", pairs,
                packets, pairs - packets);
    EXPECT_GT(packets, 0);
    EXPECT_LT(packets, pairs);
}

TEST(Simd, FloatVolumesGiveTheScalarPixelsToo) {
    PLANECAST_SKIP_WITHOUT_AVX2();
    // float volumes share the vectorised plane sample loop (their crossings stay scalar)
    const core::Volume vol = as_float(int16_blob({30, 27, 25}));
    Renderer r(vol);
    const auto tf = tissue();
    for (PatientView view : kViews) {
        const Camera cam =
            patient_view_camera(vol.geometry(), view, 25, 15, Projection::Perspective);
        for (const SamplerConfig& c : all_configs()) {
            for (Mode m : {Mode::Mip, Mode::Composite}) {
                RenderSettings s = c.settings(0.31);
                s.width = 29, s.height = 26;
                s.mode = m;
                s.effects.empty_space_skipping = m == Mode::Composite;
                s.simd = true;
                const RenderResult a = r.render(cam, tf, s);
                s.simd = false;
                const RenderResult b = r.render(cam, tf, s);
                EXPECT_TRUE(ran_simd_and_scalar(a, b)) << c.name << " " << to_string(m);
                EXPECT_FALSE(a.packets) << "float volumes have no packet kernels";
                EXPECT_TRUE(same_bits(a, b))
                    << c.name << " " << to_string(m) << " view " << to_string(view);
            }
        }
    }
}

TEST(Simd, Int16RenderingEqualsFloatRenderingOfTheSameValues) {
    const core::Volume vi = int16_blob({26, 24, 21});
    const core::Volume vf = as_float(vi);
    Renderer ri(vi), rf(vf);
    const auto tf = tissue();
    const Camera cam =
        patient_view_camera(vi.geometry(), PatientView::Anterior, 30, 20, Projection::Perspective);
    for (const SamplerConfig& c : all_configs()) {
        for (Mode m : {Mode::Mip, Mode::Composite}) {
            RenderSettings s = c.settings(0.3);
            s.width = 31, s.height = 27;
            s.mode = m;
            const RenderResult a = ri.render(cam, tf, s);
            const RenderResult b = rf.render(cam, tf, s);
            ASSERT_EQ(a.rgba.size(), b.rgba.size());
            float d = 0;
            for (std::size_t i = 0; i < a.rgba.size(); ++i)
                d = std::max(d, std::abs(a.rgba[i] - b.rgba[i]));
            EXPECT_LE(d, 1e-5f) << c.name << " " << to_string(m);
        }
    }
}

TEST(Simd, TracedSamplesMatchTheScalarPathOnLongOddRays) {
    PLANECAST_SKIP_WITHOUT_AVX2();
    const core::Volume vol = int16_blob({40, 35, 30});
    const Renderer r(vol);
    const core::Vec3 c = vol.geometry().index_to_patient().apply(core::Vec3{19.5, 17.0, 14.5});
    for (const SamplerConfig& cfg : all_configs()) {
        for (const core::Vec3 dir : {core::Vec3{0.31, 0.9, -0.2}, core::Vec3{-0.95, 0.2, 0.3},
                                     core::Vec3{0.1, -0.3, 0.95}, core::Vec3{0.0, 1.0, 0.0}}) {
            const core::Ray ray{c - 60.0 * core::normalized(dir), core::normalized(dir)};
            RenderSettings s = cfg.settings(0.23);
            s.simd = true;
            const auto a = r.trace(ray, s);
            s.simd = false;
            const auto b = r.trace(ray, s);
            ASSERT_EQ(a.size(), b.size()) << cfg.name;
            ASSERT_GT(a.size(), 16u) << cfg.name;
            for (std::size_t i = 0; i < a.size(); ++i) {
                ASSERT_EQ(a[i].value, b[i].value) << cfg.name << " sample " << i;
                ASSERT_EQ(a[i].t, b[i].t) << cfg.name << " sample " << i;
            }
            expect_inside(vol.geometry(), a);
        }
    }
}

}  // namespace
}  // namespace planecast::render::test
