// SPDX-License-Identifier: Apache-2.0 — testing/dicom/warning_groups_test.cpp: repeated warnings
// are one line with the count and the range (issue 13 point 7) in planecast-scan, -import and
// -resample, on a real series made unevenly spaced by leaving slices out; the JSON outputs keep
// every instance.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <planecast/testing/process.hpp>
#include <planecast/testing/test_dir.hpp>

namespace {

namespace fs = std::filesystem;
using planecast::testing::Outcome;
using planecast::testing::run;

std::size_t count(const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
    return n;
}

std::size_t lines_with(const std::string& text, const std::string& what) {
    std::istringstream in(text);
    std::size_t n = 0;
    for (std::string line; std::getline(in, line);) n += line.find(what) != std::string::npos;
    return n;
}

nlohmann::json read_json(const fs::path& p) {
    std::ifstream in(p);
    return nlohmann::json::parse(in);
}

class WarningGroups : public ::testing::Test {
protected:
    // The TCIA pancreas subset (3 mm steps, one 6 mm gap after 1-054, MANIFEST) without five
    // more slices: six 6 mm gaps, six missing_slice warnings of one kind
    void SetUp() override {
        const fs::path series =
            fs::path(PLANECAST_SHARED_DIR) / "dicom" / "ct_tcia_pancreas_reversed_missing_slice";
        if (!fs::is_directory(series)) GTEST_SKIP() << "no shared DICOM data at " << series;
        dir = planecast::testing::fresh_test_dir("planecast_warning_groups");
        fs::create_directories(dir / "dicom");
        const std::set<std::string> left_out = {"1-044.dcm", "1-047.dcm", "1-050.dcm", "1-059.dcm",
                                                "1-062.dcm"};
        for (const auto& e : fs::directory_iterator(series))
            if (!left_out.count(e.path().filename().string()))
                fs::copy_file(e.path(), dir / "dicom" / e.path().filename());
    }
    void TearDown() override {
        if (!dir.empty()) fs::remove_all(dir);
    }
    fs::path dir;
};

TEST_F(WarningGroups, ScanListsSixGapsAsOneWarningAndItsJsonKeepsAll) {
    const Outcome table =
        run(std::string(PLANECAST_SCAN_EXE) + " '" + (dir / "dicom").string() + "'");
    ASSERT_EQ(table.code, 0) << table.out;
    EXPECT_EQ(count(table.out, "missing_slice"), 1u) << table.out;
    EXPECT_NE(table.out.find("missing_slice: 6 times, steps of 6 mm, from ("), std::string::npos)
        << table.out;
    const Outcome json =
        run(std::string(PLANECAST_SCAN_EXE) + " --json '" + (dir / "dicom").string() + "'");
    ASSERT_EQ(json.code, 0) << json.out;
    const auto j = nlohmann::json::parse(json.out);
    ASSERT_EQ(j.at("series").size(), 1u);
    std::size_t missing = 0;
    for (const auto& w : j["series"][0].at("warnings")) missing += w.at("kind") == "missing_slice";
    EXPECT_EQ(missing, 6u) << json.out;
}

TEST_F(WarningGroups, ImportAndResamplePrintOneLineForSixGapsTheSidecarsKeepAll) {
    const fs::path stack = dir / "stack.nrrd", side = dir / "stack.json";
    const Outcome imp = run(std::string(PLANECAST_IMPORT_EXE) + " '" + (dir / "dicom").string() +
                            "' --out '" + stack.string() + "' --sidecar '" + side.string() + "'");
    ASSERT_EQ(imp.code, 0) << imp.out;
    EXPECT_EQ(lines_with(imp.out, "missing_slice"), 1u) << imp.out;
    EXPECT_EQ(
        lines_with(imp.out, "planecast-import: warning: missing_slice: 6 times, steps of 6 mm"), 1u)
        << imp.out;
    std::size_t missing = 0;
    const auto sidecar = read_json(side);
    for (const auto& w : sidecar.at("warnings")) missing += w.at("kind") == "missing_slice";
    EXPECT_EQ(missing, 6u);

    const fs::path grid = dir / "grid.nrrd", transform = dir / "grid.json";
    const Outcome res =
        run(std::string(PLANECAST_RESAMPLE_EXE) + " '" + stack.string() + "' --out '" +
            grid.string() + "' --sidecar '" + transform.string() + "' --threads 2");
    ASSERT_EQ(res.code, 0) << res.out;
    EXPECT_EQ(lines_with(res.out, "gap"), 1u) << res.out;
    EXPECT_NE(res.out.find("planecast-resample: warning: 6 gaps of 6 mm between slices "),
              std::string::npos)
        << res.out;
    const auto t = read_json(transform);
    ASSERT_TRUE(t.contains("gaps")) << t.dump();
    EXPECT_EQ(t.at("gaps").size(), 6u);
}

#ifdef PLANECAST_REPORT_EXE
std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

TEST_F(WarningGroups, ReportPageShowsOneItemOneGapRowAndOneResamplingLineReportJsonKeepsAll) {
    const fs::path out = dir / "report";
    const Outcome r = run(std::string(PLANECAST_REPORT_EXE) + " '" + (dir / "dicom").string() +
                          "' --out '" + out.string() + "' --size 64 --no-bench --threads 2");
    ASSERT_EQ(r.code, 0) << r.out;
    const std::string html = slurp(out / "report.html");
    EXPECT_EQ(count(html, "<b>missing_slice</b>"), 1u);
    EXPECT_NE(html.find("6 times, steps of 6 mm, from ("), std::string::npos);
    EXPECT_EQ(count(html, "<tr><th>gap</th>"), 0u);
    EXPECT_EQ(count(html, "<tr><th>gaps</th><td>6 gaps of 6 mm between slices "), 1u);
    EXPECT_EQ(count(html, "<li><b>resampling</b>: 6 gaps of 6 mm between slices "), 1u);
    EXPECT_EQ(count(html, "<li><b>resampling</b>: gap of"), 0u);
    const auto j = read_json(out / "report.json");
    EXPECT_EQ(j.at("warning_counts").at("missing_slice").get<int>(), 6) << j["warning_counts"];
    EXPECT_EQ(j.at("warning_counts").at("Resampling").get<int>(),
              static_cast<int>(
                  std::count_if(j.at("warnings").begin(), j.at("warnings").end(),
                                [](const auto& w) { return w.at("kind") == "Resampling"; })));
    std::size_t gap_lines = 0;
    for (const auto& w : j.at("warnings"))
        gap_lines += w.at("kind") == "Resampling" &&
                     w.at("message").template get<std::string>().rfind("gap of ", 0) == 0;
    EXPECT_EQ(gap_lines, 6u);
    EXPECT_EQ(j.at("acquisition").at("gaps").get<int>(), 6);
}
#endif

}  // namespace
