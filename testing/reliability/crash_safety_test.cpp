// SPDX-License-Identifier: Apache-2.0 — testing/reliability/crash_safety_test.cpp: issue 14
// point 3. SIGKILL at seeded random moments during planecast-import, -resample, -render, -bench
// and -report (20 trials each, small inputs): no partial file under a final name, only
// temporaries left, the bench cache complete, a rerun succeeds with the reference output. Then a
// full disk (a filled tmpfs) and a read-only folder (the tmpfs remounted ro) as the output of
// every app that writes files: exit 6, one line naming the path, nothing left behind.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <random>
#include <set>

#include "crash_safety_fixture.hpp"
#include <nlohmann/json.hpp>
#include <sys/mount.h>

namespace {

using namespace reliability_test;
using nlohmann::json;

constexpr int kTrials = 20;

const fs::path kRoot = fs::path(PLANECAST_BINARY_DIR) / "testing-reliability" / "crash";

struct AppCase {
    std::string name;
    std::function<std::vector<std::string>(const fs::path& work)> argv;
    bool out_is_folder;  ///< the app creates work/out itself (else the test creates it)
    bool exact;          ///< every output equals the reference run's byte for byte
};

// Inputs shared by every case, made once
class CrashSafety : public ::testing::Test {
protected:
    // Inputs per test (ctest runs the tests of this file in parallel): kRoot/TEST/in
    void SetUp() override {
        s_in = kRoot / ::testing::UnitTest::GetInstance()->current_test_info()->name() / "in";
        fresh_dir(s_in);
        write_small_study(s_in / "study");
        write_small_scene(s_in / "scene");
        std::ofstream(s_in / "phantom.json")
            << R"({"phantom": "head", "seed": 3, "geometry": {"extent": [32, 32, 10],
                   "spacing": [7.8125, 7.8125, 12]}})";
        const Outcome imp = run_app(
            {exe("import"), (s_in / "study").string(), "--out", (s_in / "vol.nrrd").string()},
            s_in / "log", s_in / "tmp");
        ASSERT_EQ(imp.status, 0) << imp.err;
    }

    static std::string in(const std::string& rel) { return (s_in / rel).string(); }
    static fs::path s_in;

    static std::vector<AppCase> kill_cases() {
        auto o = [](const fs::path& w, const char* f) { return (w / "out" / f).string(); };
        return {
            {"import",
             [=](const fs::path& w) {
                 return std::vector<std::string>{exe("import"),    in("study"), "--out",
                                                 o(w, "vol.nrrd"), "--threads", "2"};
             },
             false, true},
            {"resample",
             [=](const fs::path& w) {
                 return std::vector<std::string>{exe("resample"), in("vol.nrrd"),
                                                 "--out",         o(w, "res.nii.gz"),
                                                 "--orient",      "lps",
                                                 "--sidecar",     o(w, "res.json"),
                                                 "--threads",     "2"};
             },
             false, true},
            {"render",
             [=](const fs::path& w) {
                 return std::vector<std::string>{exe("render"),
                                                 "--scene",
                                                 in("scene/scene.json"),
                                                 "--out",
                                                 o(w, "r.png"),
                                                 "--threads",
                                                 "2",
                                                 "--size",
                                                 "32x32",
                                                 "--step",
                                                 "2"};
             },
             false, true},
            {"bench",
             [=](const fs::path& w) {
                 return std::vector<std::string>{exe("bench"),
                                                 "--scene",
                                                 in("scene/scene.json"),
                                                 "--out",
                                                 (w / "out").string(),
                                                 "--samplers",
                                                 "trilinear,plane",
                                                 "--steps",
                                                 "8,4",
                                                 "--threads",
                                                 "1",
                                                 "--repeat",
                                                 "1",
                                                 "--reference-divisor",
                                                 "2",
                                                 "--no-plots"};
             },
             true, false},
            {"report",
             [=](const fs::path& w) {
                 return std::vector<std::string>{
                     exe("report"), in("study"), "--out",      (w / "out").string(), "--size", "32",
                     "--planes",    "3",         "--no-bench", "--threads",          "2"};
             },
             true, false},
        };
    }
};
fs::path CrashSafety::s_in;

// A final-named file is complete: equal to the reference, or (for outputs holding timings) a
// whole file of its kind: JSON that parses, HTML with its end tag, CSV with the reference's line
// count, PNG ending in IEND. Returns the problem, empty when complete.
std::string incomplete(const fs::path& file, const fs::path& ref, bool exact) {
    if (!fs::exists(ref)) return "not written by the reference run";
    const std::string a = slurp(file), b = slurp(ref);
    if (a == b) return {};
    if (exact) return "differs from the reference run";
    const std::string ext = file.extension().string();
    if (ext == ".json") return json::accept(a) ? "" : "JSON does not parse";
    if (ext == ".html") return a.find("</html>") != std::string::npos ? "" : "no </html>";
    if (ext == ".csv" || ext == ".md")
        return std::count(a.begin(), a.end(), '\n') == std::count(b.begin(), b.end(), '\n') &&
                       !a.empty() && a.back() == '\n'
                   ? ""
                   : "CSV rows missing";
    if (ext == ".png")
        return a.size() > 12 && a.compare(a.size() - 8, 4, "IEND") == 0 ? "" : "PNG cut short";
    return "differs from the reference run";
}

// Checks the finals under `work` against `ref`; returns the number of partial files
int count_partial(const fs::path& work, const fs::path& ref, bool exact, const std::string& what) {
    std::vector<fs::path> finals;
    list_tree(work, &finals, nullptr);
    int partial = 0;
    for (const auto& f : finals) {
        const std::string problem = incomplete(work / f, ref / f, exact);
        if (!problem.empty()) {
            ++partial;
            ADD_FAILURE() << what << ": " << f << ": " << problem;
        }
    }
    return partial;
}

// kTrials SIGKILLs at seeded random moments in [0, 1.2 × the last complete run's time] of the app
// `name`, each followed by a rerun over what the killed run left
void kill_trials(const std::vector<AppCase>& cases, const std::string& name) {
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t index = 0; index < cases.size(); ++index) {
        const AppCase& c = cases[index];
        if (c.name != name) continue;
        const fs::path base = kRoot / c.name, work = base / "work", ref = base / "ref";
        fresh_dir(base);
        auto prepare = [&] {
            fresh_dir(work);
            if (!c.out_is_folder) fs::create_directories(work / "out");
        };
        prepare();
        const Outcome r0 = run_app(c.argv(work), base / "log", work / "tmp");
        ASSERT_EQ(r0.status, 0) << c.name << ": " << r0.err;
        fs::rename(work, ref);
        std::vector<fs::path> ref_files;
        list_tree(ref, &ref_files, nullptr);
        ASSERT_FALSE(ref_files.empty());

        std::mt19937 rng(1400u + static_cast<unsigned>(index));  // seeded: reproducible
        // The kill moment: a seeded fraction of 1.2 × the last complete run's time (the machine's
        // load changes during the test; the reference run is often the slowest)
        std::uniform_real_distribution<double> when(0.0, 1.2);
        double last = r0.seconds;
        int killed = 0, partial = 0, with_temps = 0, temps_after_rerun = 0, rerun_ok = 0;
        std::size_t temp_files = 0;
        for (int trial = 0; trial < kTrials; ++trial) {
            prepare();
            const double at = when(rng) * last;
            const std::string what = c.name + " trial " + std::to_string(trial) + " (kill at " +
                                     std::to_string(at) + " s)";
            const Outcome k = run_app(c.argv(work), base / "log", work / "tmp", at);
            if (k.signal == SIGKILL) ++killed;
            partial += count_partial(work, ref, c.exact, what);
            std::vector<fs::path> temps;
            list_tree(work, nullptr, &temps);
            if (!temps.empty()) ++with_temps;
            temp_files += temps.size();
            // A rerun over what the killed run left: success and the reference's files, complete
            const Outcome again = run_app(c.argv(work), base / "log", work / "tmp");
            last = again.seconds;
            EXPECT_EQ(again.status, 0) << what << ": rerun: " << again.err;
            std::vector<fs::path> finals;
            list_tree(work, &finals, nullptr);
            EXPECT_EQ(finals, ref_files) << what << ": rerun's files";
            const int bad = count_partial(work, ref, c.exact, what + ", rerun");
            if (again.status == 0 && finals == ref_files && bad == 0) ++rerun_ok;
            temps.clear();
            list_tree(work, nullptr, &temps);
            if (!temps.empty()) ++temps_after_rerun;
        }
        // The bench cache: every point file parses (checked above) and the cache has them all
        if (c.name == "bench") {
            std::size_t points = 0;
            for (const auto& e : fs::directory_iterator(work / "out" / "cache" / "points")) {
                EXPECT_TRUE(json::accept(slurp(e.path()))) << e.path();
                ++points;
            }
            EXPECT_EQ(points, 4u);
        }
        std::printf(
            "crash-safety %-8s: %d trials (seed %u, reference run %.2f s), %d killed "
            "mid-run, partial outputs %d, trials leaving temporaries %d (%zu files), "
            "temporaries still there after the rerun in %d, rerun == reference %d/%d\n",
            c.name.c_str(), kTrials, 1400u + static_cast<unsigned>(index), r0.seconds, killed,
            partial, with_temps, temp_files, temps_after_rerun, rerun_ok, kTrials);
        EXPECT_EQ(partial, 0) << c.name;
        EXPECT_EQ(rerun_ok, kTrials) << c.name;
        EXPECT_GE(killed, kTrials / 4) << c.name << ": kills must land mid-run";
    }
    std::printf("crash-safety %s: %.1f s in all\n", name.c_str(),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

TEST_F(CrashSafety, KillNineDuringImport) { kill_trials(kill_cases(), "import"); }
TEST_F(CrashSafety, KillNineDuringResample) { kill_trials(kill_cases(), "resample"); }
TEST_F(CrashSafety, KillNineDuringRender) { kill_trials(kill_cases(), "render"); }
TEST_F(CrashSafety, KillNineDuringBench) { kill_trials(kill_cases(), "bench"); }
TEST_F(CrashSafety, KillNineDuringReport) { kill_trials(kill_cases(), "report"); }

// --- full disk and read-only output folder -------------------------------------------------

// A 512 KiB tmpfs at `dir`, or the reason it cannot be mounted (not root, no CAP_SYS_ADMIN)
std::string mount_tmpfs(const fs::path& dir) {
    fs::create_directories(dir);
    if (::mount("tmpfs", dir.c_str(), "tmpfs", 0, "size=512k,mode=0755") != 0)
        return std::string("mount -t tmpfs: ") + std::strerror(errno);
    return {};
}

struct WriteCase {
    std::string name;
    std::vector<std::string> argv;  ///< output inside the mount
    fs::path out;                   ///< the output path named in the error
};

std::vector<WriteCase> write_cases(const fs::path& m, const std::string& in) {
    const std::string mm = m.string();
    return {
        {"import", {exe("import"), in + "/study", "--out", mm + "/vol.nrrd"}, m / "vol.nrrd"},
        {"resample",
         {exe("resample"), in + "/vol.nrrd", "--out", mm + "/res.nrrd"},
         m / "res.nrrd"},
        {"window",
         {exe("window"), in + "/vol.nrrd", "--window", "80,40", "--montage", "4", "--out",
          mm + "/w.png"},
         m / "w.png"},
        {"render",
         {exe("render"), "--scene", in + "/scene/scene.json", "--out", mm + "/r.png"},
         m / "r.png"},
        {"bench",
         {exe("bench"), "--scene", in + "/scene/scene.json", "--out", mm + "/bench", "--steps", "4",
          "--samplers", "trilinear", "--threads", "1", "--repeat", "1", "--reference-divisor", "2",
          "--no-plots"},
         m / "bench"},
        {"report",
         {exe("report"), in + "/study", "--out", mm + "/report", "--size", "32", "--planes", "3",
          "--no-bench"},
         m / "report"},
        {"phantom",
         {exe("phantom"), "--scene", in + "/phantom.json", "--out", mm + "/study"},
         m / "study"},
        {"cohort", {exe("cohort"), "plan", in + "/study", "--out", mm + "/cohort"}, m / "cohort"},
    };
}

// Files and folders under `dir` other than `keep`; empty folders apart
void leftovers(const fs::path& dir, const std::set<std::string>& keep, std::vector<fs::path>* files,
               std::vector<fs::path>* empty_dirs) {
    for (auto it = fs::recursive_directory_iterator(dir); it != fs::recursive_directory_iterator();
         ++it) {
        if (keep.count(it->path().filename().string())) {
            it.disable_recursion_pending();
            continue;
        }
        if (it->is_directory() && fs::is_empty(it->path())) empty_dirs->push_back(it->path());
        if (!it->is_directory()) files->push_back(it->path());
    }
}

// Runs every case with its output on the mount; `keep` is what was there before. The error is
// the last line of stderr (bench prints one progress line per step before it), names the path.
void expect_refused_cleanly(const fs::path& m, const std::string& in, const std::string& kind,
                            const std::set<std::string>& keep, int* refused, int* cases) {
    for (const WriteCase& c : write_cases(m, in)) {
        const Outcome r = run_app(c.argv, kRoot / "disk" / "log", kRoot / "disk" / "tmp", -1, 30);
        std::string err = r.err;
        while (!err.empty() && err.back() == '\n') err.pop_back();
        const std::string line = err.substr(err.rfind('\n') + 1);
        std::vector<fs::path> files, empty_dirs;
        leftovers(m, keep, &files, &empty_dirs);
        std::printf("%s %-8s: exit %d, files left %zu, empty folders left %zu: %s\n", kind.c_str(),
                    c.name.c_str(), r.status, files.size(), empty_dirs.size(), line.c_str());
        ++*cases;
        const bool ok = r.status == 6 && line.rfind("planecast-", 0) == 0 &&
                        line.find(m.string()) != std::string::npos && files.empty();
        if (ok) ++*refused;
        EXPECT_EQ(r.status, 6) << kind << " " << c.name << ": " << r.err;
        EXPECT_NE(line.find(m.string()), std::string::npos)
            << kind << " " << c.name << ": the error names no output path: " << r.err;
        for (const auto& f : files) ADD_FAILURE() << kind << " " << c.name << " left " << f;
        // Clean up for the next case (on the read-only mount nothing can be there)
        for (const auto& e : fs::directory_iterator(m))
            if (!keep.count(e.path().filename().string())) fs::remove_all(e.path());
    }
}

// Fills the file system of `dir` to the last byte: 64 KiB writes, then single bytes
std::uintmax_t fill(const fs::path& file) {
    const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    std::uintmax_t n = 0;
    const std::string block(65536, 'x');
    for (std::size_t chunk : {std::size_t{65536}, std::size_t{4096}, std::size_t{1}})
        for (;;) {
            const ssize_t w = ::write(fd, block.data(), chunk);
            if (w <= 0) break;
            n += static_cast<std::uintmax_t>(w);
        }
    ::close(fd);
    return n;
}

TEST_F(CrashSafety, FullDiskAndReadOnlyFolderAreRefusedWithNothingLeft) {
    const fs::path m = kRoot / "disk" / "mnt";
    fresh_dir(kRoot / "disk");
    const std::string why = mount_tmpfs(m);
    if (!why.empty()) GTEST_SKIP() << "no tmpfs for the full-disk and read-only cases: " << why;
    struct Unmount {
        fs::path m;
        ~Unmount() { ::umount2(m.c_str(), MNT_DETACH); }
    } unmount{m};
    const std::string in = s_in.string();
    // Full: a filler file takes every byte
    const std::uintmax_t filled = fill(m / "filler");
    ASSERT_GT(filled, 400000u);
    int refused = 0, cases = 0;
    expect_refused_cleanly(m, in, "full-disk", {"filler"}, &refused, &cases);
    // Read-only: the same folder, emptied and remounted ro
    fs::remove(m / "filler");
    ASSERT_EQ(::mount("tmpfs", m.c_str(), "tmpfs", MS_REMOUNT | MS_RDONLY, "size=512k"), 0)
        << std::strerror(errno);
    expect_refused_cleanly(m, in, "read-only", {}, &refused, &cases);
    // planecast-listen refuses a read-only folder before it listens
    const Outcome l =
        run_app({exe("listen"), "--aet", "RO", "--port", "0", "--out", (m / "listen").string()},
                kRoot / "disk" / "log", kRoot / "disk" / "tmp", -1, 5);
    std::printf("read-only listen  : exit %d: %s\n", l.status,
                l.err.substr(0, l.err.find('\n')).c_str());
    EXPECT_EQ(l.status, 6) << l.err;
    EXPECT_NE(l.err.find(m.string()), std::string::npos) << l.err;
    ++cases;
    if (l.status == 6) ++refused;
    std::printf(
        "full-disk/read-only: %d of %d cases refused with exit 6, one line naming the "
        "path, no file left\n",
        refused, cases);
}

}  // namespace
