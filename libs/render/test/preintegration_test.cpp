// SPDX-License-Identifier: Apache-2.0 — libs/render/test/preintegration_test.cpp: pre-integrated
// classification (SPEC §6). A table segment against a fine quadrature of the same linear
// segment for every built-in TF and many lengths; the trilinear and plane images converging to
// their post-classified step → 0 limits; knot-to-knot composite against the plane sampler's
// post-classified limit; SIMD = scalar, 1 = 2 threads, skipping = no skipping.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>

#include "../src/preintegrate.hpp"
#include "test_util.hpp"
#include <gtest/gtest.h>

#include <planecast/core/error.hpp>
#include <planecast/phantom/phantom.hpp>
#include <planecast/window/transfer.hpp>

namespace planecast::render::test {
namespace {

using detail::PreintTable;

/// The table exactly as render() builds it: from the render LUT (opacity and colour clamped).
PreintTable table_of(const window::TransferFunction& tf) {
    const window::TransferLut lut = window::build_lut(tf);
    std::vector<float> rgba(4 * lut.rgba.size());
    for (std::size_t i = 0; i < lut.rgba.size(); ++i)
        for (int c = 0; c < 4; ++c) rgba[4 * i + c] = std::clamp(lut.rgba[i][c], 0.0f, 1.0f);
    return detail::build_preint_table(rgba, static_cast<int>(lut.rgba.size()),
                                      static_cast<float>(lut.hu_min),
                                      static_cast<float>(lut.inv_step), 1.0 / tf.unit_distance_mm);
}

/// Front-to-back composites of the linear segment sf → sb for each of the L lengths (mm), each in
/// `steps` midpoint steps, straight from the TF's nodes: premultiplied {r, g, b} and opacity.
/// Extinction as the table defines it: τ = −ln(1 − α) per unit distance, opacity 1 =
/// PreintTable::kTauMax. The steps' values do not depend on the length, so the TF is evaluated
/// once per step for all lengths (each length's arithmetic is that of a composite on its own).
template <std::size_t L>
std::array<std::array<double, 4>, L> quadrature(const window::TransferFunction& tf, double sf,
                                                double sb, const double (&lengths)[L],
                                                int steps = 100000) {
    std::array<std::array<double, 4>, L> q{};  // {r, g, b, opacity} per length
    double dt[L];
    for (std::size_t j = 0; j < L; ++j) dt[j] = lengths[j] / steps;
    for (int i = 0; i < steps; ++i) {
        const double s = sf + (sb - sf) * (i + 0.5) / steps;
        const double a = std::clamp(tf.opacity_at(s), 0.0, 1.0);
        const double tau =
            (a >= 1.0 ? PreintTable::kTauMax : std::min(-std::log1p(-a), PreintTable::kTauMax)) /
            tf.unit_distance_mm;
        const auto c = tf.color_at(s);
        const double cc[3] = {std::clamp(c[0], 0.0, 1.0), std::clamp(c[1], 0.0, 1.0),
                              std::clamp(c[2], 0.0, 1.0)};
        for (std::size_t j = 0; j < L; ++j) {
            const double as = -std::expm1(-tau * dt[j]);
            const double w = (1.0 - q[j][3]) * as;
            for (int k = 0; k < 3; ++k) q[j][k] += w * cc[k];
            q[j][3] += w;
        }
    }
    return q;
}

/// Table segment, premultiplied like the quadrature.
std::array<double, 4> table_segment(const PreintTable& t, double sf, double sb, double d,
                                    int levels) {
    double a[4], b[4];
    t.integral(sf, a);
    t.integral(sb, b);
    float e[4];
    t.segment(sf, a, sb, b, d, e, levels);
    return {e[0] * e[3], e[1] * e[3], e[2] * e[3], e[3]};
}

// Acceptance 1 (issue 12): a pre-integrated segment equals a fine numerical quadrature of the
// same linear segment, for every built-in TF, across lengths and value pairs. Errors are binned
// by the segment's opacity: the 1-D form (one piece) ignores attenuation within the segment, so
// its colour error grows with the segment's opacity; the renderer splits segments of optical
// depth > 0.1 into halves, front first, down to thin pieces, which bounds it.
TEST(Preintegration, SegmentEqualsFineQuadratureForEveryBuiltInTf) {
    const double lengths[] = {0.05, 0.15, 0.3, 0.6, 1.0, 2.0, 5.0};
    const double bins[] = {0.05, 0.2, 0.5, 1.01};  // upper bounds of the opacity bins
    double worst_alpha = 0;
    double worst_col[2][4] = {{0, 0, 0, 0}, {0, 0, 0, 0}};  // [1-D, split][bin]
    std::size_t largest = 0;
    for (const std::string& name : window::tf_preset_names()) {
        const window::TransferFunction tf = *window::tf_preset(name);
        const PreintTable t = table_of(tf);
        largest = std::max(largest, t.bytes());
        // Value pairs across where the TF varies, plus beyond it and equal ends
        double lo = 1e30, hi = -1e30;
        for (const auto& n : tf.opacity) lo = std::min(lo, n.hu), hi = std::max(hi, n.hu);
        for (const auto& n : tf.color) lo = std::min(lo, n.hu), hi = std::max(hi, n.hu);
        double vlo = 1e30, vhi = -1e30;  // the interior nodes: where it varies
        for (const auto& n : tf.opacity)
            if (n.hu > lo && n.hu < hi) vlo = std::min(vlo, n.hu), vhi = std::max(vhi, n.hu);
        if (!(vlo < vhi)) vlo = lo, vhi = hi;
        std::mt19937 rng(12);
        std::uniform_real_distribution<double> u(vlo - 100.0, vhi + 100.0);
        std::vector<std::pair<double, double>> pairs;
        for (int i = 0; i < 40; ++i) pairs.push_back({u(rng), u(rng)});
        for (int i = 0; i < 4; ++i) {
            const double v = u(rng);
            pairs.push_back({v, v});
            pairs.push_back({v, v + 1e-4});
        }
        pairs.push_back({lo - 500.0, hi + 500.0});
        double tf_alpha = 0, tf_col[2] = {0, 0};
        for (const auto& [sf0, sb0] : pairs) {
            // The renderer's values are floats: so are the segment's ends here
            const double sf = static_cast<float>(sf0), sb = static_cast<float>(sb0);
            const auto qs = quadrature(tf, sf, sb, lengths);
            for (std::size_t j = 0; j < std::size(lengths); ++j) {
                const double d = lengths[j];
                const auto& q = qs[j];
                int bin = 0;
                while (q[3] > bins[bin]) ++bin;
                for (int split = 0; split < 2; ++split) {
                    const auto p = table_segment(t, sf, sb, d, split ? PreintTable::kMaxLevels : 0);
                    const double ea = std::abs(p[3] - q[3]);
                    double ec = 0;
                    for (int k = 0; k < 3; ++k) ec = std::max(ec, std::abs(p[k] - q[k]));
                    if (split) tf_alpha = std::max(tf_alpha, ea);
                    worst_col[split][bin] = std::max(worst_col[split][bin], ec);
                    tf_col[split] = std::max(tf_col[split], ec);
                    // Opacity: exact for any length (the 1-D form integrates τ itself)
                    EXPECT_NEAR(p[3], q[3], 2e-3)
                        << name << " " << sf << " -> " << sb << " d " << d;
                    // Colour (premultiplied): the split segments, as the renderer composites them
                    if (split) {
                        const double tol = q[3] <= 0.2 ? 2e-3 : 0.02;
                        EXPECT_LE(ec, tol)
                            << name << " " << sf << " -> " << sb << " d " << d << " alpha " << q[3];
                    }
                }
            }
        }
        worst_alpha = std::max(worst_alpha, tf_alpha);
        std::printf(
            "[%s] table %zu entries (%zu bytes): max |d alpha| %.2e, max |d rgb| 1-D %.2e, "
            "split %.2e\n",
            name.c_str(), t.v.size(), t.bytes(), tf_alpha, tf_col[0], tf_col[1]);
    }
    std::printf(
        "max |d alpha| %.2e; max |d rgb| by segment opacity (<=0.05, <=0.2, <=0.5, <=1): "
        "1-D %.2e %.2e %.2e %.2e; split %.2e %.2e %.2e %.2e; largest table %zu bytes\n",
        worst_alpha, worst_col[0][0], worst_col[0][1], worst_col[0][2], worst_col[0][3],
        worst_col[1][0], worst_col[1][1], worst_col[1][2], worst_col[1][3], largest);
    // The 1-D form alone is within 2e-3 only for thin segments: it pays there
    EXPECT_LE(worst_col[0][0], 2e-3);
}

// Perspective rays: every segment has its own length. The 1-D form takes the length exactly
// (α = 1 − exp(−d·mean τ)), so no length class is needed: a constant segment gives exactly the
// post-classified opacity correction 1 − (1 − α)^(d / unit) at every length.
TEST(Preintegration, ConstantSegmentGivesThePostClassifiedOpacityAtEveryLength) {
    window::TransferFunction tf = ramp_tf(0, 100, 0.7);
    tf.unit_distance_mm = 2.5;
    const PreintTable t = table_of(tf);
    double worst = 0;
    for (double v : {-50.0, 10.0, 37.5, 99.0, 250.0})
        for (double d = 0.01; d < 20.0; d *= 1.37) {
            const auto p = table_segment(t, v, v, d, PreintTable::kMaxLevels);
            const double a = std::clamp(tf.opacity_at(v), 0.0, 1.0);
            const double want = 1.0 - std::pow(1.0 - a, d / tf.unit_distance_mm);
            worst = std::max(worst, std::abs(p[3] - want));
            EXPECT_NEAR(p[3], want, 5e-5) << v << " " << d;  // τ linear within 1 HU
        }
    std::printf("constant segments, lengths 0.01 .. 20 mm: max |alpha - post| %.2e\n", worst);
}

// The transparent-segment shortcut (issue 12: no division or exponential where the TF is
// transparent) skips exactly the segments segment() composites with opacity 0, never a visible
// one, for every built-in TF.
TEST(Preintegration, TransparentShortcutSkipsExactlyTheInvisibleSegments) {
    std::size_t skipped = 0, total = 0, cleared = 0;
    for (const std::string& name : window::tf_preset_names()) {
        const window::TransferFunction tf = *window::tf_preset(name);
        const PreintTable t = table_of(tf);
        std::mt19937 rng(7);
        std::uniform_real_distribution<double> u(-1500.0, 3500.0);
        for (int i = 0; i < 4000; ++i) {
            const double sf = static_cast<float>(u(rng));
            const double sb =
                static_cast<float>(i % 4 == 0 ? sf + (u(rng) - 1000.0) * 1e-3 : u(rng));
            double a[4], b[4];
            t.integral(sf, a);
            t.integral(sb, b);
            for (double d : {0.05, 0.3, 2.0}) {
                float e[4];
                t.segment(sf, a, sb, b, d, e);
                ++total;
                if (t.transparent(sf, a, sb, b)) {
                    ++skipped;
                    EXPECT_EQ(e[3], 0.0f) << name << " " << sf << " -> " << sb << " d " << d;
                }
                // The float clear-range test, before any table read: a subset of those
                if (t.clear(static_cast<float>(sf), static_cast<float>(sb))) {
                    ++cleared;
                    EXPECT_EQ(e[3], 0.0f) << name << " clear " << sf << " -> " << sb;
                    EXPECT_EQ(a[0], b[0]) << name << " clear " << sf << " -> " << sb;
                }
            }
        }
    }
    std::printf(
        "transparent shortcut: %zu of %zu segments skipped, %zu of them by the clear range\n",
        skipped, total, cleared);
    EXPECT_GT(skipped, total / 20);  // the shortcut is taken (air and fat in every TF)
    EXPECT_LT(skipped, total);
    EXPECT_GT(cleared, total / 40);  // air is clear on every built-in TF
}

/// The quadrature above, stopped where its opacity reaches `stop`: the front part's
/// premultiplied colour and opacity.
std::array<double, 4> quadrature_front(const window::TransferFunction& tf, double sf, double sb,
                                       double d, double stop, int steps = 100000) {
    double acc = 0, col[3] = {0, 0, 0};
    const double dt = d / steps;
    for (int i = 0; i < steps && acc < stop; ++i) {
        const double s = sf + (sb - sf) * (i + 0.5) / steps;
        const double a = std::clamp(tf.opacity_at(s), 0.0, 1.0);
        const double tau =
            (a >= 1.0 ? PreintTable::kTauMax : std::min(-std::log1p(-a), PreintTable::kTauMax)) /
            tf.unit_distance_mm;
        const double as = -std::expm1(-tau * dt);
        const auto c = tf.color_at(s);
        const double w = (1.0 - acc) * std::min(as, (stop - acc) / (1.0 - acc));
        for (int k = 0; k < 3; ++k) col[k] += w * std::clamp(c[k], 0.0, 1.0);
        acc += w;
    }
    return {col[0], col[1], col[2], acc};
}

// Early termination inside a thick segment: segment(..., stop) cuts only up to opacity `stop`
// and gives that front part (opacity at least stop, its colour as the quadrature of the front
// part up to that opacity): the compositor then takes exactly the part up to
// the ray's threshold, so a knot-to-knot segment does not overshoot the threshold.
TEST(Preintegration, SegmentStopGivesTheFrontPartUpToThatOpacity) {
    double worst = 0;
    for (const std::string& name : {std::string("CT-Bone"), std::string("CT-Cardiac"),
                                    std::string("CT-Coronary-Arteries-3")}) {
        const window::TransferFunction tf = *window::tf_preset(name);
        const PreintTable t = table_of(tf);
        std::mt19937 rng(3);
        std::uniform_real_distribution<double> u(-200.0, 2000.0);
        for (int i = 0; i < 60; ++i) {
            const double sf = static_cast<float>(u(rng)), sb = static_cast<float>(u(rng));
            for (double d : {0.5, 2.0, 5.0})
                for (double stop : {0.5, 0.9, 0.99}) {
                    double a[4], b[4];
                    t.integral(sf, a);
                    t.integral(sb, b);
                    float e[4];
                    t.segment(sf, a, sb, b, d, e, PreintTable::kMaxLevels, stop);
                    const double len[1] = {d};
                    const auto q = quadrature(tf, sf, sb, len)[0];
                    if (q[3] < stop + 0.05) continue;  // the cut is inside the segment
                    // Opacity: at least stop, at most the whole segment's
                    EXPECT_GE(e[3], stop - 1e-3) << name << " " << sf << " -> " << sb;
                    EXPECT_LE(e[3], q[3] + 2e-3) << name << " " << sf << " -> " << sb;
                    const auto f = quadrature_front(tf, sf, sb, d, e[3]);
                    for (int k = 0; k < 3; ++k) {
                        const double ec = std::abs(e[k] * e[3] - f[k]);
                        worst = std::max(worst, ec);
                        EXPECT_LE(ec, 2e-3)
                            << name << " " << sf << " -> " << sb << " d " << d << " stop " << stop;
                    }
                }
        }
    }
    std::printf("front part up to stop: max |d rgb| %.2e\n", worst);
}

core::Volume small_phantom(phantom::Anatomy a, std::array<std::int64_t, 3> ext, core::Vec3 sp) {
    core::Geometry g;
    g.extent = ext;
    g.spacing = sp;
    g.origin = {-0.5 * (ext[0] - 1) * sp.x, -0.5 * (ext[1] - 1) * sp.y, -0.5 * (ext[2] - 1) * sp.z};
    return phantom::sample(a, g);
}

double max_diff(const RenderResult& a, const RenderResult& b) {
    double m = 0;
    for (std::size_t i = 0; i < a.rgba.size(); ++i)
        m = std::max(m, std::abs(static_cast<double>(a.rgba[i]) - b.rgba[i]));
    return m;
}

window::TransferFunction soft_tf() {
    window::TransferFunction tf;
    tf.opacity = {{-150, 0.0}, {20, 0.02}, {60, 0.04}, {150, 0.1}, {300, 0.35}, {1000, 0.8}};
    tf.color = {{-150, 0.55, 0.25, 0.15},
                {20, 0.85, 0.55, 0.45},
                {300, 0.9, 0.25, 0.2},
                {1000, 1, 1, 0.95}};
    return tf;
}

struct Phantom {
    const char* name;
    phantom::Anatomy anatomy;
    std::array<std::int64_t, 3> ext;
    core::Vec3 spacing;
};
const Phantom kPhantoms[] = {{"head", phantom::Anatomy::Head, {40, 44, 40}, {5.0, 5.0, 5.5}},
                             {"heart", phantom::Anatomy::Heart, {40, 40, 16}, {4.0, 4.0, 8.0}}};

// The pre-integrated images converge, as the step shrinks, to the post-classified step → 0
// image of the same sampler (both integrate the same reconstruction; pre-integration takes it
// as linear between samples, which is exact for the plane sampler between knots).
TEST(Preintegration, ConvergesToThePostClassifiedStepToZeroImage) {
    for (const Phantom& ph : kPhantoms) {
        const core::Volume vol = small_phantom(ph.anatomy, ph.ext, ph.spacing);
        Renderer r(vol);
        const Camera cam = patient_view_camera(vol.geometry(), PatientView::Anterior, 30, 20,
                                               Projection::Orthographic);
        const auto tf = soft_tf();
        for (const SamplerConfig& cfg :
             {SamplerConfig{"trilinear", SamplerKind::Trilinear},
              SamplerConfig{"plane_most", SamplerKind::Plane},
              SamplerConfig{"plane_paper", SamplerKind::Plane, PlaneInterp::Paper}}) {
            RenderSettings ls = cfg.settings(0.0625 / 4);
            ls.width = ls.height = 16;
            const RenderResult limit = r.render(cam, tf, ls);
            std::printf("[%s %s] step: rmse preintegrated | post vs post limit\n", ph.name,
                        cfg.name.c_str());
            double prev = 1e30, first_pre = 0, first_post = 0;
            for (double st : {2.0, 1.0, 0.5, 0.25, 0.125, 0.0625}) {
                RenderSettings s = cfg.settings(st);
                s.width = s.height = 16;
                const double e_post = rmse(r.render(cam, tf, s), limit);
                s.classification = Classification::Preintegrated;
                const RenderResult img = r.render(cam, tf, s);
                ASSERT_TRUE(all_finite(img));
                const double e = rmse(img, limit);
                std::printf("  %.4f: %.3e | %.3e\n", st, e, e_post);
                if (st == 2.0) first_pre = e, first_post = e_post;
                EXPECT_TRUE(e < prev * 1.05 || e < 1e-4) << cfg.name << " step " << st << ": " << e;
                prev = e;
            }
            EXPECT_LT(prev, 2e-3) << ph.name << " " << cfg.name;
            // At the coarse step, pre-integration is the better of the two
            EXPECT_LT(first_pre, first_post) << ph.name << " " << cfg.name;
        }
    }
}

// `step: knots` + preintegrated: each knot-to-knot segment composited whole, which is the plane
// sampler's own step → 0 limit; equal to the post-classified plane image at a tiny step.
TEST(Preintegration, KnotCompositeEqualsThePlaneSamplersPostClassifiedLimit) {
    for (const Phantom& ph : kPhantoms) {
        const core::Volume vol = small_phantom(ph.anatomy, ph.ext, ph.spacing);
        Renderer r(vol);
        const auto tf = soft_tf();
        for (Projection proj : {Projection::Orthographic, Projection::Perspective}) {
            const Camera cam =
                patient_view_camera(vol.geometry(), PatientView::Anterior, 30, 20, proj);
            for (const SamplerConfig& cfg :
                 {SamplerConfig{"plane_most", SamplerKind::Plane},
                  SamplerConfig{"plane_fewest", SamplerKind::Plane, PlaneInterp::Bilinear,
                                PlaneFamily::Fewest},
                  SamplerConfig{"plane_paper", SamplerKind::Plane, PlaneInterp::Paper},
                  SamplerConfig{"plane_stride2", SamplerKind::Plane, PlaneInterp::Bilinear,
                                PlaneFamily::Most, false, 2}}) {
                RenderSettings ls = cfg.settings(0.0625 / 4);
                ls.width = ls.height = 16;
                const RenderResult limit = r.render(cam, tf, ls);
                RenderSettings ks = ls;
                ks.step_mode = StepMode::Knots;
                ks.classification = Classification::Preintegrated;
                const RenderResult k = r.render(cam, tf, ks);
                ASSERT_TRUE(all_finite(k));
                const double e = rmse(k, limit), m = max_diff(k, limit);
                // Post at 0.3 mm for scale
                RenderSettings ps = cfg.settings(0.3);
                ps.width = ps.height = 16;
                const double e03 = rmse(r.render(cam, tf, ps), limit);
                std::printf(
                    "[%s %s %s] knots+preintegrated vs post limit: rmse %.3e max %.3e "
                    "(post at 0.3 mm: rmse %.3e); %lld knots vs %lld samples\n",
                    ph.name, cfg.name.c_str(),
                    proj == Projection::Perspective ? "perspective" : "orthographic", e, m, e03,
                    static_cast<long long>(k.samples), static_cast<long long>(limit.samples));
                EXPECT_LT(e, 2e-3) << ph.name << " " << cfg.name;
                EXPECT_LT(m, 1e-2) << ph.name << " " << cfg.name;
                EXPECT_LT(k.samples * 10, limit.samples);
            }
        }
    }
}

// Early termination with pre-integrated segments stops where the ray's opacity reaches the
// threshold (not one segment later): no pixel's opacity exceeds it, and knot-to-knot segments
// (~5 mm here) give the post-classified fine-step early-termination image about as closely as
// they give the image without early termination.
TEST(Preintegration, EarlyTerminationStopsAtTheThreshold) {
    const core::Volume vol = small_phantom(phantom::Anatomy::Head, {40, 44, 40}, {5.0, 5.0, 5.5});
    Renderer r(vol);
    window::TransferFunction tf = soft_tf();
    for (auto& n : tf.opacity) n.opacity = 1.0 - std::pow(1.0 - n.opacity, 3.0);  // denser, < 1
    const Camera cam =
        patient_view_camera(vol.geometry(), PatientView::Anterior, 30, 20, Projection::Perspective);
    for (bool knots : {false, true}) {
        double e_rel[2] = {0, 0}, alpha_max = 0;
        for (int et = 0; et < 2; ++et) {
            SamplerConfig cfg{"plane_most", SamplerKind::Plane};
            RenderSettings ls = cfg.settings(0.0625 / 4);
            ls.width = ls.height = 16;
            ls.background = {0, 0, 0, 0};
            if (et) ls.effects.early_termination = 0.9;
            const RenderResult limit = r.render(cam, tf, ls);
            RenderSettings ks = cfg.settings(knots ? 0.3 : 2.0);
            ks.width = ks.height = 16;
            ks.background = ls.background;
            ks.effects = ls.effects;
            ks.step_mode = knots ? StepMode::Knots : StepMode::Millimetres;
            ks.classification = Classification::Preintegrated;
            const RenderResult k = r.render(cam, tf, ks);
            ASSERT_TRUE(all_finite(k));
            e_rel[et] = rmse(k, limit);
            if (et)
                for (std::size_t i = 3; i < k.rgba.size(); i += 4)
                    alpha_max = std::max(alpha_max, static_cast<double>(k.rgba[i]));
        }
        std::printf(
            "[%s] against the post fine-step image: rmse without ET %.3e, with ET 0.9 "
            "%.3e; max opacity with ET %.6f\n",
            knots ? "knots" : "step 2 mm", e_rel[0], e_rel[1], alpha_max);
        EXPECT_LE(alpha_max, 0.9 + 1e-5);
        EXPECT_GT(alpha_max, 0.9 - 1e-5);  // some rays do terminate
        EXPECT_LT(e_rel[1], 1.5 * e_rel[0] + 1e-3) << (knots ? "knots" : "step 2");
    }
}

window::TransferFunction tissue() {
    window::TransferFunction tf;
    tf.opacity = {{-300, 0.0}, {100, 0.2}, {400, 0.8}};
    tf.color = {{-300, 0.7, 0.3, 0.2}, {400, 1.0, 0.95, 0.9}};
    tf.gradient_opacity = {{0, 0.3}, {300, 1.0}};
    tf.shading = {true, 0.2, 0.7, 0.3, 15.0};
    return tf;
}

// SIMD = scalar bit for bit, 1 = 2 threads bit for bit, skipping = no skipping (float rounding),
// for every pre-integrated configuration and effect set, on int16 and float volumes.
TEST(Preintegration, SimdScalarThreadsAndSkippingAgree) {
    const core::Volume vi = int16_blob({37, 33, 29});
    core::Volume vfm = core::Volume::make_float(vi.geometry());
    for (std::size_t i = 0; i < vi.size(); ++i) vfm.float32()[i] = vi.int16()[i];
    const core::Volume& vf = vfm;
    const auto tf = tissue();
    for (const core::Volume* vol : {&vi, &vf}) {
        Renderer r(*vol);
        std::vector<SamplerConfig> configs = preintegrated_configs();
        configs.push_back({"knots_stride4_preint", SamplerKind::Plane, PlaneInterp::Bilinear,
                           PlaneFamily::Most, false, 4, Classification::Preintegrated, true});
        for (const SamplerConfig& cfg : configs) {
            for (PatientView view :
                 {PatientView::Anterior, PatientView::Superior, PatientView::Left}) {
                const Camera cam =
                    patient_view_camera(vol->geometry(), view, 25, 15, Projection::Perspective);
                for (int fx = 0; fx < 4; ++fx) {
                    RenderSettings s = cfg.settings(0.37);
                    s.width = 33, s.height = 29;
                    s.effects.shading = fx == 2;
                    s.effects.gradient_opacity = fx == 3;
                    if (fx >= 1) s.effects.early_termination = 0.95;
                    s.threads = 1;
                    const RenderResult a = r.render(cam, tf, s);
                    ASSERT_TRUE(all_finite(a)) << cfg.name;
                    EXPECT_GT(a.samples, 0) << cfg.name;
                    EXPECT_GT(a.preint_table_bytes, 0u);
                    s.threads = 2;
                    const RenderResult b = r.render(cam, tf, s);
                    EXPECT_TRUE(same_bits(a, b)) << cfg.name << " threads, effects " << fx;
                    s.simd = false;
                    const RenderResult c = r.render(cam, tf, s);
                    if (cpu_has_avx2()) {
                        EXPECT_TRUE(ran_simd_and_scalar(a, c)) << cfg.name;
                    }
                    EXPECT_TRUE(same_bits(a, c)) << cfg.name << " simd, effects " << fx;
                    EXPECT_EQ(a.samples, c.samples) << cfg.name;
                    s.simd = true;
                    s.effects.empty_space_skipping = true;
                    const RenderResult d = r.render(cam, tf, s);
                    EXPECT_LT(max_diff(a, d), 2e-4) << cfg.name << " skipping, effects " << fx;
                }
            }
        }
    }
}

TEST(Preintegration, TableIsBuiltOncePerTransferFunctionAndReported) {
    const core::Volume vol = int16_blob({20, 18, 16});
    Renderer r(vol);
    const Camera cam =
        patient_view_camera(vol.geometry(), PatientView::Anterior, 25, 15, Projection::Perspective);
    RenderSettings s;
    s.width = s.height = 8;
    s.classification = Classification::Preintegrated;
    const auto tf = *window::tf_preset("CT-Coronary-Arteries-3");
    const RenderResult a = r.render(cam, tf, s);
    EXPECT_GT(a.preint_table_bytes, 0u);
    EXPECT_GT(a.preint_build_seconds, 0.0);
    EXPECT_GE(a.prepare_seconds, a.preint_build_seconds);
    const RenderResult b = r.render(cam, tf, s);  // cached
    EXPECT_EQ(b.preint_build_seconds, 0.0);
    EXPECT_EQ(b.preint_table_bytes, a.preint_table_bytes);
    EXPECT_GE(r.extra_bytes(), a.preint_table_bytes);
    s.classification = Classification::Post;  // no table when not asked for
    EXPECT_EQ(r.render(cam, tf, s).preint_table_bytes, 0u);
    std::printf("CT-Coronary-Arteries-3: table %zu bytes, built in %.3f ms\n", a.preint_table_bytes,
                1e3 * a.preint_build_seconds);
}

TEST(Preintegration, NamesAndRefusals) {
    EXPECT_EQ(parse_classification("preintegrated"), Classification::Preintegrated);
    EXPECT_STREQ(to_string(Classification::Preintegrated), "preintegrated");
    RenderSettings s;
    s.sampler = SamplerKind::Plane;
    s.step_mode = StepMode::Knots;
    s.mode = Mode::Composite;
    EXPECT_THROW(validate(s), Error);  // knots composite needs pre-integration
    s.classification = Classification::Pre;
    EXPECT_THROW(validate(s), Error);
    s.classification = Classification::Preintegrated;
    EXPECT_NO_THROW(validate(s));
    s.step_mode = StepMode::Millimetres;
    s.step_mode = StepMode::Crossings;
    EXPECT_THROW(validate(s), Error);  // crossings: use knots
    s.mode = Mode::Mip;                // other modes ignore the classification
    EXPECT_NO_THROW(validate(s));
}

}  // namespace
}  // namespace planecast::render::test
