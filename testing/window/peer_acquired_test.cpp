// SPDX-License-Identifier: Apache-2.0 — testing/window/peer_acquired_test.cpp: issue 25 point 2.
// `planecast-window DIR --view acquired` equals DCMTK's dcm2pnm of the slice's own file, pixel
// for pixel, on every slice of every series in shared/dicom that DCMTK decodes (dcm2pnm, or its
// JPEG / JPEG-LS builds dcmj2pnm / dcml2pnm): tilted, gapped
// and reversed stacks, multi-frame files and mosaic tiles included; with the slice's own file
// window (`--file-window` vs `+Wi 1`) and a fixed window.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

#include <planecast/dicom/series.hpp>
#include <planecast/imageio/image.hpp>
#include <planecast/testing/process.hpp>

namespace fs = std::filesystem;
namespace dicom = planecast::dicom;
namespace pio = planecast::imageio;

namespace {

const fs::path kShared = fs::path(PLANECAST_SHARED_DIR) / "dicom";
const fs::path kApp = fs::path(PLANECAST_BINARY_DIR) / "bin" / "planecast-window";

// Runs argv through the tests' process helper (core::run_process: no shell, found on the
// PATH), its output discarded: the exit status, or -1 when it did not exit normally
int spawn(const std::vector<std::string>& argv) {
    return planecast::testing::run_argv(argv, "/dev/null");
}

std::string number(double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
}

// One comparison: planecast-window's window flags and dcm2pnm's
struct Case {
    std::string name;
    std::vector<std::string> ours, theirs;
};

// dcm2pnm does not read the Frame VOI LUT functional group (Enhanced CT/MR): it is given the
// frame's own window explicitly; a classic file: its first window (+Wi 1)
std::vector<std::string> own_window(const dicom::SliceRef& s, bool enhanced) {
    if (enhanced) return {"+Ww", number(s.window_centers[0]), number(s.window_widths[0])};
    return {"+Wi", "1"};
}

// The stored slice `k` of planecast's output: tile k of a montage of n slices
std::vector<int> tile(const pio::Image& a, int k, int n) {
    const int cols = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
    const int rows = (n + cols - 1) / cols;
    const int w = a.width / cols, h = a.height / rows;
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
    int series = 0, slices = 0, identical = 0, own_windows = 0;
};

class SeriesPeer {
public:
    SeriesPeer(const fs::path& dir, const dicom::SeriesInfo& s, const fs::path& tmp,
               std::string tool)
        : m_tool(std::move(tool)),
          m_dir(dir),
          m_s(s),
          m_tmp(tmp),
          m_label(dir.filename().string() + " series " + std::to_string(s.index)),
          m_w(static_cast<int>(s.geometry.extent[0])),
          m_h(static_cast<int>(s.geometry.extent[1])) {}

    // planecast-window --view acquired with `flags` (and "--slice K" or "--montage N")
    bool ours(const std::vector<std::string>& flags, pio::Image& a) const {
        const fs::path out = m_tmp / "ours.png";
        fs::remove(out);
        std::vector<std::string> argv{
            kApp.string(), m_dir.string(), "--series", std::to_string(m_s.index),
            "--view",      "acquired",     "--out",    out.string()};
        argv.insert(argv.end(), flags.begin(), flags.end());
        if (spawn(argv) != 0) return false;
        a = pio::read_image(out);
        return a.channels == 1 && a.type == pio::PixelType::U8;
    }
    // dcm2pnm with `window` on slice k's file and frame, cut to the slice
    std::vector<int> theirs(int k, const std::vector<std::string>& window) const {
        const auto& sl = m_s.slices[static_cast<std::size_t>(k)];
        const fs::path out = m_tmp / "theirs.png";
        fs::remove(out);
        // --no-overlays: overlay planes (60xx) are graphics drawn over the image, not pixels
        // of the slice; planecast-window does not draw them (docs/window.md, Limits)
        std::vector<std::string> argv{m_tool, "--no-overlays"};
        argv.insert(argv.end(), window.begin(), window.end());
        argv.insert(argv.end(),
                    {"+F", std::to_string(sl.frame + 1), "+on", sl.file.string(), out.string()});
        if (spawn(argv) != 0) return {};
        return theirs_slice(pio::read_image(out), sl, m_w, m_h);
    }
    // Every slice of the series in one montage run, each tile against dcm2pnm on its file
    void montage(const Case& c, const std::function<std::vector<std::string>(int)>& window,
                 Tally& t) const {
        const int n = static_cast<int>(m_s.slices.size());
        pio::Image a;
        std::vector<std::string> flags = c.ours;
        flags.insert(flags.end(), {"--montage", std::to_string(n)});
        ASSERT_TRUE(ours(flags, a)) << m_label << " " << c.name;
        int identical = 0, worst = 0;
        for (int k = 0; k < n; ++k) {
            const auto mine = tile(a, k, n), ref = theirs(k, window(k));
            int diff = ref.size() == mine.size() ? 0 : 256;
            for (std::size_t i = 0; i < ref.size() && i < mine.size(); ++i)
                diff = std::max(diff, std::abs(ref[i] - mine[i]));
            EXPECT_EQ(diff, 0) << m_label << " " << c.name << " slice " << k << ": "
                               << m_s.slices[static_cast<std::size_t>(k)].file.filename().string();
            identical += diff == 0 ? 1 : 0;
            worst = std::max(worst, diff);
        }
        std::printf(
            "[ peer ] %s (%s, %d slices of %dx%d): --view acquired %s vs %s: %d/%d "
            "slices identical (max diff %d)\n",
            m_label.c_str(), m_s.orientation.c_str(), n, m_w, m_h, c.name.c_str(), m_tool.c_str(),
            identical, n, worst);
        t.slices += n;
        t.identical += identical;
    }
    // One slice alone with --file-window: its own window, not slice 0's
    void own(int k, bool enhanced, Tally& t) const {
        pio::Image a;
        ASSERT_TRUE(ours({"--file-window", "--slice", std::to_string(k)}, a)) << m_label;
        const auto& sl = m_s.slices[static_cast<std::size_t>(k)];
        EXPECT_EQ(tile(a, 0, 1), theirs(k, own_window(sl, enhanced)))
            << m_label << " slice " << k << ": not its own file window";
        ++t.own_windows;
    }
    const std::string& label() const { return m_label; }

private:
    std::string m_tool;  // dcm2pnm, or DCMTK's JPEG (dcmj2pnm) or JPEG-LS (dcml2pnm) build of it
    fs::path m_dir;
    const dicom::SeriesInfo& m_s;
    fs::path m_tmp;
    std::string m_label;
    int m_w, m_h;
};

// Every slice of series `s`: with the file window when every slice has one (a montage of all
// slices uses slice 0's window, so dcm2pnm gets slice 0's window explicitly where the slices
// differ; then up to three slices whose own window differs are run alone, each against its own
// file's), else with a fixed window
void compare_series(const fs::path& dir, const dicom::SeriesInfo& s, const fs::path& tmp,
                    const std::string& tool, Tally& t) {
    const SeriesPeer peer(dir, s, tmp, tool);
    const bool enhanced = s.files == 1 && s.slices.size() > 1 && s.slices.front().tile < 0;
    bool windows = true, uniform = true;
    const auto& s0 = s.slices.front();
    for (const auto& sl : s.slices) {
        windows = windows && !sl.window_centers.empty() && !sl.window_widths.empty();
        uniform = uniform && sl.window_centers == s0.window_centers &&
                  sl.window_widths == s0.window_widths;
    }
    if (!windows) {
        const bool ct = s.meta.modality == "CT";
        const Case c{ct ? "--window 80,40" : "--window 600,300",
                     {"--window", ct ? "80,40" : "600,300"},
                     {"+Ww", ct ? "40" : "300", ct ? "80" : "600"}};
        peer.montage(
            c, [&](int) { return c.theirs; }, t);
        return;
    }
    const auto slice0 =
        std::vector<std::string>{"+Ww", number(s0.window_centers[0]), number(s0.window_widths[0])};
    peer.montage(
        {uniform ? "--file-window" : "--file-window (montage: slice 0's)", {"--file-window"}, {}},
        [&](int k) {
            return uniform || k == 0 ? own_window(s.slices[static_cast<std::size_t>(k)], enhanced)
                                     : slice0;
        },
        t);
    int alone = 0;
    for (std::size_t k = 1; k < s.slices.size() && alone < 3; ++k)
        if (s.slices[k].window_centers[0] != s0.window_centers[0] ||
            s.slices[k].window_widths[0] != s0.window_widths[0]) {
            peer.own(static_cast<int>(k), enhanced, t);
            ++alone;
        }
    if (alone > 0)
        std::printf(
            "[ peer ] %s: %d slice(s) whose file window differs from slice 0's, run "
            "alone: each equals dcm2pnm with its own file window\n",
            peer.label().c_str(), alone);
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
    // PLANECAST_PEER_ONLY=TEXT: only the folders whose name contains TEXT (to look at one)
    const char* only = std::getenv("PLANECAST_PEER_ONLY");
    for (const auto& dir : dirs) {
        if (only && dir.filename().string().find(only) == std::string::npos) continue;
        dicom::ScanReport report;
        const auto all = dicom::scan(dir, report);
        for (const auto& s : all) {
            if (!s.importable() || s.slices.empty()) continue;
            const std::string label =
                dir.filename().string() + " series " + std::to_string(s.index);
            // Only what DCMTK decodes is compared: dcm2pnm, else its JPEG (dcmj2pnm) or JPEG-LS
            // (dcml2pnm) build; none has a JPEG 2000 codec
            std::string tool;
            for (const char* tool_name : {"dcm2pnm", "dcmj2pnm", "dcml2pnm"})
                if (tool.empty() &&
                    spawn({tool_name, "+Wm", "+F", std::to_string(s.slices[0].frame + 1), "+on",
                           s.slices[0].file.string(), (tmp / "probe.png").string()}) == 0)
                    tool = tool_name;
            if (tool.empty()) {
                std::printf("[ note ] %s: no DCMTK tool decodes %s: not compared\n", label.c_str(),
                            s.slices[0].file.filename().c_str());
                continue;
            }
            // dcm2pnm (DCMTK 3.6.7) applies no per-frame Pixel Value Transformation of an
            // Enhanced MR file (functional groups): its "modality values" are the stored ones,
            // so its windowed image is not comparable (given the frame's window mapped to
            // stored values with -M, the Philips field map differs by at most 1 grey level)
            if (s.meta.sop_class_uid == "1.2.840.10008.5.1.4.1.1.4.1") {
                std::printf(
                    "[ note ] %s: Enhanced MR: dcm2pnm applies no per-frame rescale; "
                    "not compared\n",
                    label.c_str());
                continue;
            }
            compare_series(dir, s, tmp, tool, t);
            compared[dir.filename().string()] += static_cast<int>(s.slices.size());
            ++t.series;
        }
    }
    fs::remove_all(tmp);
    std::printf(
        "[ peer ] --view acquired: %d series, %d slices compared, %d identical; %d "
        "slices run alone with their own file window\n",
        t.series, t.slices, t.identical, t.own_windows);
    EXPECT_EQ(t.identical, t.slices);
    // The hard stacks must have been compared on every slice, not skipped
    if (only) return;
    if (fs::is_directory(kShared / "ct_philips_head_tilt_minus18p5")) {
        EXPECT_EQ(compared["ct_philips_head_tilt_minus18p5"], 28);
    }
    if (fs::is_directory(kShared / "ct_tcia_pancreas_reversed_missing_slice")) {
        EXPECT_EQ(compared["ct_tcia_pancreas_reversed_missing_slice"], 29);
    }
}
