// SPDX-License-Identifier: Apache-2.0 — testing/phantom/run_tool.hpp: run a command line, capture
// its output and exit status (core::run_capture); find tools on PATH (tests skip when one is
// missing).
#pragma once

#include <filesystem>
#include <string>

#include <planecast/core/process.hpp>

namespace planecast::test {

struct RunResult {
    int status = -1;     ///< exit code, or -1 when it did not exit normally
    std::string output;  ///< stdout (and stderr when merged)
};

/// Runs the test's command line `command` as `sh -c command` through the one process runner
/// (core::run_capture); `merge_stderr` keeps stderr in the output (else it is discarded).
inline RunResult run(const std::string& command, bool merge_stderr = true) {
    RunResult r;
    core::ProcessSpec spec;
    spec.argv = {"sh", "-c", command};
    spec.stderr_to_stdout = merge_stderr;
    const core::ProcessResult p = core::run_capture(spec, r.output);
    r.status = p.signal == 0 ? p.exit_code : -1;
    return r;
}

/// The path in single quotes for /bin/sh, a single quote inside written as '\'' (built by
/// append: GCC 12 warns falsely, -Wrestrict, on "'" + std::string).
inline std::string quote(const std::filesystem::path& p) {
    std::string s(1, '\'');
    for (const char c : p.string()) {
        if (c == '\'')
            s.append("'\\''");
        else
            s.push_back(c);
    }
    s.push_back('\'');
    return s;
}

/// True when `tool` is a program on the PATH (no shell).
inline bool on_path(const std::string& tool) { return core::find_executable(tool).has_value(); }

inline std::filesystem::path phantom_binary() {
    return std::filesystem::path(PLANECAST_BINARY_DIR) / "bin" / "planecast-phantom";
}

}  // namespace planecast::test
