// SPDX-License-Identifier: Apache-2.0 — planecast/testing/chromium.hpp (planecast_testing): the
// report and cohort pages loaded in headless Chromium with no network (header-only: GoogleTest
// assertions).
#pragma once

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include <planecast/testing/process.hpp>

namespace planecast::testing {

/// Headless Chromium with every host unresolvable (nothing leaves the machine), a fresh profile
/// and `budget_ms` of virtual time; the mode (--dump-dom, --screenshot) and the URL follow.
inline std::string offline_chromium(int budget_ms) {
    std::string c =
        "chromium --headless --no-sandbox --disable-gpu --disable-background-networking "
        "--disable-component-update --disable-sync --no-first-run "
        "'--host-resolver-rules=MAP * ~NOTFOUND' --enable-logging=stderr --v=0 "
        "--virtual-time-budget=";
    return c.append(std::to_string(budget_ms)).append(" --user-data-dir=$(mktemp -d) ");
}

/// `file://` and the absolute path of `page`, single-quoted for the shell.
inline std::string file_url(const std::filesystem::path& page) {
    std::string u("'file://");
    return u.append(std::filesystem::absolute(page).string()).append(1, '\'');
}

/// A `size` ("W,H") screenshot of `page` into `shot` (Chromium's output in `log`): a PNG.
inline void expect_screenshot(int budget_ms, const std::filesystem::path& page,
                              const std::string& size, const std::filesystem::path& shot,
                              const std::filesystem::path& log) {
    ASSERT_EQ(run(offline_chromium(budget_ms) + "--window-size=" + size +
                      " --screenshot=" + q(shot) + " " + file_url(page),
                  log),
              0);
    const std::string png = bytes_of(shot);
    ASSERT_GT(png.size(), 1000u);
    EXPECT_EQ(png.substr(1, 3), "PNG");
}

}  // namespace planecast::testing
