// SPDX-License-Identifier: Apache-2.0 — planecast/core/process.hpp: the one way planecast starts
// another program (Chromium, gnuplot, sbatch, a child of the cohort pool): an argv vector, no
// shell, so no path is ever quoted or parsed (issue 25). docs/architecture.md.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace planecast::core {

/// What to start and where its streams go. stdin is always /dev/null.
struct ProcessSpec {
    /// argv[0]: a path (holding a '/') or a name looked up on PATH (find_executable).
    std::vector<std::string> argv{};
    std::filesystem::path stdout_file{};       ///< empty: discarded (/dev/null)
    bool append = false;                       ///< append to stdout_file instead of truncating it
    bool stderr_to_stdout = true;              ///< stderr goes where stdout goes, else:
    std::filesystem::path stderr_file{};       ///< stderr's file (empty: discarded)
    std::filesystem::path cwd{};               ///< the child's working directory (empty: ours)
    std::map<std::string, std::string> env{};  ///< added to (or replacing in) our environment
    /// Wall-clock limit in seconds (0: none). When it passes, the child's process group (the
    /// child leads a group of its own) gets SIGTERM, then SIGKILL 2 s later.
    double time_limit_seconds = 0.0;
};

/// How a child ended.
struct ProcessResult {
    int exit_code = -1;               ///< its exit status when it exited (else -1)
    int signal = 0;                   ///< the signal that ended it (0: it exited)
    bool timed_out = false;           ///< ended by the time limit
    double time_limit_seconds = 0.0;  ///< the limit that was set (for describe())
    bool ok() const noexcept { return signal == 0 && !timed_out && exit_code == 0; }
    /// "exit status 3", "killed by signal 11 (Segmentation fault)", "stopped after the
    /// time limit of 180 s".
    std::string describe() const;
};

/// The absolute path of the executable `name` (a name holding a '/' is checked as given, else
/// each folder of PATH in turn, as execvp does), or nullopt. The shell's `command -v`, without
/// a shell.
std::optional<std::filesystem::path> find_executable(std::string_view name);

/// Starts `spec` (posix_spawn, no shell) and returns its pid; the caller waits with
/// wait_process() (or waitpid and process_result). Throws Error{InputMissing} "NAME: not found
/// on PATH" / "NAME: cannot be started: …", Error{WriteFailed} when stdout_file cannot be
/// opened. `time_limit_seconds` is honoured only by run_process.
int spawn_process(const ProcessSpec& spec);
/// Waits for `pid` (from spawn_process); no time limit.
ProcessResult wait_process(int pid);
/// A waitpid status as a ProcessResult.
ProcessResult process_result(int wait_status) noexcept;

/// Starts `spec` and waits for it, honouring its time limit.
ProcessResult run_process(const ProcessSpec& spec);
/// As run_process, with stdout (and stderr when stderr_to_stdout) returned in `output`
/// (through a temporary file; spec.stdout_file is ignored).
ProcessResult run_capture(ProcessSpec spec, std::string& output);

}  // namespace planecast::core
