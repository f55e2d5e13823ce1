// SPDX-License-Identifier: Apache-2.0 — libs/cohort/src/cohort_internal.hpp: helpers shared by
// the cohort sources (files, hashing, child processes).
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace planecast::cohort::detail {

/// 16 hex digits of FNV-1a-64 of `text`.
std::string hash_hex(std::string_view text);
/// The content key of a task: its files' paths, sizes and mtimes, and the report options.
std::string content_key(const std::vector<std::filesystem::path>& files,
                        const std::vector<std::string>& report_args,
                        std::uintmax_t* bytes = nullptr);
/// A CSV field, quoted when it holds a comma, quote or newline.
std::string csv_field(const std::string& text);
std::string slurp(const std::filesystem::path& file);
/// Writes `text` to a temporary sibling and renames it into place (core::AtomicOutput).
void write_atomic(const std::filesystem::path& file, const std::string& text);

/// Starts `argv` (argv[0] a path or a name looked up in PATH) with stdout and stderr sent to
/// `log` (appended; /dev/null when empty) and `env` added to the environment. Returns the pid.
int spawn(const std::vector<std::string>& argv, const std::filesystem::path& log,
          const std::map<std::string, std::string>& env = {});
/// Waits for `pid`; its exit code, or -(signal) when a signal ended it.
int wait_for(int pid);
/// Runs `argv` to completion; its exit code and stdout+stderr.
int capture(const std::vector<std::string>& argv, std::string& output);

}  // namespace planecast::cohort::detail
