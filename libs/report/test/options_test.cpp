// SPDX-License-Identifier: Apache-2.0 — libs/report/test/options_test.cpp: planecast-report's
// option checks (one-line errors naming flag and item) and its summary text.
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <planecast/core/error.hpp>
#include <planecast/report/options.hpp>

namespace planecast::report {
namespace {

// What `f` throws: an Error{Usage}'s message, "(no error)" or "(code N)" for another code
std::string usage_error(const std::function<void()>& f) {
    std::string what = "(no error)";
    try {
        f();
    } catch (const Error& e) {
        what = e.code() == Errc::Usage ? e.what() : "(code " + std::to_string(int(e.code())) + ")";
    }
    return what;
}

TEST(ReportOptions, RegionIsOneOfThree) {
    EXPECT_EQ(region_option("auto"), Region::Auto);
    EXPECT_EQ(region_option("head"), Region::Head);
    EXPECT_EQ(region_option("heart"), Region::Heart);
    EXPECT_EQ(usage_error([] { region_option("chest"); }),
              "--region: \"chest\" (head, heart or auto)");
}

TEST(ReportOptions, BenchStepsArePositiveNumbers) {
    EXPECT_EQ(parse_bench_steps("1,0.5,0.25"), (std::vector<double>{1.0, 0.5, 0.25}));
    EXPECT_EQ(parse_bench_steps("2e-1"), (std::vector<double>{0.2}));
    for (const char* bad : {"0", "-1", "inf", "nan", "0.5mm", ""})
        EXPECT_EQ(usage_error([&] { parse_bench_steps(std::string("1,") + bad + ",2"); }),
                  std::string("--bench-steps: \"") + bad + "\" is not a positive number")
            << bad;
    EXPECT_EQ(check_bench_steps({1.0, 0.5}), (std::vector<double>{1.0, 0.5}));
    EXPECT_EQ(usage_error([] { check_bench_steps({0.0}); }),
              "--bench-steps: \"0.000000\" is not a positive number");
    EXPECT_EQ(usage_error([] { check_bench_steps({std::numeric_limits<double>::quiet_NaN()}); }),
              "--bench-steps: \"nan\" is not a positive number");
}

TEST(ReportOptions, SummaryNamesKeyFilesAndTimings) {
    ReportResult r;
    r.key = "PC-0123456789";
    r.region = Region::Heart;
    r.region_explanation = "BodyPartExamined \"CHEST\"";
    r.outputs = {"report.html", "report.json"};
    r.timings = {{"scan", 0.5}, {"render", 12.25}};
    EXPECT_EQ(summary_text(r, "out", "dcm"),
              "study PC-0123456789: region heart (BodyPartExamined \"CHEST\")\n"
              "out: 2 files\n"
              "  scan                    0.500 s\n"
              "  render                 12.250 s\n");
    r.dicom_outputs = {"a.dcm"};
    r.timings.clear();
    EXPECT_EQ(summary_text(r, "out", "dcm"),
              "study PC-0123456789: region heart (BodyPartExamined \"CHEST\")\n"
              "out: 2 files; dcm: 1 DICOM files\n");
}

}  // namespace
}  // namespace planecast::report
