// SPDX-License-Identifier: Apache-2.0 — libs/report/src/pdf.cpp: headless Chromium for the PDF,
// as an argv vector (core::run_process): no path is ever pasted into a command line.
#include "pdf.hpp"

#include <fstream>
#include <iterator>

#include <planecast/core/error.hpp>
#include <planecast/core/process.hpp>

namespace planecast::report::detail {

namespace fs = std::filesystem;

namespace {

constexpr double kChromiumSeconds = 180.0;

std::string trim(std::string s) {
    const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
    while (!s.empty() && blank(s.back())) s.pop_back();
    std::size_t b = 0;
    while (b < s.size() && blank(s[b])) ++b;
    return s.substr(b);
}

}  // namespace

void require_chromium(const std::string& chromium) {
    if (!core::find_executable(chromium))
        throw Error(Errc::Unsupported, chromium +
                                           ": not found; --pdf and --dicom-out need headless "
                                           "Chromium (Debian package chromium)");
}

std::string chromium_version(const std::string& chromium) {
    std::string out;
    try {
        core::ProcessSpec spec;
        spec.argv = {chromium, "--version"};
        spec.stderr_to_stdout = false;
        spec.time_limit_seconds = 60.0;
        if (!core::run_capture(spec, out).ok()) out.clear();
    } catch (const Error&) {
        out.clear();
    }
    out = trim(out);
    return out.empty() ? "not available" : out;
}

std::string file_url(const fs::path& file) {
    static const char* hex = "0123456789ABCDEF";
    std::string url = "file://";
    for (const unsigned char c : fs::absolute(file).string()) {
        const bool plain = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') ||
                           (c >= '0' && c <= '9') || c == '/' || c == '.' || c == '_' || c == '~' ||
                           c == '-';
        if (plain) {
            url += static_cast<char>(c);
        } else {
            url += '%';
            url += hex[c >> 4];
            url += hex[c & 15];
        }
    }
    return url;
}

std::string last_line(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    std::size_t end = text.size();
    for (;;) {
        const std::size_t nl = end == 0 ? std::string::npos : text.rfind('\n', end - 1);
        const std::size_t begin = nl == std::string::npos ? 0 : nl + 1;
        const std::string line = trim(text.substr(begin, end - begin));
        if (!line.empty()) return line.size() > 300 ? line.substr(0, 300) + "…" : line;
        if (begin == 0) return "";
        end = nl;
    }
}

std::string print_pdf(const std::string& chromium, const fs::path& out, const fs::path& scratch) {
    // Chromium reads and writes only in the scratch folder (the page is self-contained), so the
    // output folder's name reaches it nowhere; the PDF is copied in after
    const fs::path dir = scratch / "chromium";
    fs::create_directories(dir / "profile");
    const fs::path html = dir / "report.html", pdf = dir / "report.pdf", log = dir / "chromium.log";
    fs::copy_file(out / "report.html", html, fs::copy_options::overwrite_existing);
    core::ProcessSpec spec;
    // Nothing may leave the machine: every host is unresolvable
    spec.argv = {chromium,
                 "--headless",
                 "--no-sandbox",
                 "--disable-gpu",
                 "--disable-background-networking",
                 "--disable-component-update",
                 "--disable-sync",
                 "--no-first-run",
                 "--no-pdf-header-footer",
                 "--host-resolver-rules=MAP * ~NOTFOUND",
                 "--user-data-dir=" + fs::absolute(dir / "profile").string(),
                 "--print-to-pdf=" + fs::absolute(pdf).string(),
                 file_url(html)};
    spec.stdout_file = log;
    spec.time_limit_seconds = kChromiumSeconds;
    const core::ProcessResult r = core::run_process(spec);
    std::error_code ec;
    const bool written = fs::exists(pdf, ec) && fs::file_size(pdf, ec) > 0;
    if (!r.ok() || !written) {
        const std::string what = r.ok() ? "exit status 0 but no PDF written" : r.describe();
        const std::string line = last_line(log);
        throw Error(Errc::WriteFailed,
                    "report.pdf: headless Chromium failed (" + what +
                        (line.empty() ? "; its log is empty" : "; its log ends: " + line) + ")");
    }
    fs::copy_file(pdf, out / "report.pdf", fs::copy_options::overwrite_existing, ec);
    if (ec) throw Error(Errc::WriteFailed, "report.pdf: cannot write: " + ec.message());
    return "report.pdf";
}

}  // namespace planecast::report::detail
