// SPDX-License-Identifier: Apache-2.0 — the resume rule (which tasks run again after a file
// changed, a crash, a kill, a cancellation, an input failure) and the summary of a folder of
// status.json + report.json files (report.json sidecars written by planecast-report:
// fixtures/report-json), without any daemon.
#include <fstream>
#include <iterator>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <planecast/cohort/cohort.hpp>

namespace planecast::cohort {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
    const fs::path d = fs::path(PLANECAST_BINARY_DIR) / "test-data" / "cohort-unit" / name;
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

Task task(int index, const std::string& key, const std::string& content_key) {
    Task t;
    t.index = index;
    t.key = key;
    t.content_key = content_key;
    t.files = {fs::path("/data") / key / "1.dcm", fs::path("/data") / key / "2.dcm"};
    t.folders = {fs::path("/data") / key};
    t.modalities = "CT";
    return t;
}

// What run_task leaves: status.json (its format) and, unless `report` is empty, the report's
// report.html and the report.json sidecar given
void finished(const fs::path& out, const Task& t, int exit_code, const std::string& content_key,
              const std::string& report_json = "head-ok.json") {
    const fs::path dir = out / "studies" / t.key;
    fs::create_directories(dir);
    nlohmann::ordered_json j{{"format", "planecast-cohort-status/1"},
                             {"key", t.key},
                             {"content_key", content_key},
                             {"exit_code", exit_code},
                             {"error", exit_code == 0 ? "" : "failed"},
                             {"seconds", 1.5},
                             {"engine", "local"}};
    std::ofstream(dir / "status.json") << j.dump(2) << "\n";
    if (report_json.empty()) return;
    fs::create_directories(dir / "report");
    std::ofstream(dir / "report" / "report.html") << "<html></html>";
    fs::copy_file(fs::path(PLANECAST_SOURCE_DIR) / "libs" / "cohort" / "test" / "fixtures" /
                      "report-json" / report_json,
                  dir / "report" / "report.json", fs::copy_options::overwrite_existing);
}

TEST(CohortResume, WhichTasksRunAgain) {
    const fs::path out = fresh_dir("resume");
    const Task t = task(0, "PC-000000000001", "k1");
    // Never ran, or cancelled (scancel leaves no status): runs
    EXPECT_TRUE(needs_run(out, t, false));
    // Done with the same inputs: skipped, even with --retry-failed
    finished(out, t, 0, "k1");
    EXPECT_FALSE(needs_run(out, t, false));
    EXPECT_FALSE(needs_run(out, t, true));
    // A file changed since (another content key): runs
    finished(out, t, 0, "k0");
    EXPECT_TRUE(needs_run(out, t, false));
    // The input failed (exit 2..8): a result; runs only with --retry-failed or new inputs
    for (const int code : {2, 3, 4, 5, 6, 7, 8}) {
        finished(out, t, code, "k1", "no-image.json");
        EXPECT_FALSE(needs_run(out, t, false)) << code;
        EXPECT_TRUE(needs_run(out, t, true)) << code;
    }
    // A crash (exit 70, an internal error) or a kill (-1: a signal): runs again
    for (const int code : {70, -1, 1, 134}) {
        finished(out, t, code, "k1");
        EXPECT_TRUE(needs_run(out, t, false)) << code;
    }
    // A status but no report (killed between the two): runs
    fs::remove_all(out / "studies" / t.key);
    finished(out, t, 0, "k1", "");
    EXPECT_TRUE(needs_run(out, t, false));
    // An unreadable status (cut short): runs
    std::ofstream(out / "studies" / t.key / "status.json") << "{\"key\": ";
    EXPECT_TRUE(needs_run(out, t, false));
}

TEST(CohortSummary, FromAFolderOfStatusAndReportJson) {
    const fs::path out = fresh_dir("summary");
    Plan plan;
    plan.inputs = {"/data"};
    plan.report_args = {"--size", "32"};
    plan.tasks = {task(0, "PC-00000000000a", "ka"), task(1, "PC-00000000000b", "kb"),
                  task(2, "PC-00000000000c", "kc"), task(3, "PC-00000000000d", "kd")};
    write_plan(plan, out);
    finished(out, plan.tasks[0], 0, "ka");                   // ok
    finished(out, plan.tasks[1], 4, "kb", "no-image.json");  // its input failed
    finished(out, plan.tasks[2], 0, "kc-old");               // changed since: pending
    // tasks[3]: never ran (pending)
    const SummaryResult s = write_summary(out);
    EXPECT_EQ(s.studies, 4);
    EXPECT_EQ(s.ok, 1);
    EXPECT_EQ(s.failed, 1);
    EXPECT_EQ(s.pending, 2);
    const auto j = nlohmann::json::parse(slurp(out / "cohort.json"));
    EXPECT_EQ(j["ok"], 1);
    EXPECT_EQ(j["failed"], 1);
    EXPECT_EQ(j["pending"], 2);
    // The rows carry the report.json values: region, slices, the render error
    const std::string csv = slurp(out / "cohort.csv");
    std::istringstream lines(csv);
    std::string header, row;
    std::getline(lines, header);
    std::vector<std::string> rows;
    while (std::getline(lines, row)) rows.push_back(row);
    ASSERT_EQ(rows.size(), 4u) << csv;
    EXPECT_EQ(rows[0].rfind("PC-00000000000a,ok,", 0), 0u) << rows[0];
    EXPECT_NE(rows[0].find(",head,"), std::string::npos) << rows[0];
    EXPECT_NE(rows[0].find(",60,"), std::string::npos) << rows[0];          // slices
    EXPECT_NE(rows[0].find(",0.00458624,"), std::string::npos) << rows[0];  // RMSE
    EXPECT_EQ(rows[1].rfind("PC-00000000000b,failed,4,", 0), 0u) << rows[1];
    EXPECT_EQ(rows[2].rfind("PC-00000000000c,changed,", 0), 0u) << rows[2];
    EXPECT_EQ(rows[3].rfind("PC-00000000000d,pending,", 0), 0u) << rows[3];
    // No input path in the de-identified outputs
    for (const char* f : {"cohort.csv", "cohort.html", "cohort.json"})
        EXPECT_EQ(slurp(out / f).find("/data"), std::string::npos) << f;
}

}  // namespace
}  // namespace planecast::cohort
