// SPDX-License-Identifier: Apache-2.0 — libs/bench/test/options_test.cpp: a SweepConfig from
// planecast-bench's textual lists, the one-line errors naming flag and item, and the summary.
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <planecast/bench/options.hpp>
#include <planecast/core/error.hpp>

namespace pb = planecast::bench;
namespace render = planecast::render;
using planecast::Errc;
using planecast::Error;

namespace {

// The message of the Error{Usage} `f` throws ("" when it throws none or another code)
template <class F>
std::string usage_error(F&& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.code() == Errc::Usage ? std::string(e.what()) : std::string();
    }
    return {};
}

}  // namespace

TEST(BenchOptions, SplitSkipsEmptyItems) {
    EXPECT_EQ(pb::split_list("a,b,,c,"), (std::vector<std::string>{"a", "b", "c"}));
    EXPECT_TRUE(pb::split_list("").empty());
}

TEST(BenchOptions, ListsSetEveryField) {
    pb::SweepConfig c;
    pb::SweepLists l;
    l.samplers = "plane-paper,trilinear";
    l.families = "x,fewest";
    l.strides = "1,4";
    l.steps = "0.5,knots,0.25";
    l.classifications = "pre,preintegrated";
    l.threads = "2,N,all,0";
    l.truth = "heart";
    pb::set_lists(c, l);
    EXPECT_EQ(c.variants,
              (std::vector<pb::Variant>{pb::Variant::PlanePaper, pb::Variant::Trilinear}));
    EXPECT_EQ(c.families, (std::vector<render::PlaneFamily>{render::PlaneFamily::X,
                                                            render::PlaneFamily::Fewest}));
    EXPECT_EQ(c.plane_strides, (std::vector<int>{1, 4}));
    EXPECT_EQ(c.steps, (std::vector<double>{0.5, 0.25}));
    EXPECT_TRUE(c.step_knots);
    EXPECT_EQ(c.classifications,
              (std::vector<render::Classification>{render::Classification::Pre,
                                                   render::Classification::Preintegrated}));
    EXPECT_EQ(c.threads, (std::vector<int>{2, 0, 0, 0}));
    ASSERT_TRUE(c.truth);
    EXPECT_EQ(*c.truth, planecast::phantom::Anatomy::Heart);
}

TEST(BenchOptions, DefaultListsAreTheConfigDefaults) {
    pb::SweepConfig c, d;
    pb::set_lists(c, pb::SweepLists{});
    EXPECT_EQ(c.variants, d.variants);
    EXPECT_EQ(c.families, d.families);
    EXPECT_EQ(c.plane_strides, d.plane_strides);
    EXPECT_EQ(c.steps, d.steps);
    EXPECT_FALSE(c.step_knots);
    EXPECT_EQ(c.classifications, d.classifications);
    EXPECT_EQ(c.threads, d.threads);
    EXPECT_FALSE(c.truth);
}

TEST(BenchOptions, BadItemsNameTheFlagAndTheItem) {
    EXPECT_EQ(usage_error([] {
                  pb::parse_samplers({"trilinear", "cubic"});
              }),
              "--samplers: unknown value \"cubic\" (trilinear, plane, plane-paper, "
              "plane-crossings)");
    EXPECT_EQ(usage_error([] { pb::parse_plane_families({"w"}); }),
              "--plane-families: unknown value \"w\" (most, fewest, x, y, z)");
    EXPECT_EQ(usage_error([] { pb::parse_classifications({"nope"}); }),
              "--classification: unknown value \"nope\" (a classification the scene format "
              "accepts)");
    EXPECT_EQ(usage_error([] { pb::parse_plane_strides({"65"}); }),
              "--plane-strides: \"65\" is not a stride in [1, 64]");
    EXPECT_EQ(usage_error([] { pb::parse_plane_strides({"0"}); }),
              "--plane-strides: \"0\" is not a stride in [1, 64]");
    EXPECT_EQ(usage_error([] { pb::parse_plane_strides({"2x"}); }),
              "--plane-strides: \"2x\" is not a stride in [1, 64]");
    bool knots = false;
    for (const char* bad : {"0", "-1", "inf", "nan", "1mm", "x"})
        EXPECT_EQ(usage_error([&] { pb::parse_steps({bad}, knots); }),
                  std::string("--steps: \"") + bad +
                      "\" is neither a positive number of mm nor \"knots\"")
            << bad;
    EXPECT_FALSE(knots);
    EXPECT_EQ(usage_error([] { pb::parse_threads({"1025"}); }),
              "--threads: \"1025\" is not a count in [0, 1024]");
    EXPECT_EQ(usage_error([] { pb::parse_threads({"-1"}); }),
              "--threads: \"-1\" is not a count in [0, 1024]");
    EXPECT_EQ(usage_error([] { pb::parse_truth("liver"); }),
              "--truth: unknown phantom \"liver\" (head, heart)");
    pb::SweepConfig c;
    pb::SweepLists l;
    l.steps = "1,,0";
    EXPECT_EQ(usage_error([&] { pb::set_lists(c, l); }),
              "--steps: \"0\" is neither a positive number of mm nor \"knots\"");
}

TEST(BenchOptions, NumericListsAreChecked) {
    EXPECT_EQ(pb::check_steps({1.0, 0.5}), (std::vector<double>{1.0, 0.5}));
    EXPECT_EQ(usage_error([] {
                  pb::check_steps({1.0, -0.5});
              }),
              "--steps: \"-0.500000\" is not a positive number of mm");
    EXPECT_EQ(usage_error([] { pb::check_steps({std::numeric_limits<double>::infinity()}); }),
              "--steps: \"inf\" is not a positive number of mm");
    EXPECT_EQ(pb::check_threads({0, 1024}), (std::vector<int>{0, 1024}));
    EXPECT_EQ(usage_error([] { pb::check_threads({2000}); }),
              "--threads: \"2000\" is not a count in [0, 1024]");
}

TEST(BenchOptions, SummaryListsPointsReferenceAndOutputs) {
    pb::SweepResult r;
    r.scene_name = "head";
    r.computed = 1;
    r.from_cache = 0;
    r.complete = false;
    r.reference.step_mm = 0.0625;
    r.reference.check_step_mm = 0.03125;
    r.reference.check.psnr_db = 61.234;
    pb::Point p;
    p.step_mm = 0.5;
    p.threads_used = 2;
    p.seconds.median = 0.25;
    p.samples_per_second = 12.5e6;
    p.error.rmse = 0.0123;
    p.error.psnr_db = 38.2;
    r.points.push_back(p);
    r.skipped.push_back("plane/most/knots/post knots: mode");
    pb::SpeedupTable t;
    t.threads = 2;
    pb::SpeedupRow row;
    row.error = 0.01;
    row.speedup = 1.5;
    t.rows.push_back(row);
    t.eight_bit_trilinear = pb::TimeAtError{0.125, "trilinear/post", "0.5"};
    r.speedup.push_back(t);
    const std::string s = pb::summary_text(r, "out dir");
    EXPECT_EQ(s,
              "head: 1 points (1 computed, 0 from cache), INCOMPLETE\n"
              "reference: trilinear/post at 0.0625 mm; vs 0.03125 mm: PSNR 61.23 dB\n"
              "curve                                   step thr   median_s Msamples/s      rmse"
              "   psnr_db\n"
              "trilinear/post                           0.5   2     0.2500       12.5    0.0123"
              "     38.20\n"
              "skipped: plane/most/knots/post knots: mode\n"
              "equal-error speed-up vs reference (any, threads 2): 0.01:1.50x\n"
              "  8-bit level: trilinear 0.1250 s trilinear/post @ 0.5; plane not reached\n"
              "results: out dir/results.csv, out dir/results.json, out dir/plots\n");
}
