// SPDX-License-Identifier: Apache-2.0 — planecast/cohort/cohort.hpp: a cohort as one task per
// study (SPEC §11): plan (find the studies, key their inputs), run (a bounded local process pool
// or a Slurm job array), summary (cohort.html/csv/json). docs/cohort.md.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace planecast::cohort {

/// One task: one study (StudyInstanceUID), wherever its files lie.
struct Task {
    int index = 0;
    std::string key;          ///< pseudonymous study key (report::pseudonym_key of the UID)
    std::string content_key;  ///< hash of file list, sizes, mtimes and the report options
    std::vector<std::filesystem::path> files;    ///< absolute, sorted
    std::vector<std::filesystem::path> folders;  ///< distinct parent folders, sorted
    std::uintmax_t bytes = 0;
    std::string modalities;  ///< e.g. "CT,SR" (distinct, sorted)
};

/// A file the plan did not assign to a study, and why.
struct Ignored {
    std::filesystem::path file;
    std::string reason;
};

struct Plan {
    std::vector<std::filesystem::path> inputs;  ///< the root or the manifest's folders
    std::vector<std::string> report_args;       ///< passed to planecast-report for every task
    std::vector<Task> tasks;                    ///< sorted by key
    std::vector<Ignored> ignored;
};

/// Walks `input` (a folder, searched recursively, or a CSV manifest whose first column lists
/// folders, relative to the manifest; a header line "folder" is allowed), reads every file's
/// header and groups files by StudyInstanceUID. Throws Error{InputMissing} for a missing input,
/// Error{BadInput} for a bad manifest line.
Plan make_plan(const std::filesystem::path& input, const std::vector<std::string>& report_args,
               int threads = 0);

/// OUT/plan.json and OUT/plan.csv (atomically). plan.json names input paths: it is the run's
/// own bookkeeping, not a de-identified output.
void write_plan(const Plan& plan, const std::filesystem::path& out);
/// Reads OUT/plan.json; Error{InputMissing} / Error{BadInput}.
Plan read_plan(const std::filesystem::path& out);

/// The result of one task, OUT/studies/KEY/status.json (written atomically by run_task).
struct Status {
    std::string key, content_key;
    int exit_code = -1;    ///< planecast-report's exit code; -1: killed by a signal
    std::string error;     ///< one line (empty on success)
    double seconds = 0.0;  ///< wall time of planecast-report
    std::string engine;    ///< "local" or "slurm"
};
std::optional<Status> read_status(const std::filesystem::path& out, const std::string& key);

/// Whether `task` must run: no status, another content key, or a failure that is not the
/// input's (exit code 70, a signal, no report). Input failures (exit 2..8) are results: they
/// rerun only when the inputs change, or with `retry_failed`.
bool needs_run(const std::filesystem::path& out, const Task& task, bool retry_failed);

/// Runs task `index` of OUT's plan: stages the study's files as symbolic links in a scratch
/// folder, runs `report_exe` into OUT/studies/KEY/report, writes its log and status.json.
/// Never throws for a failed study; returns its status.
Status run_task(const std::filesystem::path& out, int index,
                const std::filesystem::path& report_exe, const std::string& engine);

struct RunOptions {
    std::string engine = "local";  ///< "local" or "slurm"
    int jobs = 0;                  ///< concurrent tasks (0: core::default_thread_count())
    bool retry_failed = false;
    bool wait = false;                 ///< slurm: wait for the array and the summary job
    std::string partition, time, mem;  ///< slurm: sbatch --partition/--time/--mem
    std::filesystem::path self_exe;    ///< planecast-cohort (the local pool and job script)
    std::filesystem::path report_exe;  ///< planecast-report
    int report_threads = 0;            ///< PLANECAST_THREADS of each task (0: unset)
    double poll_seconds = 2.0;         ///< slurm --wait: squeue polling interval
    double timeout_seconds = 0.0;      ///< slurm --wait: give up after (0: never)
    /// slurm: how long squeue may keep failing (slurmctld restarting, a controller timeout)
    /// before the run gives up with one line; it never takes a failure for "finished"
    double slurm_retry_seconds = 600.0;
};

struct RunResult {
    int tasks = 0, skipped = 0, ran = 0, ok = 0, failed = 0;
    double seconds = 0.0;
    std::string array_job, group_job;  ///< slurm job ids (empty for local)
    std::vector<std::string> ran_keys;
    int cohort_ok = -1, cohort_failed = -1;  ///< whole cohort after the run (-1: not known yet)
};

/// Runs every task that needs_run(): locally in a bounded process pool (each task a child
/// `planecast-cohort task OUT I`), then writes the summary; or as `sbatch --array=0-(N-1)%K`
/// plus a group job (--dependency=afterany) that writes the summary.
RunResult run(const std::filesystem::path& out, const RunOptions& options);

/// Per-study rows and totals of the summary.
struct SummaryResult {
    int studies = 0, ok = 0, failed = 0, pending = 0;
    std::vector<std::string> outputs;  ///< cohort.html, cohort.csv, cohort.json
};
/// OUT/cohort.html (self-contained, de-identified), cohort.csv and cohort.json, atomically.
SummaryResult write_summary(const std::filesystem::path& out);

}  // namespace planecast::cohort
