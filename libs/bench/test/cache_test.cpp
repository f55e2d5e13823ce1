// SPDX-License-Identifier: Apache-2.0 — libs/bench/test/cache_test.cpp: cache keys, cached float
// images and the JSON round trip of a measured point.
#include "cache.hpp"

#include <cmath>
#include <filesystem>
#include <limits>

#include <gtest/gtest.h>
#include <unistd.h>

#include <planecast/bench/sweep.hpp>
#include <planecast/core/error.hpp>

namespace pb = planecast::bench;
namespace fs = std::filesystem;

TEST(BenchCache, KeysDependOnEveryByteOfContent) {
    EXPECT_EQ(pb::detail::key_of("scene a"), pb::detail::key_of("scene a"));
    EXPECT_NE(pb::detail::key_of("scene a"), pb::detail::key_of("scene b"));
    EXPECT_EQ(pb::detail::key_of("").size(), 16u);
}

TEST(BenchCache, VolumeHashSeesVoxelsAndGeometry) {
    planecast::core::Geometry g;
    g.extent = {4, 3, 2};
    auto a = planecast::core::Volume::make_int16(g, 5);
    auto b = planecast::core::Volume::make_int16(g, 5);
    EXPECT_EQ(pb::detail::volume_hash(a), pb::detail::volume_hash(b));
    b.set(3, 2, 1, 6);
    EXPECT_NE(pb::detail::volume_hash(a), pb::detail::volume_hash(b));
    auto c = planecast::core::Volume::make_int16(g, 5);
    c.geometry().spacing.z = 2.0;
    EXPECT_NE(pb::detail::volume_hash(a), pb::detail::volume_hash(c));
}

TEST(BenchCache, FloatImageRoundTripsAndRejectsGarbage) {
    const fs::path dir =
        fs::temp_directory_path() / ("pc-bench-cache-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    pb::detail::FloatImage im{3, 2, 4, std::vector<float>(24)};
    for (std::size_t i = 0; i < im.data.size(); ++i) im.data[i] = 0.25f * static_cast<float>(i);
    pb::detail::write_float_image(dir / "a.ref", im);
    const auto back = pb::detail::read_float_image(dir / "a.ref");
    ASSERT_TRUE(back);
    EXPECT_EQ(back->width, 3);
    EXPECT_EQ(back->data, im.data);
    pb::detail::write_text(dir / "bad.ref", "PCBI\x01");
    EXPECT_FALSE(pb::detail::read_float_image(dir / "bad.ref"));
    EXPECT_FALSE(pb::detail::read_float_image(dir / "missing.ref"));
    fs::remove_all(dir);
}

TEST(BenchCache, PointJsonRoundTripKeepsInfinitePsnr) {
    pb::Point p;
    p.variant = pb::Variant::PlaneCrossings;
    p.family = planecast::render::PlaneFamily::Fewest;
    p.classification = planecast::render::Classification::Pre;
    p.threads = 2;
    p.threads_used = 2;
    p.seconds = {0.5, 0.4, 0.7};
    p.samples = 12345;
    p.error.psnr_db = std::numeric_limits<double>::infinity();
    p.error.rmse = 0.0;
    p.error_check.psnr_db = 61.5;
    p.key = "00ff";
    const pb::Point q = pb::detail::point_from_json(pb::detail::to_json(p));
    EXPECT_EQ(q.variant, p.variant);
    EXPECT_EQ(q.family, p.family);
    EXPECT_FALSE(q.step_mm);
    EXPECT_EQ(q.classification, p.classification);
    EXPECT_TRUE(std::isinf(q.error.psnr_db));
    EXPECT_DOUBLE_EQ(q.error_check.psnr_db, 61.5);
    EXPECT_EQ(q.samples, 12345);
    EXPECT_EQ(q.curve_label(), "plane-crossings/fewest/pre");
    EXPECT_EQ(q.step_label(), "crossings");
}

TEST(SweepConfig, RejectsEmptySetsAndBadSteps) {
    pb::SweepConfig c;
    c.scene = "s.json";
    c.out = "out";
    EXPECT_NO_THROW(pb::validate(c));
    auto expect_usage = [](pb::SweepConfig bad, const char* what) {
        try {
            pb::validate(bad);
            ADD_FAILURE() << "accepted: " << what;
        } catch (const planecast::Error& e) {
            EXPECT_EQ(e.code(), planecast::Errc::Usage) << what;
        }
    };
    auto v = c;
    v.variants.clear();
    expect_usage(v, "empty samplers");
    v = c;
    v.steps = {0.5, 0.0};
    expect_usage(v, "zero step");
    v = c;
    v.steps = {-1.0};
    expect_usage(v, "negative step");
    v = c;
    v.repeat = 0;
    expect_usage(v, "repeat 0");
}
