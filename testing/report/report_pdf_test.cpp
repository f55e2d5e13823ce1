// SPDX-License-Identifier: Apache-2.0 — testing/report/report_pdf_test.cpp: planecast-report
// --pdf (issue 25): into folders named with quotes, $(…), backticks, ';', spaces, a leading '-'
// and non-ASCII letters the PDF is written and nothing else runs (each name plants a marker
// command); a failing Chromium is described (how it ended, its log's last line); a failure
// report leaves no empty scenes/ folder.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <planecast/core/process.hpp>
#include <planecast/dicom/write.hpp>
#include <planecast/phantom/scene.hpp>
#include <planecast/testing/process.hpp>

namespace fs = std::filesystem;

namespace {

const fs::path kBin = fs::path(PLANECAST_BINARY_DIR) / "bin";
const fs::path kScenes = fs::path(PLANECAST_SOURCE_DIR) / "data-synthetic" / "scenes";
constexpr auto& slurp = planecast::testing::bytes_of;

fs::path fresh_dir(const std::string& name) {
    const fs::path d = fs::path(PLANECAST_BINARY_DIR) / "testing-report-pdf" / name;
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

// A small head phantom study (60 files) in DIR/study
fs::path write_study(const fs::path& dir) {
    const auto scene = planecast::phantom::parse_scene(slurp(kScenes / "head-small.json"),
                                                       "head-small", "head-small");
    const fs::path study = dir / "study";
    fs::create_directories(study);
    planecast::dicom::write_study(scene, study, 0);
    return study;
}

// planecast-report STUDY --out OUT ARGS… (small and fast), run in `cwd` (where a planted
// `touch MARKER` would land); the exit code, stdout+stderr in `log`
int report(const fs::path& study, const fs::path& out, const std::vector<std::string>& args,
           const fs::path& cwd, const fs::path& log) {
    planecast::core::ProcessSpec spec;
    spec.argv = {(kBin / "planecast-report").string(),
                 study.string(),
                 "--out",
                 out.string(),
                 "--size",
                 "32",
                 "--planes",
                 "2",
                 "--no-bench"};
    spec.argv.insert(spec.argv.end(), args.begin(), args.end());
    spec.cwd = cwd;
    spec.stdout_file = log;
    spec.time_limit_seconds = 300;
    const planecast::core::ProcessResult r = planecast::core::run_process(spec);
    return r.signal == 0 ? r.exit_code : -1;
}

// Every file or folder whose name starts with MARKER under `dir`
std::vector<fs::path> markers(const fs::path& dir) {
    std::vector<fs::path> found;
    for (const auto& e : fs::recursive_directory_iterator(dir))
        if (e.path().filename().string().rfind("MARKER", 0) == 0) found.push_back(e.path());
    return found;
}

}  // namespace

TEST(ReportPdf, HostileFolderNamesGetThePdfAndRunNothingElse) {
    if (!planecast::testing::have("chromium")) GTEST_SKIP() << "chromium is not installed";
    const fs::path w = fresh_dir("hostile");
    const fs::path study = write_study(w);
    // Three reports (Chromium takes seconds each): every hazard in at least one name, the
    // single-quote breakout of issue 25 alone so that nothing before it can mask it
    const std::vector<std::string> names{
        "x';touch MARKER1;'y",
        // an apostrophe, a double quote, command substitution, backticks, spaces, nested
        "O'Brien \"q\" $(touch MARKER2) `touch MARKER3`/rep",
        // a leading '-', non-ASCII letters, a command separator, background, URL characters
        // ('?' is left out: OpenImageIO 2.4 refuses to read a file whose path holds one,
        // "malformed filename")
        "-Ünïcødé Åsa;touch MARKER4 & x #%",
    };
    for (std::size_t i = 0; i < names.size(); ++i) {
        const fs::path out = w / names[i];
        fs::create_directories(out.parent_path());
        const fs::path log = w / ("log-" + std::to_string(i) + ".txt");
        ASSERT_EQ(report(study, out, {"--pdf"}, w, log), 0) << names[i] << ": " << slurp(log);
        const std::string pdf = slurp(out / "report.pdf");
        EXPECT_GT(pdf.size(), 1000u) << names[i];
        EXPECT_EQ(pdf.substr(0, 5), "%PDF-") << names[i];
    }
    // No marker anywhere: in the working folder, beside the outputs, in the test's folder
    EXPECT_TRUE(markers(w).empty()) << markers(w).front();
    EXPECT_TRUE(markers(fs::current_path()).empty());
    for (const char* m : {"MARKER1", "MARKER2", "MARKER3", "MARKER4"})
        EXPECT_FALSE(fs::exists(fs::temp_directory_path() / m)) << m;
}

TEST(ReportPdf, AFailingChromiumIsDescribedWithHowItEndedAndItsLog) {
    const fs::path w = fresh_dir("failing");
    const fs::path study = write_study(w);
    // A real program that fails as Chromium can: a log line, then exit 21
    const fs::path fails = w / "chromium-that-fails";
    std::ofstream(fails) << "#!/bin/sh\n"
                            "[ \"$1\" = --version ] && { echo 'Chromium 0 failing'; exit 0; }\n"
                            "echo 'starting'\n"
                            "echo '[0101/000000:ERROR:headless_shell.cc] Abnormal exit' >&2\n"
                            "exit 21\n";
    fs::permissions(fails, fs::perms::owner_all);
    ASSERT_EQ(report(study, w / "out1", {"--pdf", "--chromium", fails.string()}, w, w / "l1.txt"),
              6);
    const std::string l1 = slurp(w / "l1.txt");
    EXPECT_NE(l1.find("headless Chromium failed (exit status 21; its log ends: "
                      "[0101/000000:ERROR:headless_shell.cc] Abnormal exit)"),
              std::string::npos)
        << l1;
    // Exit 0 with no PDF is not "status 0": it says that no PDF was written
    ASSERT_EQ(report(study, w / "out2", {"--pdf", "--chromium", "true"}, w, w / "l2.txt"), 6);
    const std::string l2 = slurp(w / "l2.txt");
    EXPECT_NE(l2.find("headless Chromium failed (exit status 0 but no PDF written; its log is "
                      "empty)"),
              std::string::npos)
        << l2;
    // Ended by a signal: the signal is named
    const fs::path crashes = w / "chromium-that-crashes";
    std::ofstream(crashes) << "#!/bin/sh\n[ \"$1\" = --version ] && exit 0\nkill -SEGV $$\n";
    fs::permissions(crashes, fs::perms::owner_all);
    ASSERT_EQ(report(study, w / "out3", {"--pdf", "--chromium", crashes.string()}, w, w / "l3.txt"),
              6);
    EXPECT_NE(slurp(w / "l3.txt").find("killed by signal 11"), std::string::npos)
        << slurp(w / "l3.txt");
    // A Chromium that is not there: refused before any work, naming it
    ASSERT_EQ(report(study, w / "out4", {"--pdf", "--chromium", "planecast-no-chromium"}, w,
                     w / "l4.txt"),
              5);
    EXPECT_NE(slurp(w / "l4.txt").find("planecast-no-chromium: not found"), std::string::npos);
    EXPECT_FALSE(fs::exists(w / "out4"));
}

TEST(ReportPdf, AFailureReportLeavesNoEmptyScenesFolder) {
    const fs::path w = fresh_dir("failure");
    fs::create_directories(w / "noimage");
    std::ofstream(w / "noimage" / "notes.txt") << "not DICOM\n";
    ASSERT_EQ(report(w / "noimage", w / "out", {}, w, w / "log.txt"), 4) << slurp(w / "log.txt");
    EXPECT_TRUE(fs::exists(w / "out" / "report.html"));
    EXPECT_FALSE(fs::exists(w / "out" / "scenes")) << "an empty scenes/ folder was left";
    EXPECT_FALSE(fs::exists(w / "out" / "images"));
}
