// SPDX-License-Identifier: Apache-2.0 — libs/window/test/request_test.cpp: planecast-window's
// request checks (shared with the Python module's window()), and the windowed plane they give.
#include <string>

#include <gtest/gtest.h>

#include <planecast/core/error.hpp>
#include <planecast/core/volume.hpp>
#include <planecast/window/request.hpp>

namespace pw = planecast::window;
using planecast::Errc;
using planecast::Error;

namespace {

std::string usage_error(const pw::WindowRequest& r) {
    try {
        pw::check_request(r, pw::WindowPresets{});
    } catch (const Error& e) {
        return e.code() == Errc::Usage ? std::string(e.what()) : std::string("(not usage)");
    }
    return {};
}

// A 4 x 3 x 2 ramp: value = 10·i + 100·j + 1000·k HU
planecast::core::Volume ramp() {
    planecast::core::Geometry g;
    g.extent = {4, 3, 2};
    g.spacing = {0.5, 0.5, 1.0};
    auto v = planecast::core::Volume::make_int16(g);
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 3; ++j)
            for (int i = 0; i < 4; ++i) v.set(i, j, k, 10.0 * i + 100.0 * j + 1000.0 * k);
    return v;
}

pw::WindowRequest with_window(const std::string& wl) {
    pw::WindowRequest r;
    r.wl.emplace(wl);
    return r;
}

}  // namespace

TEST(WindowRequest, OptionsAreCheckedNamingTheFlag) {
    EXPECT_EQ(usage_error(with_window("80,40")), "");
    pw::WindowRequest b = with_window("80,40");
    b.bits = 12;
    EXPECT_EQ(usage_error(b), "--bits 12: must be 8 or 16");
    pw::WindowRequest m = with_window("80,40");
    m.montage = 0;
    EXPECT_EQ(usage_error(m), "--montage 0: must be >= 1");
    pw::WindowRequest f = with_window("80,40");
    f.function = "cubic";
    EXPECT_EQ(usage_error(f), "--function cubic: expected linear, linear-exact or sigmoid");
    EXPECT_EQ(usage_error(with_window("80;40")), "--window 80;40: expected W,L (e.g. 80,40)");
    EXPECT_EQ(usage_error(pw::WindowRequest{}),
              "one of --preset, --window or --file-window is required");
    pw::WindowRequest two = with_window("80,40");
    two.file_window = 0;
    EXPECT_EQ(usage_error(two), "only one of preset, window or file_window may be given");
    pw::WindowRequest n;
    n.wl_values = {{0.5, 40.0}};  // LINEAR needs W >= 1
    EXPECT_EQ(usage_error(n),
              "--window 0.5,40: window width 0.500000 is invalid (LINEAR needs W >= 1)");
}

TEST(WindowRequest, NumericWindowIsTheTextWindow) {
    pw::WindowRequest text = with_window("350,50"), numbers;
    numbers.wl_values = {{350.0, 50.0}};
    text.function = numbers.function = "sigmoid";
    text.slice = numbers.slice = "0";  // 0 .. 330 HU: inside the window
    const pw::CheckedRequest a = pw::check_request(text, pw::WindowPresets{});
    const pw::CheckedRequest b = pw::check_request(numbers, pw::WindowPresets{});
    EXPECT_EQ(a.label, "--window 350,50");
    EXPECT_EQ(b.label, a.label);
    EXPECT_EQ(b.window.center, 50.0);
    EXPECT_EQ(b.window.width, 350.0);
    EXPECT_EQ(b.window.function, pw::VoiFunction::Sigmoid);
    EXPECT_EQ(a.window.center, b.window.center);
    EXPECT_EQ(a.window.width, b.window.width);

    const auto v = ramp();
    const pw::WindowedImage wa = pw::window_image(v, {}, a, "ramp");
    const pw::WindowedImage wb = pw::window_image(v, {}, b, "ramp");
    EXPECT_EQ(wa.grey.pixels, wb.grey.pixels);
    ASSERT_EQ(wa.grey.pixels.size(), 12u);
    EXPECT_LT(wa.grey.pixels.front(), wa.grey.pixels.back());
    EXPECT_EQ(wa.params, wb.params);
    EXPECT_NE(wa.params.find("W=350 L=50 function=sigmoid"), std::string::npos) << wa.params;
}

TEST(WindowRequest, FileWindowNeedsTheSeriesWindows) {
    pw::WindowRequest r;
    r.file_window = 1;
    const pw::CheckedRequest c = pw::check_request(r, pw::WindowPresets{});
    const auto v = ramp();
    try {
        pw::window_image(v, {}, c, "in.nrrd");
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), Errc::Usage);
        EXPECT_EQ(std::string(e.what()),
                  "in.nrrd: --file-window needs a DICOM series folder (a volume file carries no "
                  "window)");
    }
    pw::StoredWindows s;
    s.dicom = true;
    s.centers = {40.0};
    s.widths = {400.0};
    try {
        pw::window_image(v, s, c, "dir");
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()), "dir: --file-window 1: the file has 1 window(s), 0..0");
    }
    r.file_window = 0;
    const pw::WindowedImage w = pw::window_image(v, s, pw::check_request(r, {}), "dir");
    EXPECT_NE(w.params.find("W=400 L=40"), std::string::npos) << w.params;
    EXPECT_NE(w.params.find("file-window=0@slice0"), std::string::npos) << w.params;
}
