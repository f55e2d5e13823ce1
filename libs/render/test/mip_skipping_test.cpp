// SPDX-License-Identifier: Apache-2.0 — libs/render/test/mip_skipping_test.cpp: MIP/MinIP
// skipping (issue 12 point 5, SPEC §6): a macro cell whose max is <= the ray's running max
// (MinIP: min >= running min) is skipped; the image is bit-identical to the unskipped one, for
// every sampler configuration, whatever the transfer function, and fewer samples are taken.
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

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
                    if (cpu_has_avx2()) {
                        EXPECT_TRUE(ran_simd_and_scalar(skip, scalar)) << cfg.name;
                    }
                    EXPECT_TRUE(same_bits(skip, scalar)) << cfg.name << " " << to_string(mode);
                    EXPECT_EQ(skip.samples, scalar.samples);
                }
            }
        }
    }
}

// ---- packets (int16, AVX2): the chunks of a packet are skipped as a whole -------------------

/// Every sampler configuration that has MIP/MinIP packets or not: all_configs() and the knots.
std::vector<SamplerConfig> skip_configs() {
    using K = SamplerKind;
    using F = PlaneFamily;
    using I = PlaneInterp;
    std::vector<SamplerConfig> c = all_configs();
    const std::vector<SamplerConfig> knots = {
        {"knots_most", K::Plane, I::Bilinear, F::Most, false, 1, Classification::Post, true},
        {"knots_fewest", K::Plane, I::Bilinear, F::Fewest, false, 1, Classification::Post, true},
        {"knots_x", K::Plane, I::Bilinear, F::X, false, 1, Classification::Post, true},
        {"knots_paper", K::Plane, I::Paper, F::Most, false, 1, Classification::Post, true},
        {"knots_stride2", K::Plane, I::Bilinear, F::Most, false, 2, Classification::Post, true},
        {"knots_stride3", K::Plane, I::Bilinear, F::Most, false, 3, Classification::Post, true},
        {"knots_stride8", K::Plane, I::Bilinear, F::Most, false, 8, Classification::Post, true},
        {"knots_stride16_fewest", K::Plane, I::Bilinear, F::Fewest, false, 16, Classification::Post,
         true},
        {"knots_paper_stride4", K::Plane, I::Paper, F::Most, false, 4, Classification::Post, true}};
    c.insert(c.end(), knots.begin(), knots.end());
    return c;
}

/// A bright rippled spot and a dark one in air, in int16: rays meet their max (min) somewhere along
/// the way and cross many cells that cannot change it. Extents not multiples of 8 (partial cells).
core::Volume int16_spots(std::array<std::int64_t, 3> ext) {
    const double e0 = ext[0], e1 = ext[1], e2 = ext[2];
    return make_field(
        ext, {0.8, 0.9, 1.3},
        [=](double i, double j, double k) {
            const double r1 = std::hypot(i - 0.3 * e0, j - 0.4 * e1, k - 0.5 * e2);
            const double r2 = std::hypot(i - 0.7 * e0, j - 0.6 * e1, k - 0.4 * e2);
            return -1000.0 + 2800.0 * std::exp(-r1 * r1 / 60.0) -
                   500.0 * std::exp(-r2 * r2 / 40.0) +
                   300.0 * std::sin(0.7 * i + 0.3 * j) * std::cos(0.5 * k) *
                       std::exp(-r1 * r1 / 200.0);
        },
        true);
}

const PatientView kSkipViews[] = {PatientView::Anterior, PatientView::Superior, PatientView::Left};

TEST(MipSkipping, Int16PacketsGiveTheBruteForceImageWithFewerSamples) {
    const core::Volume vol = int16_spots({97, 83, 70});
    Renderer r(vol);
    const window::TransferFunction tf = ramp_tf(-1000.0, 2000.0);
    std::int64_t plain_knots = 0, skip_knots = 0, plain_tri = 0, skip_tri = 0;
    for (const SamplerConfig& cfg : skip_configs()) {
        for (Mode mode : {Mode::Mip, Mode::Minip}) {
            for (PatientView view : kSkipViews) {
                for (Projection proj : {Projection::Perspective, Projection::Orthographic}) {
                    RenderSettings s = cfg.settings(0.3);
                    s.width = 37, s.height = 29;  // partial packets and tiles
                    s.mode = mode;
                    s.threads = 1;
                    const Camera cam = patient_view_camera(vol.geometry(), view, 25.0, 15.0, proj);
                    const std::string what =
                        cfg.name + " " + to_string(mode) + " " + to_string(view) +
                        (proj == Projection::Perspective ? " perspective" : " orthographic");
                    const RenderResult plain = r.render(cam, tf, s);
                    s.effects.empty_space_skipping = true;
                    const RenderResult skip = r.render(cam, tf, s);
                    EXPECT_TRUE(same_bits(plain, skip)) << what;
                    EXPECT_LE(skip.samples, plain.samples) << what;
                    s.threads = 2;
                    EXPECT_TRUE(same_bits(skip, r.render(cam, tf, s))) << what << " 2 threads";
                    s.threads = 1;
                    s.simd = false;  // one ray at a time, cell by cell
                    EXPECT_TRUE(same_bits(skip, r.render(cam, tf, s))) << what << " scalar";
                    if (cfg.name == "knots_most")
                        plain_knots += plain.samples, skip_knots += skip.samples;
                    if (cfg.name == "trilinear")
                        plain_tri += plain.samples, skip_tri += skip.samples;
                }
            }
        }
    }
    // Skipping that skips: well under the brute-force samples on this volume
    EXPECT_LT(skip_knots, 0.8 * static_cast<double>(plain_knots));
    EXPECT_LT(skip_tri, 0.8 * static_cast<double>(plain_tri));
}

TEST(MipSkipping, Int16PacketsOnHardVolumes) {
    // One slice, the smallest volume, an x extent of 2 (the x-normal cap), a constant volume
    // (every bound equals the running value: ties), and full-range int16 alternating voxels
    struct Hard {
        const char* name;
        std::array<std::int64_t, 3> ext;
        int kind;
    };
    const Hard hard[] = {{"one_slice", {21, 19, 1}, 0},
                         {"two_cubed", {2, 2, 2}, 0},
                         {"x_two", {2, 27, 22}, 0},
                         {"constant", {18, 17, 16}, 1},
                         {"full_range", {17, 18, 19}, 2}};
    const window::TransferFunction tf = ramp_tf(-1000.0, 2000.0);
    for (const Hard& h : hard) {
        core::Volume vol = h.kind == 0 ? int16_spots(h.ext) : int16_spots({2, 2, 2});
        if (h.kind != 0) {
            core::Geometry g;
            g.extent = h.ext;
            g.spacing = {1.0, 0.7, 1.2};
            vol = core::Volume::make_int16(g);
            for (std::int64_t k = 0; k < h.ext[2]; ++k)
                for (std::int64_t j = 0; j < h.ext[1]; ++j)
                    for (std::int64_t i = 0; i < h.ext[0]; ++i)
                        vol.set(i, j, k,
                                h.kind == 1 ? 100.0 : ((i + j + k) % 2 ? 32767.0 : -32768.0));
        }
        Renderer r(vol);
        for (const SamplerConfig& cfg : skip_configs()) {
            for (Mode mode : {Mode::Mip, Mode::Minip}) {
                for (PatientView view : kSkipViews) {
                    RenderSettings s = cfg.settings(0.25);
                    s.width = 19, s.height = 17;
                    s.mode = mode;
                    const Camera cam = patient_view_camera(vol.geometry(), view, 25.0, 15.0,
                                                           Projection::Perspective);
                    const RenderResult plain = r.render(cam, tf, s);
                    s.effects.empty_space_skipping = true;
                    const RenderResult skip = r.render(cam, tf, s);
                    EXPECT_TRUE(same_bits(plain, skip))
                        << h.name << " " << cfg.name << " " << to_string(mode) << " "
                        << to_string(view);
                    EXPECT_LE(skip.samples, plain.samples) << h.name << " " << cfg.name;
                }
            }
        }
    }
}

}  // namespace
}  // namespace planecast::render::test
