// SPDX-License-Identifier: Apache-2.0 — libs/report/src/pdf.hpp: the report's PDF, printed by
// headless Chromium started through core::run_process (argv, no shell: issue 25).
#pragma once

#include <filesystem>
#include <string>

namespace planecast::report::detail {

/// Error{Unsupported} naming `chromium` when it is neither a path to an executable nor a name
/// on PATH (checked before any work).
void require_chromium(const std::string& chromium);
/// `chromium --version`, trimmed; "not available" when it cannot be run.
std::string chromium_version(const std::string& chromium);
/// `file://` and the absolute path of `file`, every byte but [A-Za-z0-9/._~-] percent-encoded.
std::string file_url(const std::filesystem::path& file);
/// The last non-empty line of a text file (at most 300 characters), or "".
std::string last_line(const std::filesystem::path& file);
/// Prints OUT/report.html to OUT/report.pdf with headless Chromium (no network, a fresh
/// profile in `scratch`, 180 s at most); returns "report.pdf". Error{WriteFailed} saying how
/// Chromium ended and the last line of its log.
std::string print_pdf(const std::string& chromium, const std::filesystem::path& out,
                      const std::filesystem::path& scratch);

}  // namespace planecast::report::detail
