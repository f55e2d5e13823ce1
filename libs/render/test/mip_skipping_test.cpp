// SPDX-License-Identifier: Apache-2.0 — libs/render/test/mip_skipping_test.cpp: MIP/MinIP
// skipping (issue 12 point 5, SPEC §6): a macro cell whose max is <= the ray's running max
// (MinIP: min >= running min) is skipped; the image is bit-identical to the unskipped one, for
// every sampler configuration, whatever the transfer function, and fewer samples are taken.
#include <cmath>
#include <cstring>

#include "test_util.hpp"
#include <gtest/gtest.h>

namespace planecast::render::test {
namespace {

TEST(MipSkipping, SameImageAsWithoutSkippingForEverySampler) {
    // Two blobs and a ripple on air: rays meet their max/min early and then cross cells that
    // cannot change it
    const core::Volume vol =
        make_field({40, 36, 34}, {1.0, 1.1, 1.3}, [](double i, double j, double k) {
            const double r1 = std::hypot(i - 12.0, j - 15.0, k - 16.0);
            const double r2 = std::hypot(i - 28.0, j - 22.0, k - 18.0);
            return 1800.0 * std::exp(-r1 * r1 / 30.0) + 900.0 * std::exp(-r2 * r2 / 50.0) - 1000.0 +
                   60.0 * std::sin(0.7 * i + 0.3 * j) * std::cos(0.5 * k);
        });
    Renderer r(vol);
    // Not monotone: MIP skipping must not depend on the TF at all
    window::TransferFunction tf;
    tf.name = "bump";
    tf.opacity = {{-900.0, 0.0}, {-500.0, 0.8}, {0.0, 0.1}, {600.0, 1.0}};
    tf.color = {{-900.0, 0.2, 0.3, 0.9}, {600.0, 1.0, 0.9, 0.8}};
    for (const SamplerConfig& cfg : all_configs()) {
        for (Mode mode : {Mode::Mip, Mode::Minip}) {
            for (Projection proj : {Projection::Perspective, Projection::Orthographic}) {
                for (int threads : {1, 2}) {
                    RenderSettings s = cfg.settings(0.2);
                    s.width = 36, s.height = 32;
                    s.mode = mode;
                    s.threads = threads;
                    const Camera cam = patient_view_camera(vol.geometry(), PatientView::Anterior,
                                                           30.0, 20.0, proj);
                    const RenderResult plain = r.render(cam, tf, s);
                    s.effects.empty_space_skipping = true;
                    const RenderResult skip = r.render(cam, tf, s);
                    EXPECT_TRUE(same_bits(plain, skip))
                        << cfg.name << " " << to_string(mode) << " threads " << threads;
                    // The paper's formula reaches 2·min − max of a cell, below most running
                    // minima here: its MinIP skips (correctly) little or nothing; a stride of 8
                    // on the fewest family reaches 8 long crossings along the ray either side
                    if ((cfg.interp == PlaneInterp::Paper && mode == Mode::Minip) ||
                        cfg.stride == 8)
                        EXPECT_LE(skip.samples, plain.samples) << cfg.name;
                    else
                        EXPECT_LT(skip.samples, plain.samples)
                            << cfg.name << " " << to_string(mode);
                    s.simd = false;
                    const RenderResult scalar = r.render(cam, tf, s);
                    EXPECT_TRUE(same_bits(skip, scalar)) << cfg.name << " " << to_string(mode);
                    EXPECT_EQ(skip.samples, scalar.samples);
                }
            }
        }
    }
}

}  // namespace
}  // namespace planecast::render::test
