// SPDX-License-Identifier: Apache-2.0 — planecast/testing/process.hpp (planecast_testing): run an
// app as a process and read what it wrote, for the end-to-end tests.
#pragma once

#include <filesystem>
#include <initializer_list>
#include <string>
#include <vector>

namespace planecast::testing {

struct Outcome {
    int code = -1;    ///< exit code; -1 when the process did not exit normally
    std::string out;  ///< stdout and stderr together
};

/// Runs `argv` (core::run_process: no shell; argv[0] a path or a name on PATH), stdout and
/// stderr captured together; code -1 (and the error in `out`) when it cannot be started.
Outcome run_argv(const std::vector<std::string>& argv);
/// Runs `argv`, stdout and stderr together into the file `log`; returns the exit code, -1 when
/// the process did not exit normally or could not be started.
int run_argv(const std::vector<std::string>& argv, const std::filesystem::path& log);
/// Runs the test's own command line `command` as `sh -c command` (for pipelines and
/// redirections the test composes), stdout and stderr captured together.
Outcome run(const std::string& command);
/// As above, stdout and stderr together into the file `log`; returns the exit code, -1 when
/// the process did not exit normally.
int run(const std::string& command, const std::filesystem::path& log);
/// True when `tool` is a program on the PATH (core::find_executable; no shell).
bool have(const std::string& tool);
/// `p` single-quoted for the shell (a single quote inside written as '\'').
std::string q(const std::filesystem::path& p);
/// The parts joined by single spaces.
std::string cmd(std::initializer_list<std::string> parts);
/// The bytes of a file (empty when it cannot be read).
std::string bytes_of(const std::filesystem::path& p);

}  // namespace planecast::testing
