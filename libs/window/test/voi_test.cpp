// SPDX-License-Identifier: Apache-2.0 — libs/window/test/voi_test.cpp: the DICOM VOI functions at
// their boundaries (values worked out by hand from PS3.3 C.11.2.1.2), and whole-volume windowing.
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <planecast/core/error.hpp>
#include <planecast/core/volume.hpp>
#include <planecast/window/voi.hpp>

namespace pw = planecast::window;
using pw::VoiFunction;

namespace {
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
pw::VoiWindow lin(double c, double w) { return {c, w, VoiFunction::Linear}; }
pw::VoiWindow exact(double c, double w) { return {c, w, VoiFunction::LinearExact}; }
pw::VoiWindow sig(double c, double w) { return {c, w, VoiFunction::Sigmoid}; }

// voi(w, x, 0, 255) is exactly y, for each {x, y}
void expect_voi(const pw::VoiWindow& w, std::initializer_list<std::pair<double, double>> xy) {
    for (const auto& [x, y] : xy) EXPECT_DOUBLE_EQ(pw::voi(w, x, 0, 255), y) << "x = " << x;
}
// voi_quantized(w, x, 255) is q, for each {x, q}
void expect_quantized(const pw::VoiWindow& w,
                      std::initializer_list<std::pair<double, unsigned>> xq) {
    for (const auto& [x, q] : xq) EXPECT_EQ(pw::voi_quantized(w, x, 255), q) << "x = " << x;
}
}  // namespace

TEST(VoiLinear, BrainWindowBordersAndInterior) {
    // c = 40, w = 80: left border c - 0.5 - 79/2 = 0, right border c - 0.5 + 79/2 = 79
    const auto w = lin(40, 80);
    EXPECT_DOUBLE_EQ(pw::voi(w, 0.0, 0, 255), 0.0);  // x exactly at the left border → y_min
    EXPECT_DOUBLE_EQ(pw::voi(w, -5.0, 0, 255), 0.0);
    EXPECT_GT(pw::voi(w, 0.001, 0, 255), 0.0);
    EXPECT_DOUBLE_EQ(pw::voi(w, 79.0, 0, 255), 255.0);  // (39.5/79 + 0.5)·255
    EXPECT_DOUBLE_EQ(pw::voi(w, 79.001, 0, 255), 255.0);
    EXPECT_DOUBLE_EQ(pw::voi(w, 39.5, 0, 255), 127.5);                // centre - 0.5 is mid-grey
    EXPECT_NEAR(pw::voi(w, 40.0, 0, 255), 129.11392405063293, 1e-9);  // (0.5/79 + 0.5)·255
    EXPECT_NEAR(pw::voi(w, 40.0, -1, 1), 2 * 0.5063291139240507 - 1, 1e-12);
    EXPECT_EQ(pw::voi_quantized(w, 40.0, 255), 129u);
    EXPECT_EQ(pw::voi_quantized(w, 40.0, 65535), 33182u);  // 33182.278…
    EXPECT_EQ(pw::voi_quantized(w, 0.0, 255), 0u);
    EXPECT_EQ(pw::voi_quantized(w, 79.0, 255), 255u);
    EXPECT_EQ(pw::voi_quantized(w, 80.0, 255), 255u);
}

TEST(VoiLinear, WidthOneIsAThresholdAtCentreMinusHalf) {
    // w = 1: both borders at c - 0.5 = 39.5
    const auto w = lin(40, 1);
    expect_voi(w, {{39.5, 0.0}, {39.5000001, 255.0}});
    expect_quantized(w, {{39.0, 0u}, {39.5, 0u}, {40.0, 255u}});
}

TEST(VoiLinear, WidthTwoRampsOverOneUnit) {
    // w = 2: borders 39 and 40; y = ((x - 39.5)/1 + 0.5)·255
    const auto w = lin(40, 2);
    expect_voi(w, {{39.0, 0.0}, {39.25, 63.75}, {39.5, 127.5}, {40.0, 255.0}, {40.5, 255.0}});
    expect_quantized(w, {{39.25, 63u}, {39.0, 0u}, {40.0, 255u}});
}

TEST(VoiLinear, VeryLargeWidthStaysNearMidGrey) {
    const auto w = lin(0, 1e9);
    EXPECT_NEAR(pw::voi(w, 0.0, 0, 255), 127.50000012750002, 1e-9);
    EXPECT_NEAR(pw::voi(w, 1000.0, 0, 255), 127.50025512750024, 1e-9);
    EXPECT_EQ(pw::voi_quantized(w, -32768, 255), 127u);
    EXPECT_EQ(pw::voi_quantized(w, 32767, 255), 127u);
}

TEST(VoiLinear, NegativeCentreLungWindow) {
    // c = -600, w = 1500: borders -600 - 0.5 ∓ 749.5 = -1350 and 149
    const auto w = lin(-600, 1500);
    EXPECT_DOUBLE_EQ(pw::voi(w, -1350.0, 0, 255), 0.0);
    EXPECT_NEAR(pw::voi(w, -1349.0, 0, 255), 0.17011340893929, 1e-9);
    EXPECT_NEAR(pw::voi(w, -600.0, 0, 255), 127.58505670446965, 1e-9);
    EXPECT_NEAR(pw::voi(w, 0.0, 0, 255), 229.65310206804537, 1e-9);
    EXPECT_DOUBLE_EQ(pw::voi(w, 149.0, 0, 255), 255.0);
    EXPECT_DOUBLE_EQ(pw::voi(w, 149.5, 0, 255), 255.0);
    EXPECT_EQ(pw::voi_quantized(w, -1349.0, 255), 0u);
    EXPECT_EQ(pw::voi_quantized(w, -600.0, 255), 127u);
    EXPECT_EQ(pw::voi_quantized(w, 0.0, 255), 229u);
}

TEST(VoiLinearExact, BordersAtCentrePlusMinusHalfWidth) {
    const auto w = exact(40, 80);  // borders 0 and 80
    expect_voi(w, {{0.0, 0.0}, {20.0, 63.75}, {40.0, 127.5}, {80.0, 255.0}, {80.5, 255.0}});
    expect_quantized(w, {{20.0, 63u}});
    // w below 1 is valid for LINEAR_EXACT: w = 0.5 around c = 0 has borders ±0.25
    const auto narrow = exact(0, 0.5);
    EXPECT_DOUBLE_EQ(pw::voi(narrow, -0.25, 0, 1), 0.0);
    EXPECT_DOUBLE_EQ(pw::voi(narrow, 0.0, 0, 1), 0.5);
    EXPECT_DOUBLE_EQ(pw::voi(narrow, 0.125, 0, 1), 0.75);
    EXPECT_DOUBLE_EQ(pw::voi(narrow, 0.3, 0, 1), 1.0);
    const auto lung = exact(-600, 1500);  // borders -1350 and 150
    expect_voi(lung, {{-600.0, 127.5}, {150.0, 255.0}, {-1350.0, 0.0}});
}

TEST(VoiSigmoid, UsesFactorFourFromPs33) {
    const auto w = sig(40, 80);
    EXPECT_DOUBLE_EQ(pw::voi(w, 40.0, 0, 255), 127.5);
    EXPECT_NEAR(pw::voi(w, 80.0, 0, 255), 224.60325488436, 1e-9);    // 255/(1+e^-2)
    EXPECT_NEAR(pw::voi(w, 0.0, 0, 255), 30.396745115639977, 1e-9);  // 255/(1+e^2)
    EXPECT_EQ(pw::voi_quantized(w, 80.0, 255), 224u);
    EXPECT_EQ(pw::voi_quantized(w, 0.0, 255), 30u);
    EXPECT_NEAR(pw::voi(sig(-600, 1500), -225.0, 0, 255), 186.41993755065124, 1e-9);
    EXPECT_NEAR(pw::voi(sig(0, 1e9), 1000.0, 0, 255), 127.5, 1e-3);
    EXPECT_NEAR(pw::voi(sig(0, 1e-3), 1.0, 0, 255), 255.0, 1e-9);  // saturates, no overflow
    EXPECT_NEAR(pw::voi(sig(0, 1e-3), -1.0, 0, 255), 0.0, 1e-9);
}

TEST(VoiWindow, RejectsInvalidWidthsAndMapsNanToMinimum) {
    EXPECT_THROW(pw::check_window(lin(40, 0.5), "t"), planecast::Error);  // LINEAR needs w >= 1
    EXPECT_NO_THROW(pw::check_window(lin(40, 1), "t"));
    EXPECT_NO_THROW(pw::check_window(exact(40, 0.5), "t"));
    EXPECT_THROW(pw::check_window(exact(40, 0), "t"), planecast::Error);
    EXPECT_THROW(pw::check_window(sig(40, -3), "t"), planecast::Error);
    EXPECT_THROW(pw::check_window(lin(kNan, 80), "t"), planecast::Error);
    try {
        pw::check_window(lin(40, 0), "--window 0,40");
        FAIL();
    } catch (const planecast::Error& e) {
        EXPECT_EQ(e.code(), planecast::Errc::Usage);
        EXPECT_NE(std::string(e.what()).find("--window 0,40"), std::string::npos);
    }
    EXPECT_DOUBLE_EQ(pw::voi(lin(40, 80), kNan, 7, 9), 7.0);
    EXPECT_EQ(pw::voi_quantized(sig(40, 80), kNan, 255), 0u);
    EXPECT_EQ(pw::parse_voi_function("LINEAR_EXACT"), VoiFunction::LinearExact);
    EXPECT_EQ(pw::parse_voi_function("sigmoid"), VoiFunction::Sigmoid);
    EXPECT_FALSE(pw::parse_voi_function("cubic").has_value());
}

TEST(VoiVolume, Int16AndFloatVolumesMatchScalarOnAnyThreadCount) {
    planecast::core::Geometry g;
    g.extent = {67, 33, 5};
    auto vi = planecast::core::Volume::make_int16(g);
    auto vf = planecast::core::Volume::make_float(g);
    auto si = vi.int16();
    auto sf = vf.float32();
    for (std::size_t i = 0; i < si.size(); ++i) {
        si[i] = static_cast<std::int16_t>(static_cast<int>(i * 37 % 4001) - 2000);
        sf[i] = static_cast<float>(si[i]) + 0.25f;
    }
    sf[5] = std::numeric_limits<float>::quiet_NaN();
    const auto w = lin(40, 80);
    for (int threads : {1, 2}) {
        std::vector<std::uint8_t> o8(vi.size());
        std::vector<std::uint16_t> o16(vf.size());
        pw::window_volume_u8(vi, w, o8, threads);
        pw::window_volume_u16(vf, w, o16, threads);
        for (std::size_t i = 0; i < si.size(); ++i) {
            ASSERT_EQ(o8[i], pw::voi_quantized(w, si[i], 255)) << i;
            ASSERT_EQ(o16[i], pw::voi_quantized(w, sf[i], 65535)) << i;
        }
        EXPECT_EQ(o16[5], 0u);
    }
    std::vector<std::uint8_t> wrong(3);
    EXPECT_THROW(pw::window_volume_u8(vi, w, wrong), planecast::Error);
}
