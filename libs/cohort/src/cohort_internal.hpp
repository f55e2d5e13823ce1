// SPDX-License-Identifier: Apache-2.0 — libs/cohort/src/cohort_internal.hpp: helpers shared by
// the cohort sources (files, hashing, child processes).
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <set>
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

// Slurm (slurm.cpp): the commands' outputs read, the arrays cut

/// The job id in `sbatch --parsable` output ("123" or "123;cluster"); Error{Unsupported}
/// "sbatch failed (exit N): FIRST LINE" for an exit code != 0 or anything else printed.
std::string parse_sbatch_id(int exit_code, const std::string& output);
/// MaxArraySize from `scontrol show config` (Slurm's default 1001 when absent or on failure).
std::size_t parse_max_array_size(int exit_code, const std::string& text);
/// `todo` cut into consecutive arrays of at most `shard` tasks (the cluster's MaxArraySize).
std::vector<std::vector<int>> split_arrays(const std::vector<int>& todo, std::size_t shard);
/// An array's task list: one plan index per line; line SLURM_ARRAY_TASK_ID+1 is the task's.
std::string task_list(const std::vector<int>& tasks);

/// What `squeue --noheader --jobs=… --states=PENDING,… --format=%F` said.
struct QueueAnswer {
    bool answered = false;         ///< false: no answer (controller down, timeout): ask again
    std::set<std::string> active;  ///< job ids (an array's job id) still queued or running
    std::string error;             ///< when not answered: squeue's first line
};
/// Reads squeue's exit code and output; "Invalid job id specified" (every job purged) is the
/// answer "none active".
QueueAnswer parse_squeue(int exit_code, const std::string& output);
/// squeue about `jobs`, asked again with a doubling pause (from `first_pause`, at most 60 s)
/// while the controller does not answer, for up to `retry_seconds`; then Error{Unsupported}
/// in one line saying the jobs may still run and no summary was written.
QueueAnswer query_queue(const std::vector<std::string>& jobs, double retry_seconds,
                        double first_pause);

}  // namespace planecast::cohort::detail
