// SPDX-License-Identifier: Apache-2.0 — testing/cohort/cohort_e2e_test.cpp: planecast-cohort
// with the local engine end to end (issue 16, acceptance 1 and 3): plan finds the studies, run
// reports every good one and lists the bad ones with their reason, a second run does nothing,
// touching one study reruns only it; cohort.html loads in headless Chromium; no canary PHI.
#include <chrono>
#include <regex>
#include <set>

#include "cohort_fixture.hpp"

using namespace cohort_test;
using nlohmann::json;

namespace {

fs::file_time_type mtime(const fs::path& p) { return fs::last_write_time(p); }

// Loads cohort.html in headless Chromium with every host unresolvable; a screenshot beside it
void check_in_chromium(const fs::path& out, const fs::path& dir) {
    const std::string html = slurp(out / "cohort.html");
    EXPECT_EQ(html.find("<script"), std::string::npos);
    EXPECT_EQ(html.find("src="), std::string::npos);  // nothing to fetch: plots are inline SVG
    EXPECT_EQ(html.find("https://"), std::string::npos);
    if (!have("chromium")) GTEST_SKIP() << "chromium is not installed: load check skipped";
    ASSERT_EQ(run(planecast::testing::offline_chromium(3000) + "--dump-dom " +
                      planecast::testing::file_url(out / "cohort.html") + " 2> " +
                      planecast::testing::q(dir / "chromium-dom.err"),
                  dir / "chromium-dom.html"),
              0);
    const std::string dom = slurp(dir / "chromium-dom.html");
    EXPECT_NE(dom.find("Cohort summary"), std::string::npos);
    EXPECT_EQ(slurp(dir / "chromium-dom.err").find("net::ERR_"), std::string::npos);
    planecast::testing::expect_screenshot(3000, out / "cohort.html", "1400,1400",
                                          dir / "screenshot.png", dir / "chromium-shot.log");
}

}  // namespace

TEST(CohortLocal, PlanRunResumeTouchSummaryAndNoPhi) {
    const fs::path dir = fresh_dir("local");
    const fs::path root = dir / "root", out = dir / "out";
    const auto studies = make_cohort(root);

    // Plan: one task per StudyInstanceUID; the stray text file is ignored
    ASSERT_EQ(run(kCohort + " plan '" + root.string() + "' --out '" + out.string() +
                      "' --report-args '" + kReportArgs + "'",
                  dir / "plan.log"),
              0)
        << slurp(dir / "plan.log");
    EXPECT_NE(slurp(dir / "plan.log").find("plan: 14 studies, 1 files ignored"), std::string::npos)
        << slurp(dir / "plan.log");
    const json plan = json::parse(slurp(out / "plan.json"));
    ASSERT_EQ(plan["tasks"].size(), studies.size());
    std::set<int> seen;
    for (const auto& s : studies) {
        const int t = task_of(plan, s.files.front());
        ASSERT_GE(t, 0) << s.name;
        EXPECT_TRUE(seen.insert(t).second) << s.name << " shares a task";
        EXPECT_EQ(plan["tasks"][t]["files"].size(), s.files.size()) << s.name;
        for (const auto& f : s.files) EXPECT_EQ(task_of(plan, f), t) << s.name << ": " << f;
        const std::size_t folders = s.name == "split" ? 2 : 1;
        EXPECT_EQ(plan["tasks"][t]["folders"].size(), folders) << s.name;
    }
    ASSERT_EQ(plan["ignored"].size(), 1u);
    EXPECT_NE(plan["ignored"][0]["file"].get<std::string>().find("README.txt"), std::string::npos);
    const std::string plan_csv = slurp(out / "plan.csv");
    EXPECT_EQ(std::count(plan_csv.begin(), plan_csv.end(), '\n'), 15);

    // Run: every good study reported, the corrupt and the non-image one failed with a reason;
    // exit 1 says "the run worked, some studies failed"
    ASSERT_EQ(
        run(kCohort + " run '" + out.string() + "' --engine local --jobs 2", dir / "run1.log"), 1)
        << slurp(dir / "run1.log");
    EXPECT_NE(slurp(dir / "run1.log").find("run: 14 tasks, 0 skipped, 14 ran: 12 ok, 2 failed"),
              std::string::npos)
        << slurp(dir / "run1.log");
    std::map<std::string, std::string> key;
    for (const auto& s : studies) key[s.name] = key_of(plan, s);
    for (const auto& s : studies) {
        const json st = json::parse(slurp(out / "studies" / key[s.name] / "status.json"));
        EXPECT_EQ(st["exit_code"].get<int>() == 0, s.good) << s.name << ": " << st.dump();
        EXPECT_TRUE(fs::exists(out / "studies" / key[s.name] / "report" / "report.html")) << s.name;
        if (s.good) {
            EXPECT_EQ(st["error"], "") << s.name;
        }
    }
    const json corrupt = json::parse(slurp(out / "studies" / key["corrupt"] / "status.json"));
    EXPECT_EQ(corrupt["exit_code"], 4) << corrupt.dump();
    const std::string reason = corrupt["error"].get<std::string>();
    EXPECT_NE(reason.find("planecast-report: "), std::string::npos) << reason;
    EXPECT_EQ(reason.find('\n'), std::string::npos) << reason;
    EXPECT_EQ(reason.find(root.string()), std::string::npos) << reason;  // no input path
    const json nonimage = json::parse(slurp(out / "studies" / key["non-image"] / "status.json"));
    EXPECT_EQ(nonimage["exit_code"], 4) << nonimage.dump();
    EXPECT_NE(nonimage["error"].get<std::string>().find("no usable image series"),
              std::string::npos)
        << nonimage.dump();

    // Summary rows: the failure reason, the tilt, the gap and the split study's two folders
    const json summary = json::parse(slurp(out / "cohort.json"));
    EXPECT_EQ(summary["studies"], 14);
    EXPECT_EQ(summary["ok"], 12);
    EXPECT_EQ(summary["failed"], 2);
    std::map<std::string, json> rows;
    for (const auto& r : summary["rows"]) rows[r["key"].get<std::string>()] = r;
    EXPECT_EQ(rows[key["corrupt"]]["status"], "failed");
    EXPECT_EQ(rows[key["corrupt"]]["error"], reason);
    EXPECT_NEAR(rows[key["s02"]]["tilt_deg"].get<double>(), 15.0, 0.1);
    EXPECT_NEAR(rows[key["s01"]]["tilt_deg"].get<double>(), 0.0, 1e-6);
    EXPECT_GE(rows[key["s03"]]["gaps"].get<int>(), 1);
    EXPECT_TRUE(rows[key["s04"]]["irregular"].get<bool>());
    EXPECT_EQ(rows[key["split"]]["folders"], 2);
    EXPECT_EQ(rows[key["s01"]]["slices"], 10);
    EXPECT_EQ(rows[key["s01"]]["region"], "head");
    EXPECT_TRUE(rows[key["s01"]]["rmse_plane_vs_trilinear"].is_number());
    // The QC columns (issue 30): the phantom head is CT, so its dose/quality/calcium are there
    ASSERT_TRUE(rows[key["s01"]]["qc"].is_object());
    EXPECT_EQ(rows[key["s01"]]["qc"]["calcium"], "not scored");
    EXPECT_EQ(rows[key["corrupt"]]["qc"]["calcium"], "");
    const std::string csv = slurp(out / "cohort.csv");
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 15);
    const std::string html = slurp(out / "cohort.html");
    EXPECT_NE(html.find("<a href=\"studies/" + key["s01"] + "/report/report.html\">"),
              std::string::npos);
    EXPECT_EQ(html.find(root.string()), std::string::npos);  // no input path in the page

    // A second run does nothing (no task, no status rewritten)
    std::map<std::string, fs::file_time_type> before;
    for (const auto& s : studies)
        before[s.name] = mtime(out / "studies" / key[s.name] / "status.json");
    ASSERT_EQ(run(kCohort + " run '" + out.string() + "' --jobs 2", dir / "run2.log"), 1);
    EXPECT_NE(slurp(dir / "run2.log").find("run: 14 tasks, 14 skipped, 0 ran"), std::string::npos)
        << slurp(dir / "run2.log");
    for (const auto& s : studies)
        EXPECT_EQ(mtime(out / "studies" / key[s.name] / "status.json"), before[s.name]) << s.name;

    // Touching one file of one study reruns that study only
    const fs::path touched = studies[3].files[2];
    fs::last_write_time(touched, fs::last_write_time(touched) + std::chrono::seconds(5));
    ASSERT_EQ(run(kCohort + " run '" + out.string() + "' --jobs 2", dir / "run3.log"), 1);
    EXPECT_NE(slurp(dir / "run3.log").find("run: 14 tasks, 13 skipped, 1 ran: 1 ok, 0 failed"),
              std::string::npos)
        << slurp(dir / "run3.log");
    for (const auto& s : studies) {
        const bool rerun = mtime(out / "studies" / key[s.name] / "status.json") != before[s.name];
        EXPECT_EQ(rerun, s.name == studies[3].name) << s.name;
    }

    // No canary anywhere in the outputs or the logs; the page loads with no network
    expect_no_canary(out);
    for (const char* log : {"plan.log", "run1.log", "run2.log", "run3.log"})
        for (const auto& c : kCanaries)
            EXPECT_EQ(slurp(dir / log).find(c), std::string::npos) << c << " in " << log;
    check_in_chromium(out, dir);
}
