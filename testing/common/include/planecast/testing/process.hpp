// SPDX-License-Identifier: Apache-2.0 — planecast/testing/process.hpp (planecast_testing): run an
// app as a process and read what it wrote, for the end-to-end tests.
#pragma once

#include <filesystem>
#include <initializer_list>
#include <string>

namespace planecast::testing {

struct Outcome {
    int code = -1;    ///< exit code; -1 when the process did not exit normally
    std::string out;  ///< stdout and stderr together
};

/// Runs `command` through the shell, stdout and stderr captured together.
Outcome run(const std::string& command);
/// Runs `command` through the shell, stdout and stderr together into the file `log`; returns
/// the exit code, -1 when the process did not exit normally.
int run(const std::string& command, const std::filesystem::path& log);
/// True when `tool` is a command on the PATH.
bool have(const std::string& tool);
/// `p` single-quoted for the shell (a path holding no single quote).
std::string q(const std::filesystem::path& p);
/// The parts joined by single spaces.
std::string cmd(std::initializer_list<std::string> parts);
/// The bytes of a file (empty when it cannot be read).
std::string bytes_of(const std::filesystem::path& p);

}  // namespace planecast::testing
