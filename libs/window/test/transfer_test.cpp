// SPDX-License-Identifier: Apache-2.0 — libs/window/test/transfer_test.cpp: transfer-function
// evaluation, LUT resolution, presets and both parsers.
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include <planecast/core/error.hpp>
#include <planecast/window/transfer.hpp>

namespace pw = planecast::window;

namespace {

// Expects `fn` to throw planecast::Error whose message contains `needle`.
template <class F>
void expect_error_containing(F&& fn, const std::string& needle) {
    try {
        fn();
        ADD_FAILURE() << "no error thrown, expected one mentioning " << needle;
    } catch (const planecast::Error& e) {
        EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
        EXPECT_EQ(e.code(), planecast::Errc::BadInput);
    }
}

}  // namespace

TEST(TransferFunction, InterpolatesLinearlyBetweenNodesAndHoldsEnds) {
    pw::TransferFunction tf;
    tf.opacity = {{0.0, 0.0}, {100.0, 0.5}, {200.0, 1.0}};
    tf.color = {{0.0, 0.0, 0.2, 1.0}, {100.0, 1.0, 0.4, 0.0}};
    EXPECT_DOUBLE_EQ(tf.opacity_at(50.0), 0.25);
    EXPECT_DOUBLE_EQ(tf.opacity_at(150.0), 0.75);
    EXPECT_DOUBLE_EQ(tf.opacity_at(-1e9), 0.0);
    EXPECT_DOUBLE_EQ(tf.opacity_at(1e9), 1.0);
    EXPECT_DOUBLE_EQ(tf.opacity_at(std::numeric_limits<double>::quiet_NaN()), 0.0);
    const auto c = tf.color_at(25.0);
    EXPECT_DOUBLE_EQ(c[0], 0.25);
    EXPECT_DOUBLE_EQ(c[1], 0.25);
    EXPECT_DOUBLE_EQ(c[2], 0.75);
    EXPECT_DOUBLE_EQ(tf.color_at(500.0)[0], 1.0);
    EXPECT_DOUBLE_EQ(tf.gradient_opacity_at(3.0), 1.0);  // absent → constant 1
    EXPECT_TRUE(tf.gradient_opacity_is_constant());
    tf.gradient_opacity = {{0.0, 0.0}, {10.0, 1.0}};
    EXPECT_DOUBLE_EQ(tf.gradient_opacity_at(5.0), 0.5);
    EXPECT_FALSE(tf.gradient_opacity_is_constant());
}

TEST(TransferPresets, ProvidesEveryPresetOfPresetsMdSection3) {
    for (const char* name :
         {"CT-Bone", "CT-Muscle", "CT-Soft-Tissue", "CT-MIP", "CT-Cardiac", "CT-Cardiac2",
          "CT-Coronary-Arteries-3", "CT-Chest-Contrast-Enhanced"}) {
        const auto tf = pw::tf_preset(name);
        ASSERT_TRUE(tf.has_value()) << name;
        EXPECT_EQ(tf->name, name);
        EXPECT_GE(tf->opacity.size(), 4u) << name;
        EXPECT_GE(tf->color.size(), 3u) << name;
        EXPECT_TRUE(tf->gradient_opacity_is_constant()) << name;
        EXPECT_DOUBLE_EQ(tf->unit_distance_mm, 1.0);
    }
    EXPECT_FALSE(pw::tf_preset("CT-Nonexistent").has_value());
    EXPECT_EQ(pw::tf_preset_names().size(), 8u);
}

TEST(TransferPresets, CtBoneMatchesPresetsMdNodes) {
    const auto tf = *pw::tf_preset("CT-Bone");
    ASSERT_EQ(tf.opacity.size(), 4u);
    EXPECT_DOUBLE_EQ(tf.opacity[1].hu, -16.4458);
    EXPECT_DOUBLE_EQ(tf.opacity[2].hu, 641.385);
    EXPECT_DOUBLE_EQ(tf.opacity[2].opacity, 0.715686);
    EXPECT_DOUBLE_EQ(tf.opacity[3].opacity, 0.705882);
    EXPECT_NEAR(tf.color[1].r, 0.729, 5e-4);
    EXPECT_NEAR(tf.color[2].g, 0.816, 5e-4);
    EXPECT_TRUE(tf.shading.enabled);
    EXPECT_DOUBLE_EQ(tf.shading.ambient, 0.1);
    EXPECT_DOUBLE_EQ(tf.shading.diffuse, 0.9);
    EXPECT_DOUBLE_EQ(tf.shading.specular, 0.2);
    EXPECT_DOUBLE_EQ(tf.shading.power, 10.0);
    const auto soft = *pw::tf_preset("CT-Soft-Tissue");
    EXPECT_FALSE(soft.shading.enabled);
    EXPECT_DOUBLE_EQ(soft.shading.ambient, 0.2);
    // Opacity halfway up the 7 HU ramp of CT-Soft-Tissue
    EXPECT_NEAR(soft.opacity_at((-167.01 + -160.0) / 2), 0.5, 1e-12);
}

TEST(TransferLut, ResolvesTheSteepestRampOfCoronaryArteries3) {
    const auto tf = *pw::tf_preset("CT-Coronary-Arteries-3");
    const auto lut = pw::build_lut(tf);
    const double ramp = 129.982 - 128.643;  // 1.339 HU
    EXPECT_GE(lut.inv_step, 10.0 / ramp - 1e-9);
    EXPECT_DOUBLE_EQ(lut.hu_min, -2048.0);
    // The LUT agrees with exact evaluation everywhere (dense scan, incl. the ramp)
    double worst = 0.0;
    for (double hu = -2100.0; hu <= 3700.0; hu += 0.0371) {
        const auto e = lut.lookup(static_cast<float>(hu));
        const auto c = tf.color_at(hu);
        worst = std::max(worst, std::abs(e[3] - tf.opacity_at(hu)));
        for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(e[k] - c[k]));
    }
    // Within one step of a kink the LUT's chord differs by at most slope·step/2... bounded here
    EXPECT_LT(worst, 0.04);
    // Midway up the ramp the opacity is half of 0.0982143
    EXPECT_NEAR(lut.lookup(static_cast<float>((128.643 + 129.982) / 2))[3], 0.0982143 / 2, 0.005);
}

TEST(TransferLut, ClampsOutsideRangeAndMapsNanToFirstEntry) {
    const auto tf = *pw::tf_preset("CT-Bone");
    const auto lut = pw::build_lut(tf);
    EXPECT_LE(lut.inv_step, 16.0);
    EXPECT_GE(lut.inv_step, 1.0);
    EXPECT_FLOAT_EQ(lut.lookup(-1e6f)[3], 0.0f);
    EXPECT_FLOAT_EQ(lut.lookup(1e6f)[3], static_cast<float>(0.705882));
    EXPECT_FLOAT_EQ(lut.lookup(std::numeric_limits<float>::quiet_NaN())[3], lut.rgba[0][3]);
    EXPECT_NEAR(lut.lookup(300.0f)[3], tf.opacity_at(300.0), 1e-5);
}

TEST(TransferJson, ParsesTheDocumentedFormat) {
    const auto tf = pw::parse_tf_json(R"({
        "name": "mine", "unit_distance_mm": 2.0,
        "scalar_opacity": [[100, 1.0], [0, 0.0]],
        "color": [[0, 0, 0, 0], [100, 1, 0.5, 0.25]],
        "gradient_opacity": [[0, 0.5], [50, 1]],
        "shading": {"enabled": true, "ambient": 0.3, "diffuse": 0.6, "specular": 0.5,
                    "specular_power": 40}})",
                                      "mine.json");
    EXPECT_EQ(tf.name, "mine");
    EXPECT_DOUBLE_EQ(tf.unit_distance_mm, 2.0);
    ASSERT_EQ(tf.opacity.size(), 2u);
    EXPECT_DOUBLE_EQ(tf.opacity[0].hu, 0.0);  // sorted
    EXPECT_DOUBLE_EQ(tf.opacity_at(50.0), 0.5);
    EXPECT_DOUBLE_EQ(tf.color_at(50.0)[1], 0.25);
    EXPECT_DOUBLE_EQ(tf.gradient_opacity_at(25.0), 0.75);
    EXPECT_TRUE(tf.shading.enabled);
    EXPECT_DOUBLE_EQ(tf.shading.power, 40.0);
}

TEST(TransferJson, NamesMissingAndUnknownKeysAndBadValues) {
    expect_error_containing([] { pw::parse_tf_json(R"({"color": []})", "a.json"); },
                            "missing key \"scalar_opacity\"");
    expect_error_containing([] { pw::parse_tf_json(R"({"scalar_opacity": []})", "b.json"); },
                            "missing key \"color\"");
    expect_error_containing(
        [] { pw::parse_tf_json(R"({"scalar_opacity": [], "color": [], "colour": 1})", "c.json"); },
        "unknown key \"colour\"");
    expect_error_containing(
        [] { pw::parse_tf_json(R"({"scalar_opacity": [[0, 2]], "color": []})", "d.json"); },
        "scalar_opacity[0]");
    expect_error_containing([] { pw::parse_tf_json("{nope", "e.json"); }, "e.json");
}

TEST(TransferSlicerXml, ReadsVolumePropertyEntriesAndRejectsBadCounts) {
    const auto all = pw::parse_slicer_presets_xml(
        R"(<?xml version="1.0"?><MRML>
        <VolumeProperty name="A &amp; B" shade="0" ambient="0.3" diffuse="0.7" specular="0.1"
           specularPower="5" gradientOpacity="4 0 0.5 100 1"
           scalarOpacity="4 0 0 10 1" colorTransfer="8 0 0 0 0 10 1 1 1" interpolation="1"/>
        <VolumeProperty name="C" scalarOpacity="2 0 1" colorTransfer="4 0 1 0 0"></VolumeProperty>
        </MRML>)",
        "p.xml");
    ASSERT_EQ(all.size(), 2u);
    EXPECT_EQ(all[0].name, "A & B");
    EXPECT_FALSE(all[0].shading.enabled);
    EXPECT_DOUBLE_EQ(all[0].shading.ambient, 0.3);
    EXPECT_DOUBLE_EQ(all[0].shading.power, 5.0);
    EXPECT_DOUBLE_EQ(all[0].opacity_at(5.0), 0.5);
    EXPECT_DOUBLE_EQ(all[0].gradient_opacity_at(50.0), 0.75);
    EXPECT_FALSE(all[0].gradient_opacity_is_constant());
    EXPECT_EQ(all[1].name, "C");
    EXPECT_DOUBLE_EQ(all[1].color_at(0.0)[0], 1.0);

    expect_error_containing(
        [] {
            pw::parse_slicer_presets_xml(
                R"(<VolumeProperty name="X" scalarOpacity="6 0 0 1 1" colorTransfer="4 0 1 1 1"/>)",
                "q.xml");
        },
        "scalarOpacity: count 6 but 4 values");
    expect_error_containing(
        [] {
            pw::parse_slicer_presets_xml(R"(<VolumeProperty name="Y" scalarOpacity="2 0 0"/>)",
                                         "r.xml");
        },
        "missing attribute colorTransfer");
    expect_error_containing([] { pw::parse_slicer_presets_xml("<MRML/>", "s.xml"); },
                            "no <VolumeProperty>");
}

// Found by planecast_fuzz_presets: a value count such as 1e300 in a presets.xml list was
// converted to size_t (undefined behaviour, UBSan's float-cast-overflow) before it was checked.
TEST(SlicerPresets, HugeValueCountIsBadInputNamingTheFile) {
    for (const char* count : {"1e300", "18446744073709551616", "99"})
        expect_error_containing(
            [count] {
                pw::parse_slicer_presets_xml(
                    std::string(R"(<VolumeProperty name="X" scalarOpacity=")") + count +
                        R"( 0 0 1 1" colorTransfer="4 0 1 1 1"/>)",
                    "h.xml");
            },
            "scalarOpacity: value count");
}

// Found by planecast_fuzz_tf (input "1e400..."): nlohmann's out_of_range.406 for a number beyond
// double escaped parse_tf_json as a non-planecast exception (exit 70) instead of bad input.
TEST(TransferJson, NumberBeyondDoubleIsBadInputNamingTheFile) {
    expect_error_containing(
        [] {
            pw::parse_tf_json(R"({"scalar_opacity": [[0, 1e400]], "color": [[0, 1, 1, 1]]})",
                              "big.json");
        },
        "big.json");
}
