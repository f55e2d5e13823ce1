// SPDX-License-Identifier: Apache-2.0 — libs/render/test/knot_kernel_test.cpp: the knot and
// crossing MIP/MinIP kernel (issue 12 point 4), and trilinear MIP/MinIP, on int16 volumes, where
// the AVX2 paths run: ray packets (8 rays a plane, or a step, at a time), runs of knots folded
// whole (with MIP skipping), one ray at a time (with skipping) and the
// scalar path give the same pixels and sample counts, for every plane family, partial packets,
// both threads counts; and every pixel is the max (min) over the knots trace() lists for its
// ray (trace() takes the cursor's one-value-at-a-time path).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "test_util.hpp"
#include <gtest/gtest.h>

#include <planecast/render/camera.hpp>

namespace planecast::render::test {
namespace {

// Opaque everywhere, grey linear in HU over [-2000, 2000]: a pixel's red is (m + 2000) / 4000
window::TransferFunction linear_grey() {
    window::TransferFunction tf;
    tf.name = "linear-grey";
    tf.opacity = {{-2000.0, 1.0}, {2000.0, 1.0}};
    tf.color = {{-2000.0, 0.0, 0.0, 0.0}, {2000.0, 1.0, 1.0, 1.0}};
    return tf;
}

std::vector<SamplerConfig> kernel_configs() {
    using K = SamplerKind;
    using F = PlaneFamily;
    using I = PlaneInterp;
    const auto P = Classification::Post;
    return {{"trilinear", K::Trilinear},  // its MIP goes in packets of 8 rays too
            {"knots", K::Plane, I::Bilinear, F::Most, false, 1, P, true},
            {"knots_paper", K::Plane, I::Paper, F::Most, false, 1, P, true},
            {"knots_fewest_stride2", K::Plane, I::Bilinear, F::Fewest, false, 2, P, true},
            {"knots_x", K::Plane, I::Bilinear, F::X, false, 1, P, true},
            {"knots_x_stride4", K::Plane, I::Bilinear, F::X, false, 4, P, true},
            {"crossings", K::Plane, I::Bilinear, F::Most, true},
            {"crossings_paper_stride2", K::Plane, I::Paper, F::Most, true, 2}};
}

// Views whose rays run mostly along y, z and x; a camera inside the volume too
struct View {
    PatientView view;
    Projection proj;
    double dist;
};
const View kViews[] = {{PatientView::Anterior, Projection::Perspective, 1.0},
                       {PatientView::Superior, Projection::Perspective, 1.0},
                       {PatientView::Left, Projection::Orthographic, 1.0},
                       {PatientView::Inferior, Projection::Perspective, 0.0}};

TEST(KnotKernel, PacketsGiveTheScalarAndTheSkippingPixelsOnInt16) {
    const core::Volume vol = int16_blob({37, 33, 29});
    Renderer r(vol);
    const auto tf = linear_grey();
    for (const View& v : kViews) {
        const Camera cam =
            patient_view_camera(vol.geometry(), v.view, 25, 15, v.proj, 40.0, v.dist);
        for (const SamplerConfig& c : kernel_configs()) {
            for (Mode m : {Mode::Mip, Mode::Minip}) {
                RenderSettings s = c.settings(0.37);
                s.width = 37, s.height = 23;  // a partial packet at the end of every tile row
                s.mode = m;
                s.threads = 1;
                const RenderResult packets = r.render(cam, tf, s);
                const std::string what = c.name + " " + to_string(m) + " " + to_string(v.view);
                EXPECT_GT(packets.samples, 0) << what;
                s.threads = 2;
                const RenderResult two = r.render(cam, tf, s);
                EXPECT_TRUE(same_bits(packets, two)) << what;
                s.threads = 1;
                s.simd = false;
                const RenderResult scalar = r.render(cam, tf, s);
                if (cpu_has_avx2()) {
                    EXPECT_TRUE(ran_simd_and_scalar(packets, scalar)) << what;
                    EXPECT_TRUE(packets.packets) << what << ": not rendered in 8-lane packets";
                }
                EXPECT_TRUE(same_bits(packets, scalar)) << what;
                EXPECT_EQ(packets.samples, scalar.samples) << what;
                s.simd = true;
                s.effects.empty_space_skipping = true;  // one ray at a time, runs of knots
                const RenderResult skip = r.render(cam, tf, s);
                EXPECT_TRUE(same_bits(packets, skip)) << what;
                EXPECT_LE(skip.samples, packets.samples) << what;
            }
        }
    }
}

TEST(KnotKernel, EveryPixelIsTheExtremumOfItsTracedKnots) {
    const core::Volume vol = int16_blob({41, 30, 27});
    Renderer r(vol);
    const auto tf = linear_grey();
    const int w = 29, h = 19;
    for (const View& v : kViews) {
        const Camera cam =
            patient_view_camera(vol.geometry(), v.view, 35, 10, v.proj, 40.0, v.dist);
        const RayGenerator rays(cam, w, h);
        for (const SamplerConfig& c : kernel_configs()) {
            for (Mode m : {Mode::Mip, Mode::Minip}) {
                for (bool simd : {true, false}) {
                    RenderSettings s = c.settings(0.37);
                    s.width = w, s.height = h;
                    s.mode = m;
                    s.simd = simd;
                    const RenderResult img = r.render(cam, tf, s);
                    std::int64_t traced = 0;
                    int bad = 0;
                    for (int y = 0; y < h; ++y) {
                        for (int x = 0; x < w; ++x) {
                            const auto ss = r.trace(rays.ray(x, y), s);
                            traced += static_cast<std::int64_t>(ss.size());
                            if (ss.empty()) continue;
                            double e = m == Mode::Mip ? -1e30 : 1e30;
                            for (const TracedSample& t : ss)
                                e = m == Mode::Mip ? std::max(e, t.value) : std::min(e, t.value);
                            const double want = (e + 2000.0) / 4000.0;
                            const float got = img.rgba[4 * (static_cast<std::size_t>(y) * w + x)];
                            if (std::abs(got - want) > 2e-6) ++bad;
                        }
                    }
                    const std::string what = c.name + " " + to_string(m) + " " + to_string(v.view) +
                                             (simd ? " simd" : " scalar");
                    EXPECT_EQ(bad, 0) << what;
                    EXPECT_EQ(traced, img.samples) << what;
                }
            }
        }
    }
}

}  // namespace
}  // namespace planecast::render::test
