// SPDX-License-Identifier: Apache-2.0 — libs/render/test/test_util.hpp: small volumes, transfer
// functions and sampler configurations shared by the render tests.
#pragma once

#include <cmath>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <planecast/core/volume.hpp>
#include <planecast/render/render.hpp>
#include <planecast/window/transfer.hpp>

namespace planecast::render::test {

/// A float volume with value f(i, j, k) at every voxel (int16: f rounded to the nearest HU).
inline core::Volume make_field(std::array<std::int64_t, 3> ext, core::Vec3 spacing,
                               const std::function<double(double, double, double)>& f,
                               bool int16 = false) {
    core::Geometry g;
    g.extent = ext;
    g.spacing = spacing;
    core::Volume v = int16 ? core::Volume::make_int16(g) : core::Volume::make_float(g);
    for (std::int64_t k = 0; k < ext[2]; ++k)
        for (std::int64_t j = 0; j < ext[1]; ++j)
            for (std::int64_t i = 0; i < ext[0]; ++i) {
                const double x =
                    f(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k));
                v.set(i, j, k, int16 ? std::round(x) : x);
            }
    return v;
}

/// An int16 volume: a Gaussian blob on a -1000 HU background with a ±300 HU ripple (rounded),
/// spacing 0.9 × 1.1 × 1.4 mm: the AVX2 int16 kernels' test volume.
inline core::Volume int16_blob(std::array<std::int64_t, 3> ext) {
    const double cx = 0.45 * ext[0], cy = 0.5 * ext[1], cz = 0.55 * ext[2];
    return make_field(
        ext, {0.9, 1.1, 1.4},
        [=](double i, double j, double k) {
            const double r = std::hypot(i - cx, j - cy, k - cz);
            return 1500.0 * std::exp(-r * r / 40.0) - 1000.0 +
                   300.0 * std::sin(0.9 * i + 0.4 * k) * std::cos(0.7 * j);
        },
        true);
}

/// Two renders with the same pixels to the bit.
inline bool same_bits(const RenderResult& a, const RenderResult& b) {
    return a.rgba.size() == b.rgba.size() &&
           std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(float)) == 0;
}

/// Whether this CPU runs the AVX2 kernels; a SIMD-versus-scalar test without them would compare
/// scalar with scalar, so it skips and says so (issue 25 point 7).
inline bool cpu_has_avx2() { return __builtin_cpu_supports("avx2") != 0; }
#define PLANECAST_SKIP_WITHOUT_AVX2()                                                    \
    do {                                                                                 \
        if (!::planecast::render::test::cpu_has_avx2())                                  \
            GTEST_SKIP() << "this CPU has no AVX2: SIMD = scalar cannot be tested here"; \
    } while (0)

/// A SIMD-versus-scalar pair: `simd` ran the AVX2 kernels and `scalar` did not (else the pair
/// compares one path with itself).
inline ::testing::AssertionResult ran_simd_and_scalar(const RenderResult& simd,
                                                      const RenderResult& scalar) {
    if (!simd.simd) return ::testing::AssertionFailure() << "the SIMD render ran scalar code";
    if (scalar.simd || scalar.packets)
        return ::testing::AssertionFailure() << "the scalar render ran the AVX2 kernels";
    return ::testing::AssertionSuccess();
}

/// Grey ramp from lo (transparent black) to hi (white, opacity `a_hi` per mm).
inline window::TransferFunction ramp_tf(double lo, double hi, double a_hi = 0.5) {
    window::TransferFunction tf;
    tf.name = "ramp";
    tf.opacity = {{lo, 0.0}, {hi, a_hi}};
    tf.color = {{lo, 0.0, 0.0, 0.0}, {hi, 1.0, 1.0, 1.0}};
    return tf;
}

/// One sampler configuration under test.
struct SamplerConfig {
    std::string name;
    SamplerKind sampler;
    PlaneInterp interp = PlaneInterp::Bilinear;
    PlaneFamily family = PlaneFamily::Most;
    bool crossings = false;
    int stride = 1;
    Classification classification = Classification::Post;
    bool knots = false;  ///< step "knots" (plane sampler)
    RenderSettings settings(double step) const {
        RenderSettings s;
        s.sampler = sampler;
        s.plane_interp = interp;
        s.plane_family = family;
        s.step_mm = step;
        s.step_mode = crossings ? StepMode::Crossings
                      : knots   ? StepMode::Knots
                                : StepMode::Millimetres;
        s.plane_stride = stride;
        s.classification = classification;
        return s;
    }
};

inline std::vector<SamplerConfig> all_configs() {
    using K = SamplerKind;
    using F = PlaneFamily;
    return {{"trilinear", K::Trilinear},
            {"plane_most", K::Plane, PlaneInterp::Bilinear, F::Most},
            {"plane_fewest", K::Plane, PlaneInterp::Bilinear, F::Fewest},
            {"plane_x", K::Plane, PlaneInterp::Bilinear, F::X},
            {"plane_y", K::Plane, PlaneInterp::Bilinear, F::Y},
            {"plane_z", K::Plane, PlaneInterp::Bilinear, F::Z},
            {"plane_paper", K::Plane, PlaneInterp::Paper, F::Most},
            {"crossings", K::Plane, PlaneInterp::Bilinear, F::Most, true},
            {"crossings_paper", K::Plane, PlaneInterp::Paper, F::Most, true},
            {"plane_stride2", K::Plane, PlaneInterp::Bilinear, F::Most, false, 2},
            {"plane_stride8_fewest", K::Plane, PlaneInterp::Bilinear, F::Fewest, false, 8},
            {"plane_paper_stride4", K::Plane, PlaneInterp::Paper, F::Most, false, 4}};
}

/// The tricubic sampler (post, and pre-integrated): not in all_configs(), whose tests compare the
/// trilinear and plane samplers; the shared contract and hard-case suites take it too.
inline std::vector<SamplerConfig> tricubic_configs() {
    return {{"tricubic", SamplerKind::Tricubic},
            {"tricubic_preint", SamplerKind::Tricubic, PlaneInterp::Bilinear, PlaneFamily::Most,
             false, 1, Classification::Preintegrated}};
}

/// The pre-integrated configurations (classification "preintegrated"): both samplers at the
/// regular step and the plane sampler over knots (composite knot to knot).
inline std::vector<SamplerConfig> preintegrated_configs() {
    using K = SamplerKind;
    using F = PlaneFamily;
    using I = PlaneInterp;
    const auto P = Classification::Preintegrated;
    return {{"trilinear_preint", K::Trilinear, I::Bilinear, F::Most, false, 1, P},
            {"plane_most_preint", K::Plane, I::Bilinear, F::Most, false, 1, P},
            {"plane_paper_preint", K::Plane, I::Paper, F::Most, false, 1, P},
            {"knots_most_preint", K::Plane, I::Bilinear, F::Most, false, 1, P, true},
            {"knots_fewest_preint", K::Plane, I::Bilinear, F::Fewest, false, 1, P, true},
            {"knots_paper_preint", K::Plane, I::Paper, F::Most, false, 1, P, true}};
}

/// Asserts every traced sample lies inside the domain (with float slack) and is finite.
inline void expect_inside(const core::Geometry& g, const std::vector<TracedSample>& ss) {
    for (const auto& s : ss) {
        ASSERT_TRUE(std::isfinite(s.value));
        for (int a = 0; a < 3; ++a) {
            const double lo = g.extent[a] >= 2 ? 0.0 : -0.5;
            const double hi = g.extent[a] >= 2 ? static_cast<double>(g.extent[a] - 1) : 0.5;
            ASSERT_GE(s.index[a], lo - 1e-3) << "axis " << a;
            ASSERT_LE(s.index[a], hi + 1e-3) << "axis " << a;
        }
    }
}

inline bool all_finite(const RenderResult& r) {
    for (float v : r.rgba)
        if (!std::isfinite(v)) return false;
    return true;
}

/// Index position → LPS ray through it along `dir` (LPS), starting `back` mm before it.
inline core::Ray ray_through(const core::Geometry& g, core::Vec3 index, core::Vec3 dir,
                             double back = 100.0) {
    const core::Vec3 p = g.index_to_patient().apply(index);
    const core::Vec3 d = core::normalized(dir);
    return {p - back * d, d};
}

/// RMSE over the colour channels of two renders of the same size (alpha left out).
inline double rmse(const RenderResult& a, const RenderResult& b) {
    double s = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < a.rgba.size(); ++i) {
        if (i % 4 == 3) continue;
        const double d = static_cast<double>(a.rgba[i]) - b.rgba[i];
        s += d * d;
        ++n;
    }
    return std::sqrt(s / static_cast<double>(n));
}

}  // namespace planecast::render::test
