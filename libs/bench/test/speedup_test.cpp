// SPDX-License-Identifier: Apache-2.0 — libs/bench/test/speedup_test.cpp: equal-error speed-up on
// hand-made curves whose interpolated values are computed by hand.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include <planecast/bench/speedup.hpp>

namespace pb = planecast::bench;

namespace {
// Time grows 10x when the error drops 10x: log t = -log e + c, so t(e) = 1e-3 / e
pb::Curve power_curve(std::string label, double scale) {
    pb::Curve c{std::move(label), {}};
    for (const double e : {1e-1, 1e-2, 1e-3}) c.points.push_back({scale * 1e-3 / e, e});
    return c;
}
}  // namespace

TEST(TimeAtError, InterpolatesLinearlyInLogLog) {
    const std::vector<pb::Curve> g{power_curve("a", 1.0)};
    // Between the measured points 1e-2 (0.1 s) and 1e-3 (1 s): t(10^-2.5) = 10^-0.5 s
    const auto t = pb::time_at_error(g, std::pow(10.0, -2.5));
    ASSERT_TRUE(t);
    EXPECT_NEAR(t->seconds, std::pow(10.0, -0.5), 1e-12);
    EXPECT_EQ(t->label, "a");
}

TEST(TimeAtError, ReturnsMeasuredPointAtOrBelowLevel) {
    const std::vector<pb::Curve> g{power_curve("a", 1.0)};
    EXPECT_NEAR(pb::time_at_error(g, 1e-2)->seconds, 0.1, 1e-12);
    // Coarser than the coarsest point: the coarsest (fastest) point already reaches it
    EXPECT_NEAR(pb::time_at_error(g, 0.5)->seconds, 0.01, 1e-12);
}

TEST(TimeAtError, UnreachableLevelIsNullopt) {
    const std::vector<pb::Curve> g{power_curve("a", 1.0)};
    EXPECT_FALSE(pb::time_at_error(g, 1e-4));
}

TEST(TimeAtError, PicksFastestCurveOfGroup) {
    const std::vector<pb::Curve> g{power_curve("slow", 3.0), power_curve("fast", 0.5)};
    const auto t = pb::time_at_error(g, 1e-2);
    ASSERT_TRUE(t);
    EXPECT_EQ(t->label, "fast");
    EXPECT_NEAR(t->seconds, 0.05, 1e-12);
}

TEST(TimeAtError, NonMonotoneCurveUsesEarliestCrossing) {
    // Error rises again at the finest step (a plane sampler's residual): the earliest
    // crossing of the level wins
    const std::vector<pb::Curve> g{{"p", {{1.0, 1e-1}, {2.0, 1e-3}, {4.0, 1e-2}}}};
    const auto t = pb::time_at_error(g, 1e-2);
    ASSERT_TRUE(t);
    // log-log between (1 s, 1e-1) and (2 s, 1e-3): halfway in log error -> sqrt(2) s
    EXPECT_NEAR(t->seconds, std::sqrt(2.0), 1e-12);
}

TEST(TimeAtError, SinglePointCurveCountsOnlyAtOrAboveItsError) {
    const std::vector<pb::Curve> g{{"crossings", {{0.2, 5e-3}}}};
    EXPECT_NEAR(pb::time_at_error(g, 1e-2)->seconds, 0.2, 1e-15);
    EXPECT_FALSE(pb::time_at_error(g, 1e-3));
}

TEST(CommonErrorLevels, SpanTheOverlapLogSpaced) {
    const std::vector<pb::Curve> a{power_curve("a", 1.0)};              // 1e-3 .. 1e-1
    const std::vector<pb::Curve> b{{"b", {{0.1, 3e-1}, {1.0, 1e-2}}}};  // 1e-2 .. 3e-1
    const auto lv = pb::common_error_levels(a, b, 3);
    ASSERT_EQ(lv.size(), 3u);
    EXPECT_DOUBLE_EQ(lv[0], 1e-1);
    EXPECT_NEAR(lv[1], std::pow(10.0, -1.5), 1e-15);
    EXPECT_DOUBLE_EQ(lv[2], 1e-2);
    const std::vector<pb::Curve> far{{"f", {{1.0, 1e-6}, {2.0, 1e-5}}}};
    EXPECT_TRUE(pb::common_error_levels(a, far, 4).empty());
}

TEST(EqualErrorSpeedup, RatioOfFastestTimes) {
    const std::vector<pb::Curve> tri{power_curve("tri", 4.0)};
    const std::vector<pb::Curve> plane{power_curve("plane", 1.0), power_curve("plane2", 2.0)};
    const std::vector<double> levels{1e-1, 1e-2, std::pow(10.0, -2.5)};
    const auto rows = pb::equal_error_speedup(tri, plane, levels);
    ASSERT_EQ(rows.size(), 3u);
    for (const auto& r : rows) {
        EXPECT_NEAR(r.speedup, 4.0, 1e-9);
        EXPECT_EQ(r.plane.label, "plane");
        EXPECT_NEAR(r.trilinear.seconds, 4.0 * 1e-3 / r.error, 1e-9);
    }
    // A level only one side reaches is skipped
    EXPECT_TRUE(pb::equal_error_speedup(tri, std::vector<pb::Curve>{{"p", {{1.0, 0.5}}}},
                                        std::vector<double>{1e-3})
                    .empty());
}

// The tables say where on the fastest curve a level is reached: a point's step, or the two
// steps a time is interpolated between
TEST(TimeAtError, NamesThePointOrTheSegment) {
    const std::vector<pb::Curve> g{{"plane/most/post", {{0.1, 1e-2, "1"}, {1.0, 1e-3, "0.5"}}},
                                   {"plane/most/knots/post", {{0.4, 2e-3, "knots"}}}};
    const auto between = pb::time_at_error(g, std::pow(10.0, -2.5));
    ASSERT_TRUE(between);
    EXPECT_EQ(between->label, "plane/most/post");
    EXPECT_EQ(between->at, "1-0.5");
    const auto knots = pb::time_at_error(g, 2e-3);
    ASSERT_TRUE(knots);
    EXPECT_EQ(knots->label, "plane/most/knots/post");
    EXPECT_EQ(knots->at, "knots");
    EXPECT_DOUBLE_EQ(knots->seconds, 0.4);
}
