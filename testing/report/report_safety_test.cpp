// SPDX-License-Identifier: Apache-2.0 — testing/report/report_safety_test.cpp: planecast-report
// output folders and flags (issue 19): an output that is, contains or lies inside the input or
// the other output is refused and nothing is deleted; a stranger's folder only with --force and
// its files kept; an interrupted report leaves no temporary and stale ones are swept; every
// flag checked before any work; an MR series is reported as MR.
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <planecast/dicom/write.hpp>
#include <planecast/phantom/scene.hpp>
#include <planecast/testing/process.hpp>

extern char** environ;

namespace fs = std::filesystem;

namespace {

const fs::path kBin = fs::path(PLANECAST_BINARY_DIR) / "bin";
const fs::path kScenes = fs::path(PLANECAST_SOURCE_DIR) / "data-synthetic" / "scenes";

using planecast::testing::run;
constexpr auto& slurp = planecast::testing::bytes_of;

fs::path fresh_dir(const std::string& name) {
    const fs::path d = fs::path(PLANECAST_BINARY_DIR) / "testing-report-safety" / name;
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

// A fresh folder `name` holding a small head phantom study (60 files) in study/; returns the
// study folder (the fresh one is its parent)
fs::path fresh_study(const std::string& name) {
    const fs::path study = fresh_dir(name) / "study";
    const auto scene = planecast::phantom::parse_scene(slurp(kScenes / "head-small.json"),
                                                       "head-small", "head-small");
    fs::create_directories(study);
    planecast::dicom::write_study(scene, study, 0);
    return study;
}

const std::string kFast = " --size 32 --bench-size 16 --bench-steps 1 --bench-repeat 1";

std::string report(const fs::path& study, const std::string& args) {
    return (kBin / "planecast-report").string() + " '" + study.string() + "' " + args + kFast;
}

std::size_t count_files(const fs::path& dir) {
    std::size_t n = 0;
    for (const auto& e : fs::recursive_directory_iterator(dir)) n += e.is_regular_file();
    return n;
}

bool has_temporary(const fs::path& dir) {
    for (const auto& e : fs::directory_iterator(dir))
        if (e.path().filename().string().find(".tmp-") != std::string::npos) return true;
    return false;
}

// The pid of a process that has ended (forked, exited, reaped)
pid_t dead_pid() {
    const pid_t p = ::fork();
    if (p == 0) ::_exit(0);
    int st = 0;
    ::waitpid(p, &st, 0);
    return p;
}

}  // namespace

TEST(ReportOutputFolder, OutputIsContainsOrInsideAnInputOrTheOtherOutputIsRefused) {
    const fs::path study = fresh_study("overlap");
    const fs::path w = study.parent_path();
    std::ofstream(w / "notes.txt") << "my notes\n";
    ASSERT_EQ(count_files(study), 60u);

    // --out naming the folder that holds the study: refused, nothing deleted
    EXPECT_EQ(run(report(study, "--out '" + w.string() + "'"), w / ".." / "log1.txt"), 2);
    const std::string log1 = slurp(w / ".." / "log1.txt");
    EXPECT_NE(log1.find("--out"), std::string::npos) << log1;
    EXPECT_NE(log1.find("contains the input folder"), std::string::npos) << log1;
    EXPECT_EQ(count_files(study), 60u);
    EXPECT_EQ(slurp(w / "notes.txt"), "my notes\n");
    // --out inside the input, --out = input, --dicom-out = input
    EXPECT_EQ(run(report(study, "--out '" + (study / "rep").string() + "'"), w / ".." / "l2.txt"),
              2);
    EXPECT_NE(slurp(w / ".." / "l2.txt").find("lies inside the input"), std::string::npos);
    EXPECT_EQ(run(report(study, "--out '" + study.string() + "/'"), w / ".." / "l3.txt"), 2);
    EXPECT_EQ(run(report(study,
                         "--out '" + (w / "r").string() + "' --dicom-out '" + study.string() + "'"),
                  w / ".." / "l4.txt"),
              2);
    EXPECT_NE(slurp(w / ".." / "l4.txt").find("--dicom-out"), std::string::npos);
    EXPECT_EQ(count_files(study), 60u);
    EXPECT_FALSE(fs::exists(study / "rep"));
    EXPECT_FALSE(fs::exists(w / "r"));
    // --out X --dicom-out X: refused, nothing written
    const fs::path x = w / "x";
    EXPECT_EQ(run(report(study, "--out '" + x.string() + "' --dicom-out '" + x.string() + "'"),
                  w / ".." / "l5.txt"),
              2);
    EXPECT_NE(slurp(w / ".." / "l5.txt").find("is the --out folder"), std::string::npos);
    EXPECT_FALSE(fs::exists(x));
    // Through a symlink to the input folder: the same refusal
    fs::create_symlink(study, w / "link");
    EXPECT_EQ(run(report(study, "--out '" + (w / "link").string() + "'"), w / ".." / "l6.txt"), 2);
    EXPECT_EQ(count_files(study), 60u);
    EXPECT_FALSE(has_temporary(w));
}

TEST(ReportOutputFolder, NonEmptyFolderNeedsForceAndItsOtherFilesAreKept) {
    const fs::path study = fresh_study("nonempty");
    const fs::path w = study.parent_path();
    const fs::path other = w / "other";
    fs::create_directories(other / "images");
    std::ofstream(other / "notes.txt") << "keep me\n";
    std::ofstream(other / "images" / "mine.png") << "not a report image\n";
    EXPECT_EQ(run(report(study, "--out '" + other.string() + "' --no-bench"), w / "l1.txt"), 6);
    const std::string log1 = slurp(w / "l1.txt");
    EXPECT_NE(log1.find("not a previous planecast-report report (use --force"), std::string::npos)
        << log1;
    EXPECT_EQ(count_files(other), 2u);
    EXPECT_FALSE(fs::exists(other / "report.html"));
    // --force: written into it, the other files stay
    ASSERT_EQ(run(report(study, "--out '" + other.string() + "' --no-bench --force"), w / "l2.txt"),
              0)
        << slurp(w / "l2.txt");
    EXPECT_TRUE(fs::exists(other / "report.html"));
    EXPECT_TRUE(fs::exists(other / "images" / "render-plane.png"));
    EXPECT_EQ(slurp(other / "notes.txt"), "keep me\n");
    EXPECT_EQ(slurp(other / "images" / "mine.png"), "not a report image\n");

    // A previous report of the same kind is replaced without --force: the new one only
    const fs::path rep = w / "rep";
    ASSERT_EQ(run(report(study, "--out '" + rep.string() + "'"), w / "l3.txt"), 0)
        << slurp(w / "l3.txt");
    ASSERT_TRUE(fs::exists(rep / "images" / "bench-error-vs-time.png") ||
                !fs::exists(rep / "scenes" / "bench.json"));
    ASSERT_EQ(run(report(study, "--out '" + rep.string() + "' --no-bench"), w / "l4.txt"), 0)
        << slurp(w / "l4.txt");
    EXPECT_FALSE(fs::exists(rep / "scenes" / "bench.json"));  // the old report's, gone
    EXPECT_TRUE(fs::exists(rep / "report.html"));
    // ... but a report folder someone added a file to is no longer only a report
    std::ofstream(rep / "added.txt") << "mine\n";
    EXPECT_EQ(run(report(study, "--out '" + rep.string() + "' --no-bench"), w / "l5.txt"), 6);
    EXPECT_EQ(slurp(rep / "added.txt"), "mine\n");
    EXPECT_FALSE(has_temporary(w));
}

TEST(ReportOutputFolder, InterruptedReportLeavesNoTemporaryAndStaleOnesAreSwept) {
    const fs::path study = fresh_study("interrupt");
    const fs::path w = study.parent_path();
    const fs::path out = w / "out";
    // A report big enough to be caught at work, ended by SIGTERM once its temporary exists
    const std::string exe = (kBin / "planecast-report").string();
    std::vector<std::string> args{
        exe,  study.string(),  "--out",      out.string(), "--size", "256", "--bench-size",
        "96", "--bench-steps", "1,0.5,0.25", "--threads",  "1"};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    ASSERT_EQ(::posix_spawn(&pid, exe.c_str(), nullptr, nullptr, argv.data(), environ), 0);
    bool seen = false;
    for (int i = 0; i < 600 && !seen; ++i) {  // at most 60 s
        seen = has_temporary(w);
        if (!seen) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    ASSERT_TRUE(seen) << "the report's temporary folder never appeared";
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    ::kill(pid, SIGTERM);
    int st = 0;
    ASSERT_EQ(::waitpid(pid, &st, 0), pid);
    EXPECT_TRUE(WIFSIGNALED(st) && WTERMSIG(st) == SIGTERM) << "status " << st;
    EXPECT_FALSE(has_temporary(w)) << "a temporary was left after SIGTERM";
    EXPECT_FALSE(fs::exists(out));
    const std::string scratch_prefix = "planecast-report-" + std::to_string(pid) + "-";
    for (const auto& e : fs::directory_iterator(fs::temp_directory_path()))
        EXPECT_NE(e.path().filename().string().rfind(scratch_prefix, 0), 0u) << e.path();

    // Temporaries a dead run left (what SIGKILL leaves): swept by the next run when they hold
    // only report files; a folder of that name holding something else is not touched
    const std::string dead = std::to_string(dead_pid());
    const fs::path stale = w / std::string(".out.tmp-").append(dead).append("-0"),
                   foreign = w / std::string(".out.tmp-").append(dead).append("-1");
    fs::create_directories(stale / "images");
    std::ofstream(stale / "report.html") << "<html>partial</html>";
    std::ofstream(stale / "images" / "render-plane.png") << "png";
    fs::create_directories(foreign);
    std::ofstream(foreign / "thesis.docx") << "not a report file";
    const fs::path stale_scratch =
        fs::temp_directory_path() / ("planecast-report-" + dead + "-abcdef");
    fs::create_directories(stale_scratch);
    std::ofstream(stale_scratch / "volume.nrrd") << "x";
    ASSERT_EQ(run(report(study, "--out '" + out.string() + "' --no-bench"), w / "l1.txt"), 0)
        << slurp(w / "l1.txt");
    EXPECT_FALSE(fs::exists(stale));
    EXPECT_FALSE(fs::exists(stale_scratch));
    EXPECT_TRUE(fs::exists(foreign / "thesis.docx"));
    fs::remove_all(foreign);
}

TEST(ReportFlags, BadFlagsAreRefusedBeforeAnyWorkNamingTheFlagGiven) {
    const fs::path study = fresh_study("flags");
    const fs::path w = study.parent_path();
    const std::string exe = (kBin / "planecast-report").string() + " '" + study.string() + "'";
    struct Case {
        std::string args, flag;
    };
    const std::vector<Case> cases{
        {"--bench-repeat 0", "--bench-repeat"},    {"--threads -2", "--threads"},
        {"--threads 5000", "--threads"},           {"--series -3", "--series"},
        {"--bench-steps 0.0001", "--bench-steps"},
    };
    int i = 0;
    for (const auto& c : cases) {
        const fs::path out = w / std::string("out").append(std::to_string(i));
        const fs::path log = w / std::string("log").append(std::to_string(i));
        ++i;
        EXPECT_EQ(
            run(exe + " --out '" + out.string() + "' --size 32 --bench-size 16 " + c.args, log), 2)
            << c.args;
        const std::string text = slurp(log);
        EXPECT_NE(text.find(c.flag), std::string::npos) << c.args << ": " << text;
        EXPECT_EQ(text.find("--repeat "), std::string::npos) << text;        // a flag not given
        EXPECT_EQ(text.find("planecast-bench"), std::string::npos) << text;  // no work started
        EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
        EXPECT_FALSE(fs::exists(out)) << c.args << ": a report folder was written";
    }
    EXPECT_FALSE(has_temporary(w));
}

TEST(ReportModality, MrOnlyFolderIsReportedAsMrWithoutHuPresets) {
    const fs::path mr =
        fs::path(PLANECAST_SHARED_DIR) / "dicom" / "mr_siemens_t1_sag_j2k_fragmented";
    if (!fs::is_directory(mr)) GTEST_SKIP() << mr << " is absent";
    const fs::path w = fresh_dir("mr");
    ASSERT_EQ(run(report(mr, "--out '" + (w / "out").string() + "'"), w / "log.txt"), 0)
        << slurp(w / "log.txt");
    const std::string html = slurp(w / "out" / "report.html");
    EXPECT_NE(html.find("Modality MR: the values are not Hounsfield units"), std::string::npos);
    for (const char* ct : {"CT-Bone", "CT-Cardiac", "HU)", "brain — axial", "cardiac — axial"})
        EXPECT_EQ(html.find(ct), std::string::npos) << ct;
    for (const char* view : {"axial", "coronal", "sagittal"})
        EXPECT_TRUE(fs::exists(w / "out" / "images" /
                               (std::string("window-percentile-1-99-") + view + ".png")))
            << view;
    EXPECT_FALSE(fs::exists(w / "out" / "images" / "window-brain-axial.png"));
    // The montages say which view they show (issue 25 point 2)
    EXPECT_NE(html.find("axial view: true LPS planes of the volume resampled to LPS"),
              std::string::npos);
    const std::string scene = slurp(w / "out" / "scenes" / "render-trilinear.json");
    EXPECT_NE(scene.find("\"intensity-ramp\""), std::string::npos) << scene;
    EXPECT_NE(html.find("percentile"), std::string::npos);
}
