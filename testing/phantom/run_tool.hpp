// SPDX-License-Identifier: Apache-2.0 — testing/phantom/run_tool.hpp: run a command line, capture
// its output and exit status; find tools on PATH (tests skip when one is missing).
#pragma once

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>

#include <sys/wait.h>

namespace planecast::test {

struct RunResult {
    int status = -1;     ///< exit code, or -1 when it did not exit normally
    std::string output;  ///< stdout (and stderr when merged)
};

/// Runs `command` through /bin/sh; `merge_stderr` appends 2>&1.
inline RunResult run(const std::string& command, bool merge_stderr = true) {
    RunResult r;
    FILE* pipe = ::popen((command + (merge_stderr ? " 2>&1" : "")).c_str(), "r");
    if (!pipe) return r;
    char buf[4096];
    std::size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) r.output.append(buf, n);
    const int status = ::pclose(pipe);
    r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

/// The path in single quotes for /bin/sh (built by append: GCC 12 warns falsely, -Wrestrict,
/// on "'" + std::string).
inline std::string quote(const std::filesystem::path& p) {
    std::string s(1, '\'');
    s.append(p.string()).push_back('\'');
    return s;
}

inline bool on_path(const std::string& tool) {
    return run("command -v " + tool + " >/dev/null").status == 0;
}

inline std::filesystem::path phantom_binary() {
    return std::filesystem::path(PLANECAST_BINARY_DIR) / "bin" / "planecast-phantom";
}

}  // namespace planecast::test
