// SPDX-License-Identifier: Apache-2.0 — testing/window/peer_dcm2pnm_test.cpp: issue 5 acceptance 1.
// For every axial CT series in shared/dicom, planecast-window's axial middle slice equals DCMTK's
// dcm2pnm on the same slice file: pixel for pixel for LINEAR (file window, 80/40, 1500/-600),
// within one grey level for SIGMOID. A gantry-tilted (sheared) stack's axial view is a true LPS
// plane, not a stored slice: its stored slices are compared by peer_acquired_test.cpp.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <planecast/dicom/series.hpp>
#include <planecast/dicom/write.hpp>
#include <planecast/imageio/image.hpp>
#include <planecast/phantom/scene.hpp>
#include <planecast/testing/process.hpp>

namespace fs = std::filesystem;
namespace dicom = planecast::dicom;
namespace pio = planecast::imageio;

namespace {

const fs::path kShared = fs::path(PLANECAST_SHARED_DIR) / "dicom";
const fs::path kApp = fs::path(PLANECAST_BINARY_DIR) / "bin" / "planecast-window";

// The options of a case ("--window 80,40 --function sigmoid") as words (they hold no spaces)
std::vector<std::string> words(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string w; in >> w;) out.push_back(w);
    return out;
}

// `head` followed by `more`
std::vector<std::string> cat(std::vector<std::string> head, const std::vector<std::string>& more) {
    head.insert(head.end(), more.begin(), more.end());
    return head;
}

fs::path work_dir() {
    const fs::path d = fs::temp_directory_path() /
                       (std::string("planecast_window_peer_") + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
}

// Stored (column, row) of dcm2pnm's image for planecast's axial pixel (c, r): the axial view
// puts +x (patient left) to the right and +y (posterior) down; the stored image has i along
// the row cosine and j along the column cosine. A patient-axis stack (row, column cosines along
// ±x/±y) is cut on the grid; anything else is resampled by planecast and not comparable with
// dcm2pnm's stored slice (that is --view acquired, peer_acquired_test.cpp).
struct AxialMap {
    bool ok = false, transpose = false, flip_c = false, flip_r = false;
};
AxialMap axial_map(const planecast::core::Geometry& g) {
    namespace pc = planecast::core;
    AxialMap m;
    const auto i = pc::normalized(g.direction.column(0));
    const auto j = pc::normalized(g.direction.column(1));
    const auto unit = [](double v) { return std::abs(std::abs(v) - 1.0) < 1e-5; };
    if (unit(i.x) && unit(j.y)) {
        m.ok = true;
        m.flip_c = i.x < 0;
        m.flip_r = j.y < 0;
    } else if (unit(i.y) && unit(j.x)) {
        m.ok = true;
        m.transpose = true;
        m.flip_c = j.x < 0;  // image column follows x = stored row
        m.flip_r = i.y < 0;
    }
    return m;
}

// Compares planecast's image `a` against dcm2pnm's stored-order image `b`; returns max diff.
int max_difference(const pio::Image& a, const pio::Image& b, const AxialMap& m, int& mismatches) {
    mismatches = 0;
    int worst = 0;
    for (int r = 0; r < a.height; ++r)
        for (int c = 0; c < a.width; ++c) {
            int sc = m.transpose ? r : c, sr = m.transpose ? c : r;
            if (m.transpose) {
                sc = m.flip_r ? b.width - 1 - r : r;
                sr = m.flip_c ? b.height - 1 - c : c;
            } else {
                sc = m.flip_c ? b.width - 1 - c : c;
                sr = m.flip_r ? b.height - 1 - r : r;
            }
            const int va = a.u8[static_cast<std::size_t>(r) * a.width + c];
            const int vb = b.u8[static_cast<std::size_t>(sr) * b.width + sc];
            const int d = std::abs(va - vb);
            worst = std::max(worst, d);
            mismatches += d != 0 ? 1 : 0;
        }
    return worst;
}

// Runs argv through the tests' process helper (no shell), its output discarded: the exit status
int run(const std::vector<std::string>& argv) {
    return planecast::testing::run_argv(argv, "/dev/null");
}

}  // namespace

TEST(PeerDcm2pnm, AxialMiddleSliceEqualsDcm2pnmForEveryCtSeries) {
    if (!fs::is_directory(kShared)) GTEST_SKIP() << "no shared DICOM data at " << kShared;
    if (!planecast::testing::have("dcm2pnm")) GTEST_SKIP() << "dcm2pnm not installed";
    ASSERT_TRUE(fs::exists(kApp)) << kApp;
    const fs::path tmp = work_dir();
    int compared = 0, sheared_compared = 0;
    for (const auto& entry : fs::directory_iterator(kShared)) {
        if (!entry.is_directory()) continue;
        dicom::ScanReport report;
        std::vector<dicom::SeriesInfo> all;
        try {
            all = dicom::scan(entry.path(), report);
        } catch (const std::exception& e) {
            ADD_FAILURE() << entry.path() << ": scan failed: " << e.what();
            continue;
        }
        for (const auto& s : all) {
            if (s.meta.modality != "CT" || s.slices.empty()) continue;
            const std::string name =
                entry.path().filename().string() + " series " + std::to_string(s.index);
            SCOPED_TRACE(name);
            const auto map = axial_map(s.geometry);
            const bool sheared = !s.geometry.is_orthonormal(1e-4);
            if (sheared) {
                std::printf(
                    "[ note ] %s: sheared (gantry-tilted) %s stack: its axial view is a "
                    "true LPS plane; stored slices: --view acquired test\n",
                    name.c_str(), s.orientation.c_str());
                ++sheared_compared;
                continue;
            }
            if (!map.ok) {
                // dcm2pnm shows the stored plane; planecast's axial view of a non-axial stack
                // is a different plane, so there is nothing to compare
                std::printf(
                    "[ note ] %s: %s acquisition (%lld slice(s)), not an axial stack; "
                    "not compared\n",
                    name.c_str(), s.orientation.c_str(), static_cast<long long>(s.slices.size()));
                continue;
            }
            const std::size_t mid = s.slices.size() / 2;
            const auto& ref = s.slices[mid];
            const std::string frame = std::to_string(ref.frame + 1);
            struct Case {
                std::string ours, theirs;
                int tolerance;
            };
            std::vector<Case> cases;
            if (!s.meta.window_centers.empty() && !s.meta.window_widths.empty()) {
                // dcm2pnm does not read the Frame VOI LUT functional group of Enhanced CT
                // (+Wi finds no window there): give it the same first window explicitly.
                const bool enhanced = s.meta.sop_class_uid == "1.2.840.10008.5.1.4.1.1.2.1";
                char explicit_window[96];
                std::snprintf(explicit_window, sizeof explicit_window, "+Ww %.17g %.17g",
                              s.meta.window_centers.front(), s.meta.window_widths.front());
                cases.push_back({"--file-window", enhanced ? explicit_window : "+Wi 1", 0});
            }
            cases.push_back({"--window 80,40", "+Ww 40 80", 0});
            cases.push_back({"--window 1500,-600", "+Ww -600 1500", 0});
            cases.push_back({"--window 80,40 --function sigmoid", "+Ww 40 80 +Wfs", 1});
            cases.push_back({"--window 1500,-600 --function sigmoid", "+Ww -600 1500 +Wfs", 1});
            for (const auto& c : cases) {
                const fs::path ours = tmp / "ours.png", theirs = tmp / "theirs.png";
                fs::remove(ours);
                fs::remove(theirs);
                ASSERT_EQ(run(cat(cat({kApp.string(), entry.path().string(), "--series",
                                       std::to_string(s.index)},
                                      words(c.ours)),
                                  {"--view", "axial", "--slice", std::to_string(mid), "--out",
                                   ours.string()})),
                          0)
                    << c.ours;
                ASSERT_EQ(run(cat(cat({"dcm2pnm"}, words(c.theirs)),
                                  {"+F", frame, "+on", ref.file.string(), theirs.string()})),
                          0)
                    << c.theirs;
                const auto a = pio::read_image(ours), b = pio::read_image(theirs);
                ASSERT_EQ(a.channels, 1);
                ASSERT_EQ(b.channels, 1);
                ASSERT_EQ(a.type, pio::PixelType::U8);
                ASSERT_EQ(b.type, pio::PixelType::U8);
                ASSERT_EQ(static_cast<std::int64_t>(a.width) * a.height,
                          static_cast<std::int64_t>(b.width) * b.height);
                int mismatches = 0;
                const int worst = max_difference(a, b, map, mismatches);
                EXPECT_LE(worst, c.tolerance) << c.ours << " vs dcm2pnm " << c.theirs << ": "
                                              << mismatches << " pixels differ";
                std::printf(
                    "[ peer ] %s slice %zu (%s frame %d): %s vs dcm2pnm %s: max diff %d, "
                    "%d of %d pixels differ\n",
                    name.c_str(), mid, ref.file.filename().c_str(), ref.frame + 1, c.ours.c_str(),
                    c.theirs.c_str(), worst, mismatches, a.width * a.height);
                ++compared;
            }
        }
    }
    fs::remove_all(tmp);
    EXPECT_GT(compared, 0) << "no CT series compared";
    // The gantry-tilt series is seen (and compared by the acquired-view test)
    if (fs::is_directory(kShared / "ct_philips_head_tilt_minus18p5")) {
        EXPECT_GE(sheared_compared, 1) << "the gantry-tilted series was not found";
    }
}

namespace {

// Grey values of an image, sorted: equal for two images that differ only by flips/transposes
// (dcm2pnm writes the stored order, planecast the patient-oriented view).
std::vector<int> sorted_values(const pio::Image& im) {
    std::vector<int> v(im.u8.begin(), im.u8.end());
    std::sort(v.begin(), v.end());
    return v;
}

// planecast-window --file-window --slice K (view `view`) against dcm2pnm +Wi 1 on slice K's file.
void expect_own_window(const fs::path& dir, const std::string& view, const fs::path& tmp,
                       const char* label) {
    dicom::ScanReport report;
    const auto all = dicom::scan(dir, report);
    const auto it = std::max_element(all.begin(), all.end(), [](const auto& a, const auto& b) {
        return a.slices.size() < b.slices.size();
    });
    ASSERT_NE(it, all.end());
    int differing = 0;
    for (std::size_t k = 0; k < it->slices.size(); ++k) {
        const auto& sl = it->slices[k];
        if (sl.window_widths.empty()) continue;
        const fs::path ours = tmp / "own.png", theirs = tmp / "own_dcm2pnm.png",
                       first = tmp / "first.png";
        ASSERT_EQ(run({kApp.string(), dir.string(), "--series", std::to_string(it->index),
                       "--file-window", "--view", view, "--slice", std::to_string(k), "--out",
                       ours.string()}),
                  0);
        ASSERT_EQ(run({"dcm2pnm", "+Wi", "1", "+F", std::to_string(sl.frame + 1), "+on",
                       sl.file.string(), theirs.string()}),
                  0);
        const auto a = pio::read_image(ours), b = pio::read_image(theirs);
        EXPECT_EQ(sorted_values(a), sorted_values(b)) << label << " slice " << k;
        // The series' first window would differ where the slice's own differs from it
        const auto& s0 = it->slices.front();
        if (sl.window_widths[0] != s0.window_widths[0] ||
            sl.window_centers[0] != s0.window_centers[0]) {
            ++differing;
            char w[96];
            std::snprintf(w, sizeof w, "%.17g,%.17g", s0.window_widths[0], s0.window_centers[0]);
            ASSERT_EQ(
                run({kApp.string(), dir.string(), "--series", std::to_string(it->index), "--window",
                     w, "--view", view, "--slice", std::to_string(k), "--out", first.string()}),
                0);
            EXPECT_NE(sorted_values(pio::read_image(first)), sorted_values(b))
                << label << " slice " << k << ": the first window gives the same image";
        }
    }
    std::printf(
        "[ peer ] %s: %zu slices, %d with a window other than the first slice's: each "
        "equals dcm2pnm +Wi 1 on its own file\n",
        label, it->slices.size(), differing);
    EXPECT_GT(differing, 0) << label;
}

}  // namespace

TEST(PeerDcm2pnm, FileWindowOfOneSliceIsThatSlicesOwn) {
    if (!planecast::testing::have("dcm2pnm")) GTEST_SKIP() << "dcm2pnm not installed";
    if (!planecast::testing::have("dcmodify")) GTEST_SKIP() << "dcmodify not installed";
    const fs::path tmp = work_dir() / "own_window";
    fs::create_directories(tmp / "study");
    // A phantom study whose slices store WindowWidth 100 or 85 (as the GE series of issue 11)
    const auto scene = planecast::phantom::parse_scene(
        R"({"phantom": "head", "geometry": {"extent": [64, 64, 6], "spacing": [3.5, 3.5, 5]},
            "storage": {"rescale_intercept": -1024}})",
        "own-window", "own-window");
    dicom::write_study(scene, tmp / "study", 2);
    int n = 0;
    for (const auto& e : fs::directory_iterator(tmp / "study")) {
        const std::string width = n++ % 3 == 0 ? "85" : "100";
        ASSERT_EQ(run({"dcmodify", "-nb", "-m", "(0028,1051)=" + width, "-m", "(0028,1050)=40",
                       e.path().string()}),
                  0);
    }
    expect_own_window(tmp / "study", "axial", tmp, "phantom");
    // shared/dicom's series with per-slice windows are J2K (no codec in DCMTK's free dcm2pnm)
    // or Enhanced MR (dcm2pnm reads no Frame VOI LUT), so the phantom is the peer case here
    fs::remove_all(tmp);
}
