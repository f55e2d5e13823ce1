// SPDX-License-Identifier: Apache-2.0 — testing/window/peer_acquired_test.cpp: issue 25 point 2.
// `planecast-window DIR --view acquired` equals DCMTK's dcm2pnm of the slice's own file, pixel
// for pixel, on every slice of every series in shared/dicom that DCMTK decodes: tilted, gapped
// and reversed stacks, multi-frame files and mosaic tiles included; with the slice's own file
// window (`--file-window` vs `+Wi 1`) and a fixed window.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <planecast/dicom/series.hpp>
#include <planecast/imageio/image.hpp>

extern char** environ;

namespace fs = std::filesystem;
namespace dicom = planecast::dicom;
namespace pio = planecast::imageio;

namespace {

const fs::path kShared = fs::path(PLANECAST_SHARED_DIR) / "dicom";
const fs::path kApp = fs::path(PLANECAST_BINARY_DIR) / "bin" / "planecast-window";

// Runs argv (no shell; found on the PATH), stdout and stderr to /dev/null: the exit status, or
// -1 when it did not exit normally
int spawn(const std::vector<std::string>& argv) {
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    pid_t pid = 0;
    const int rc = posix_spawnp(&pid, args[0], &fa, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) return -1;
    int st = 0;
    if (::waitpid(pid, &st, 0) != pid) return -1;
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

std::string number(double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
}

// One comparison: planecast-window's flags and dcm2pnm's for a slice (its own file window)
struct Case {
    std::string name;
    std::vector<std::string> ours;
    bool file_window = false;
    std::vector<std::string> theirs(const dicom::SliceRef& s, bool enhanced) const {
        if (!file_window) return dcmtk;
        // dcm2pnm reads no Frame VOI LUT functional group (Enhanced CT/MR): give it the frame's
        // own window explicitly; else the file's first window (+Wi 1)
        if (enhanced) return {"+Ww", number(s.window_centers[0]), number(s.window_widths[0])};
        return {"+Wi", "1"};
    }
    std::vector<std::string> dcmtk;
};

// The stored slice `k` of planecast's output: tile k of a montage of every slice (cols tiles a
// row), or the whole image of a single-slice run
std::vector<int> tile(const pio::Image& a, int k, int n, int w, int h) {
    const int cols = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
    const int x0 = (k % cols) * w, y0 = (k / cols) * h;
    std::vector<int> v;
    for (int r = 0; r < h; ++r)
        for (int c = 0; c < w; ++c)
            v.push_back(a.u8[static_cast<std::size_t>(y0 + r) * a.width + x0 + c]);
    return v;
}

// dcm2pnm's image of one slice: the frame, or the mosaic tile (tiles of w x h, row-major)
std::vector<int> theirs_slice(const pio::Image& b, const dicom::SliceRef& s, int w, int h) {
    const int per_row = s.tile >= 0 ? b.width / w : 1;
    const int x0 = s.tile >= 0 ? (s.tile % per_row) * w : 0;
    const int y0 = s.tile >= 0 ? (s.tile / per_row) * h : 0;
    std::vector<int> v;
    if (x0 + w > b.width || y0 + h > b.height) return v;
    for (int r = 0; r < h; ++r)
        for (int c = 0; c < w; ++c)
            v.push_back(b.u8[static_cast<std::size_t>(y0 + r) * b.width + x0 + c]);
    return v;
}

struct Tally {
    int series = 0, slices = 0, identical = 0;
};

// Every slice of series `s` under case `c`: one montage run when every slice stores the same
// file window (or none is used), else one run per slice
void compare_series(const fs::path& dir, const dicom::SeriesInfo& s, const Case& c,
                    const fs::path& tmp, Tally& t) {
    const bool enhanced = s.files == 1 && s.slices.size() > 1 && s.slices.front().tile < 0;
    const int n = static_cast<int>(s.slices.size());
    bool uniform = true;
    for (const auto& sl : s.slices)
        uniform = uniform && sl.window_centers == s.slices[0].window_centers &&
                  sl.window_widths == s.slices[0].window_widths;
    const std::string label = dir.filename().string() + " series " + std::to_string(s.index);
    const fs::path ours = tmp / "ours.png", theirs = tmp / "theirs.png";
    std::vector<std::string> base{kApp.string(), dir.string(), "--series", std::to_string(s.index),
                                  "--view",      "acquired",   "--out",    ours.string()};
    base.insert(base.end(), c.ours.begin(), c.ours.end());
    pio::Image a;
    const auto run_ours = [&](std::vector<std::string> extra) {
        fs::remove(ours);
        std::vector<std::string> argv = base;
        argv.insert(argv.end(), extra.begin(), extra.end());
        if (spawn(argv) != 0) return false;
        a = pio::read_image(ours);
        return a.channels == 1 && a.type == pio::PixelType::U8;
    };
    if (uniform || !c.file_window) {
        ASSERT_TRUE(run_ours({"--montage", std::to_string(n)})) << label << " " << c.name;
    }
    const int cols = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
    const int rows = (n + cols - 1) / cols;
    int identical = 0, worst = 0;
    std::map<std::pair<std::string, int>, pio::Image> dcmtk;  // (file, frame) → image
    for (int k = 0; k < n; ++k) {
        const auto& sl = s.slices[static_cast<std::size_t>(k)];
        if (!(uniform || !c.file_window)) {
            ASSERT_TRUE(run_ours({"--slice", std::to_string(k)})) << label << " slice " << k;
        }
        const int w = uniform || !c.file_window ? a.width / cols : a.width;
        const int h = uniform || !c.file_window ? a.height / rows : a.height;
        const auto key = std::pair{sl.file.string() + " " + c.name, sl.frame};
        if (!dcmtk.count(key)) {
            fs::remove(theirs);
            std::vector<std::string> argv{"dcm2pnm"};
            const auto w_args = c.theirs(sl, enhanced);
            argv.insert(argv.end(), w_args.begin(), w_args.end());
            argv.insert(argv.end(), {"+F", std::to_string(sl.frame + 1), "+on", sl.file.string(),
                                     theirs.string()});
            ASSERT_EQ(spawn(argv), 0) << label << " slice " << k << ": dcm2pnm failed";
            dcmtk[key] = pio::read_image(theirs);
        }
        const auto mine = uniform || !c.file_window ? tile(a, k, n, w, h) : tile(a, 0, 1, w, h);
        const auto ref = theirs_slice(dcmtk[key], sl, w, h);
        int diff = static_cast<int>(ref.size() == mine.size() ? 0 : 256);
        for (std::size_t i = 0; i < ref.size() && i < mine.size(); ++i)
            diff = std::max(diff, std::abs(ref[i] - mine[i]));
        EXPECT_EQ(diff, 0) << label << " " << c.name << " slice " << k << " ("
                           << sl.file.filename().string() << " frame " << sl.frame + 1 << " tile "
                           << sl.tile << "): " << w << "x" << h << " vs dcm2pnm";
        identical += diff == 0 ? 1 : 0;
        worst = std::max(worst, diff);
    }
    std::printf(
        "[ peer ] %s (%s, %d slices): --view acquired %s vs dcm2pnm: %d/%d slices "
        "identical (max diff %d)%s\n",
        label.c_str(), s.orientation.c_str(), n, c.name.c_str(), identical, n, worst,
        uniform ? "" : " [per-slice file windows differ: one run per slice]");
    t.slices += n;
    t.identical += identical;
}

}  // namespace

TEST(PeerDcm2pnm, AcquiredViewEqualsDcm2pnmOnEverySliceOfEverySeries) {
    if (!fs::is_directory(kShared)) GTEST_SKIP() << "no shared DICOM data at " << kShared;
    if (spawn({"dcm2pnm", "--version"}) != 0) GTEST_SKIP() << "dcm2pnm not installed";
    ASSERT_TRUE(fs::exists(kApp)) << kApp;
    const fs::path tmp =
        fs::temp_directory_path() / ("planecast_window_acquired_" + std::to_string(::getpid()));
    fs::create_directories(tmp);
    Tally t;
    std::map<std::string, int> compared;  // folder → slices compared
    std::vector<fs::path> dirs;
    for (const auto& e : fs::directory_iterator(kShared))
        if (e.is_directory()) dirs.push_back(e.path());
    std::sort(dirs.begin(), dirs.end());
    for (const auto& dir : dirs) {
        dicom::ScanReport report;
        const auto all = dicom::scan(dir, report);
        for (const auto& s : all) {
            if (!s.importable() || s.slices.empty()) continue;
            const std::string label =
                dir.filename().string() + " series " + std::to_string(s.index);
            // Only what DCMTK decodes is compared (its free dcm2pnm has no JPEG 2000 codec)
            if (spawn({"dcm2pnm", "+Wm", "+F", std::to_string(s.slices[0].frame + 1), "+on",
                       s.slices[0].file.string(), (tmp / "probe.png").string()}) != 0) {
                std::printf("[ note ] %s: dcm2pnm cannot decode %s: not compared\n", label.c_str(),
                            s.slices[0].file.filename().c_str());
                continue;
            }
            const bool ct = s.meta.modality == "CT";
            std::vector<Case> cases;
            bool windows = true;
            for (const auto& sl : s.slices)
                windows = windows && !sl.window_centers.empty() && !sl.window_widths.empty();
            if (windows) cases.push_back({"--file-window", {"--file-window"}, true, {}});
            if (ct)
                cases.push_back(
                    {"--window 80,40", {"--window", "80,40"}, false, {"+Ww", "40", "80"}});
            else
                cases.push_back(
                    {"--window 600,300", {"--window", "600,300"}, false, {"+Ww", "300", "600"}});
            for (const auto& c : cases) compare_series(dir, s, c, tmp, t);
            compared[dir.filename().string()] += static_cast<int>(s.slices.size());
            ++t.series;
        }
    }
    fs::remove_all(tmp);
    std::printf("[ peer ] --view acquired: %d series, %d slice comparisons, %d identical\n",
                t.series, t.slices, t.identical);
    EXPECT_EQ(t.identical, t.slices);
    // The hard stacks must have been compared on every slice, not skipped
    if (fs::is_directory(kShared / "ct_philips_head_tilt_minus18p5")) {
        EXPECT_EQ(compared["ct_philips_head_tilt_minus18p5"], 28);
    }
    if (fs::is_directory(kShared / "ct_tcia_pancreas_reversed_missing_slice")) {
        EXPECT_EQ(compared["ct_tcia_pancreas_reversed_missing_slice"], 29);
    }
}
