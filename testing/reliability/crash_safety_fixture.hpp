// SPDX-License-Identifier: Apache-2.0 — testing/reliability/crash_safety_fixture.hpp: the
// small inputs of the crash-safety and PHI tests (issue 14 points 3 and 5) and a process runner
// that can SIGKILL the app it started after a delay.
#pragma once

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

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <planecast/core/geometry.hpp>
#include <planecast/dicom/write.hpp>
#include <planecast/phantom/phantom.hpp>
#include <planecast/phantom/scene.hpp>
#include <planecast/testing/scene_files.hpp>
#include <planecast/volume/volume_io.hpp>

namespace reliability_test {

namespace fs = std::filesystem;

inline const fs::path kBin = fs::path(PLANECAST_BINARY_DIR) / "bin";

inline std::string exe(const std::string& app) { return (kBin / ("planecast-" + app)).string(); }

inline std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline fs::path fresh_dir(const fs::path& d) {
    std::error_code ec;
    fs::remove_all(d, ec);
    fs::create_directories(d);
    return d;
}

struct Outcome {
    int status = -1;       ///< exit code, or -1 when killed by a signal
    int signal = 0;        ///< the signal that ended it
    double seconds = 0;    ///< wall time
    std::string out, err;  ///< stdout, stderr
};

/// Runs argv (argv[0] an absolute path) with stdout/stderr into files under `logs`, TMPDIR set to
/// `tmp` (so scratch folders are visible to the test); with kill_after_s >= 0 it is SIGKILLed
/// after that many seconds if still running. A run is bounded by `limit_s` (then SIGKILL too).
inline Outcome run_app(const std::vector<std::string>& argv, const fs::path& logs,
                       const fs::path& tmp, double kill_after_s = -1, double limit_s = 60) {
    fs::create_directories(logs);
    fs::create_directories(tmp);
    const fs::path o = logs / "stdout.txt", e = logs / "stderr.txt";
    const auto start = std::chrono::steady_clock::now();
    const pid_t pid = ::fork();
    if (pid == 0) {
        const int fo = ::open(o.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        const int fe = ::open(e.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        ::dup2(fo, 1);
        ::dup2(fe, 2);
        ::setenv("TMPDIR", tmp.c_str(), 1);
        std::vector<char*> args;
        for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
        args.push_back(nullptr);
        ::execv(args[0], args.data());
        ::_exit(127);
    }
    Outcome r;
    int st = 0;
    const double bound = kill_after_s >= 0 ? std::min(kill_after_s, limit_s) : limit_s;
    for (;;) {
        const pid_t w = ::waitpid(pid, &st, WNOHANG);
        if (w == pid) break;
        const double t =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (t >= bound) {
            ::kill(pid, SIGKILL);
            ::waitpid(pid, &st, 0);
            break;
        }
        std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (WIFEXITED(st)) r.status = WEXITSTATUS(st);
    if (WIFSIGNALED(st)) r.signal = WTERMSIG(st);
    r.out = slurp(o);
    r.err = slurp(e);
    return r;
}

/// A temporary of an atomic output: `.NAME.tmp-PID-N[ext]` (core::AtomicOutput, AtomicDirectory)
/// or a report scratch folder `planecast-report-PID-*` in TMPDIR.
inline bool is_temporary(const fs::path& p) {
    const std::string n = p.filename().string();
    return (n.size() > 1 && n[0] == '.' && n.find(".tmp-") != std::string::npos) ||
           n.rfind("planecast-report-", 0) == 0;
}

/// Every path under `root` that is not inside a temporary (relative), and the temporaries
inline void list_tree(const fs::path& root, std::vector<fs::path>* finals,
                      std::vector<fs::path>* temps) {
    std::error_code ec;
    if (!fs::exists(root, ec)) return;
    for (auto it = fs::recursive_directory_iterator(root, ec);
         it != fs::recursive_directory_iterator(); it.increment(ec)) {
        if (ec) break;
        if (is_temporary(it->path())) {
            if (temps) temps->push_back(fs::relative(it->path(), root));
            if (it->is_directory()) it.disable_recursion_pending();
            continue;
        }
        if (finals && it->is_regular_file()) finals->push_back(fs::relative(it->path(), root));
    }
    if (finals) std::sort(finals->begin(), finals->end());
}

inline const std::string kCanaryIdentity =
    "\"patient\": {\"name\": \"ZQXCANARYNAME^ZQX\", \"id\": \"ZQXID4711\", "
    "\"birth_date\": \"19230817\"}, \"study\": {\"accession\": \"ZQXACC0815\", "
    "\"institution\": \"ZQXINSTITUT\", \"date\": \"20190923\", \"time\": \"235959\"}";

/// A 32 × 32 × 10 head phantom study (CT, 7.8 mm pixels, 12 mm slices) in `dir`
inline void write_small_study(const fs::path& dir, const std::string& identity = {}) {
    const std::string text =
        "{\"phantom\": \"head\", \"seed\": 14, \"geometry\": {\"extent\": [32, 32, 10], "
        "\"spacing\": [7.8125, 7.8125, 12]}, \"storage\": {\"rescale_intercept\": -1024}" +
        (identity.empty() ? std::string() : ", " + identity) + "}";
    const auto scene = planecast::phantom::parse_scene(text, "reliability scene", "reliability");
    fs::create_directories(dir);
    planecast::dicom::write_study(scene, dir, 1);
}

/// A 32³ head phantom volume (7 mm voxels) and a 48² render scene of it: `dir`/vol.nrrd,
/// `dir`/scene.json
inline void write_small_scene(const fs::path& dir) {
    planecast::testing::write_head_scene(dir, 48);
}

}  // namespace reliability_test
