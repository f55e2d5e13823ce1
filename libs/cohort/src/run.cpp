// SPDX-License-Identifier: Apache-2.0 — libs/cohort/src/run.cpp: the two engines. Local: a
// bounded pool of `planecast-cohort task` processes. Slurm: one job array (one study per array
// task) plus a group job that writes the summary, through sbatch/squeue only (SPEC §11).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "cohort_internal.hpp"
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <planecast/cohort/cohort.hpp>
#include <planecast/core/error.hpp>
#include <planecast/core/parallel.hpp>

namespace planecast::cohort {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The progress line: done/failed/left, rate, ETA (stderr, only when it is a terminal)
void progress(const RunResult& r, int left, double seconds) {
    if (!::isatty(2) || std::getenv("PLANECAST_QUIET")) return;
    const double rate = seconds > 0.0 ? 60.0 * (r.ok + r.failed) / seconds : 0.0;
    const double eta = rate > 0.0 ? 60.0 * left / rate : 0.0;
    std::fprintf(stderr, "\rcohort: %d done, %d failed, %d left, %.1f studies/min, ETA %.0f s   ",
                 r.ok, r.failed, left, rate, eta);
    if (left == 0) std::fputc('\n', stderr);
    std::fflush(stderr);
}

void count(RunResult& r, const fs::path& out, const Task& t) {
    const auto s = read_status(out, t.key);
    if (s && s->exit_code == 0 && s->content_key == t.content_key)
        ++r.ok;
    else
        ++r.failed;
}

RunResult run_local(const fs::path& out, const Plan& plan, const std::vector<int>& todo,
                    const RunOptions& o) {
    RunResult r;
    const auto t0 = Clock::now();
    const int jobs = std::max(1, o.jobs > 0 ? o.jobs : core::default_thread_count());
    // Each report gets its share of the cores, unless asked otherwise
    const int threads =
        o.report_threads > 0 ? o.report_threads : std::max(1, core::default_thread_count() / jobs);
    const std::map<std::string, std::string> env{{"PLANECAST_THREADS", std::to_string(threads)},
                                                 {"PLANECAST_QUIET", "1"}};
    std::map<int, int> running;  // pid → plan index
    std::size_t next = 0;
    while (next < todo.size() || !running.empty()) {
        while (next < todo.size() && static_cast<int>(running.size()) < jobs) {
            const Task& t = plan.tasks[static_cast<std::size_t>(todo[next])];
            fs::create_directories(out / "studies" / t.key);
            const int pid = detail::spawn({o.self_exe.string(), "task", out.string(),
                                           std::to_string(t.index), "--engine", "local"},
                                          out / "studies" / t.key / "task.log", env);
            running[pid] = t.index;
            ++next;
        }
        int status = 0;
        const int pid = ::waitpid(-1, &status, 0);
        if (pid < 0) break;
        const auto it = running.find(pid);
        if (it == running.end()) continue;
        const Task& t = plan.tasks[static_cast<std::size_t>(it->second)];
        running.erase(it);
        count(r, out, t);
        r.ran_keys.push_back(t.key);
        progress(r, static_cast<int>(todo.size() - next + running.size()), since(t0));
    }
    r.ran = static_cast<int>(todo.size());
    r.seconds = since(t0);
    return r;
}

// A job id from `sbatch --parsable`
std::string submit(const std::vector<std::string>& argv) {
    std::string output;
    const int rc = detail::capture(argv, output);
    return detail::parse_sbatch_id(rc, output);
}

// MaxArraySize of the cluster (`scontrol show config`; Slurm's default 1001 when unknown)
std::size_t max_array_size() {
    std::string text;
    const int rc = detail::capture({"scontrol", "show", "config"}, text);
    return detail::parse_max_array_size(rc, text);
}

// A numbered folder per submission: the task list, the two job scripts, the logs
fs::path submission_dir(const fs::path& out) {
    fs::path dir;
    for (int n = 1;; ++n) {
        char name[32];
        std::snprintf(name, sizeof name, "run-%04d", n);
        dir = out / "slurm" / name;
        std::error_code ec;
        if (fs::create_directories(dir, ec)) break;
        if (ec) throw Error(Errc::WriteFailed, dir.string() + ": " + ec.message());
    }
    return dir;
}

// The array task (line SLURM_ARRAY_TASK_ID+1 of its task list is the plan index) and the
// group step, both calling this executable; every path comes in as an argument of the script
// (sbatch passes them on), so none is ever quoted into shell text
void write_job_scripts(const fs::path& dir) {
    detail::write_atomic(dir / "task.sh",
                         "#!/bin/sh\n"
                         "# planecast-cohort array task: \"$1\" the task list (line "
                         "SLURM_ARRAY_TASK_ID+1 is the plan index),\n# \"$2\" planecast-cohort, "
                         "\"$3\" the cohort folder\nset -eu\n"
                         "i=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" \"$1\")\n"
                         "exec \"$2\" task \"$3\" \"$i\" --engine slurm\n");
    detail::write_atomic(dir / "summary.sh",
                         "#!/bin/sh\n# planecast-cohort group step: \"$1\" planecast-cohort, "
                         "\"$2\" the cohort folder\nexec \"$1\" summary \"$2\"\n");
}

// What one submission holds: OUT/slurm/run-NNNN/jobs.json, rewritten after every sbatch, so
// that a run that stops half-way (sbatch failing) leaves what it submitted for the next run
struct Submission {
    fs::path dir;
    std::vector<int> tasks;                     ///< the plan indices this submission runs
    std::vector<std::string> arrays;            ///< its arrays' job ids, in order
    std::vector<std::vector<int>> array_tasks;  ///< each array's plan indices
    std::vector<std::string> after;             ///< earlier arrays still queued, waited for
    std::string group;                          ///< the summary job (empty until submitted)
    void save() const {
        detail::write_atomic(
            dir / "jobs.json",
            nlohmann::ordered_json{{"array_job", arrays.empty() ? "" : arrays.front()},
                                   {"array_jobs", arrays},
                                   {"array_tasks", array_tasks},
                                   {"waits_for", after},
                                   {"group_job", group},
                                   {"complete", !group.empty()},
                                   {"tasks", tasks}}
                    .dump(2) +
                "\n");
    }
};

// The arrays of at most `shard` tasks (the cluster's MaxArraySize), at most K tasks at once
// each; jobs.json is saved after each
void submit_arrays(Submission& sub, const fs::path& abs_out, std::size_t shard,
                   const RunOptions& o) {
    const int k = std::max(1, o.jobs > 0 ? o.jobs : 64);
    const std::vector<std::vector<int>> parts = detail::split_arrays(sub.tasks, shard);
    for (std::size_t n = 0; n < parts.size(); ++n) {
        char name[32];
        std::snprintf(name, sizeof name, "tasks-%04zu.txt", n + 1);
        detail::write_atomic(sub.dir / name, detail::task_list(parts[n]));
        std::vector<std::string> array{
            "sbatch",
            "--parsable",
            "--job-name=planecast-cohort",
            "--array=0-" + std::to_string(parts[n].size() - 1) + "%" + std::to_string(k),
            "--output=" + (sub.dir / ("task-" + std::to_string(n + 1) + "-%a.log")).string(),
            "--chdir=" + abs_out.string()};
        if (!o.partition.empty()) array.push_back("--partition=" + o.partition);
        if (!o.time.empty()) array.push_back("--time=" + o.time);
        if (!o.mem.empty()) array.push_back("--mem=" + o.mem);
        if (o.report_threads > 0) {
            array.push_back("--cpus-per-task=" + std::to_string(o.report_threads));
            array.push_back("--export=ALL,PLANECAST_THREADS=" + std::to_string(o.report_threads));
        }
        array.push_back((sub.dir / "task.sh").string());
        array.push_back((sub.dir / name).string());
        array.push_back(o.self_exe.string());
        array.push_back(abs_out.string());
        sub.arrays.push_back(submit(array));
        sub.array_tasks.push_back(parts[n]);
        sub.save();
    }
}

// The group job after every array (this submission's and the earlier ones still queued),
// whatever their outcome
std::string submit_group(const Submission& sub, const fs::path& abs_out, const RunOptions& o) {
    std::string dependency = "afterany";
    for (const auto& a : sub.after) dependency += ":" + a;
    for (const auto& a : sub.arrays) dependency += ":" + a;
    std::vector<std::string> group{"sbatch",
                                   "--parsable",
                                   "--job-name=planecast-cohort-summary",
                                   "--dependency=" + dependency,
                                   "--output=" + (sub.dir / "summary.log").string(),
                                   "--chdir=" + abs_out.string()};
    if (!o.partition.empty()) group.push_back("--partition=" + o.partition);
    group.push_back((sub.dir / "summary.sh").string());
    group.push_back(o.self_exe.string());
    group.push_back(abs_out.string());
    return submit(group);
}

// Wait: squeue lists the jobs until they leave the queue. A failing squeue (controller
// restarting, timing out) is asked again for --slurm-retry seconds, never read as "done"
void wait_for_jobs(const RunResult& r, const std::vector<std::string>& jobs, const RunOptions& o,
                   Clock::time_point t0) {
    for (;;) {
        const detail::QueueAnswer a =
            detail::query_queue(jobs, o.slurm_retry_seconds, o.poll_seconds);
        if (a.active.empty()) return;
        if (o.timeout_seconds > 0 && since(t0) > o.timeout_seconds) {
            std::string list;
            for (const auto& j : jobs) list += (list.empty() ? "" : ",") + j;
            throw Error(Errc::Internal, "jobs " + list + " still queued after " +
                                            std::to_string(o.timeout_seconds) + " s");
        }
        std::this_thread::sleep_for(std::chrono::duration<double>(o.poll_seconds));
        progress(r, 0, since(t0));
    }
}

// Arrays of earlier submissions (OUT/slurm/run-*/jobs.json, complete or cut short) that squeue
// still lists, and their plan indices: those tasks are not submitted again, and the new
// summary job waits for those arrays too
struct InFlight {
    std::vector<std::string> arrays;
    std::set<int> tasks;
};
InFlight in_flight(const fs::path& out, const RunOptions& o) {
    std::map<std::string, std::vector<int>> known;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(out / "slurm", ec)) {
        try {
            const auto j = nlohmann::json::parse(detail::slurp(e.path() / "jobs.json"));
            const auto& ids = j.at("array_jobs");
            for (std::size_t i = 0; i < ids.size(); ++i)
                known[ids[i].get<std::string>()] = j.contains("array_tasks")
                                                       ? j["array_tasks"][i].get<std::vector<int>>()
                                                       : j.at("tasks").get<std::vector<int>>();
        } catch (const nlohmann::json::exception&) {
            // no jobs.json (nothing was submitted) or an unreadable one: nothing in flight
        }
    }
    InFlight f;
    if (known.empty()) return f;
    std::vector<std::string> ids;
    for (const auto& [id, tasks] : known) ids.push_back(id);
    const detail::QueueAnswer a = detail::query_queue(ids, o.slurm_retry_seconds, o.poll_seconds);
    for (const auto& [id, tasks] : known)
        if (a.active.count(id)) {
            f.arrays.push_back(id);
            f.tasks.insert(tasks.begin(), tasks.end());
        }
    return f;
}

RunResult run_slurm(const fs::path& out, const Plan& plan, const std::vector<int>& todo,
                    const InFlight& flying, const RunOptions& o) {
    RunResult r;
    const auto t0 = Clock::now();
    Submission sub;
    sub.dir = submission_dir(out);
    sub.tasks = todo;
    sub.after = flying.arrays;
    // Arrays of at most MaxArraySize tasks (the cluster's limit, default 1001): line
    // SLURM_ARRAY_TASK_ID+1 of the array's task list is the plan index it runs
    const std::size_t shard = todo.empty() ? 1 : std::max<std::size_t>(1, max_array_size());
    const fs::path abs_out = fs::absolute(out);
    write_job_scripts(sub.dir);
    try {
        submit_arrays(sub, abs_out, shard, o);
        sub.group = submit_group(sub, abs_out, o);
    } catch (const Error& e) {
        sub.save();
        throw Error(e.code(), std::string(e.what()) + "; " + std::to_string(sub.arrays.size()) +
                                  " array(s) were submitted (" + (sub.dir / "jobs.json").string() +
                                  "): the next run waits for them and submits the rest");
    }
    sub.save();
    r.array_job = sub.arrays.empty() ? "" : sub.arrays.front();
    r.group_job = sub.group;
    r.ran = static_cast<int>(todo.size());
    if (!o.wait) return r;
    std::vector<std::string> jobs = sub.after;
    jobs.insert(jobs.end(), sub.arrays.begin(), sub.arrays.end());
    jobs.push_back(sub.group);
    wait_for_jobs(r, jobs, o, t0);
    for (const int i : todo) {
        count(r, out, plan.tasks[static_cast<std::size_t>(i)]);
        r.ran_keys.push_back(plan.tasks[static_cast<std::size_t>(i)].key);
    }
    RunResult all;
    for (const auto& t : plan.tasks) count(all, out, t);
    r.cohort_ok = all.ok;
    r.cohort_failed = all.failed;
    r.seconds = since(t0);
    return r;
}

}  // namespace

RunResult run(const fs::path& out, const RunOptions& o) {
    if (o.engine != "local" && o.engine != "slurm")
        throw Error(Errc::Usage, "--engine: \"" + o.engine + "\" (local or slurm)");
    Plan plan = read_plan(out);
    // Inputs touched since the plan: new content keys (a new or removed file needs `plan`)
    bool changed = false;
    for (auto& t : plan.tasks) {
        const std::string key = detail::content_key(t.files, plan.report_args, &t.bytes);
        changed |= key != t.content_key;
        t.content_key = key;
    }
    if (changed) write_plan(plan, out);
    // Slurm: tasks of arrays still queued from an earlier run are not submitted twice
    const InFlight flying = o.engine == "slurm" ? in_flight(out, o) : InFlight{};
    std::vector<int> todo;
    for (const auto& t : plan.tasks)
        if (!flying.tasks.count(t.index) && needs_run(out, t, o.retry_failed))
            todo.push_back(t.index);
    RunResult r;
    if (o.engine == "local" && !todo.empty()) r = run_local(out, plan, todo, o);
    // A summary job is submitted also when only earlier arrays are still queued
    if (o.engine == "slurm" && (!todo.empty() || !flying.arrays.empty()))
        r = run_slurm(out, plan, todo, flying, o);
    r.tasks = static_cast<int>(plan.tasks.size());
    r.skipped = r.tasks - static_cast<int>(todo.size());
    // The group step: the local engine (and a Slurm run with nothing queued) writes it here
    if (o.engine == "local" || (todo.empty() && flying.arrays.empty())) {
        const SummaryResult s = write_summary(out);
        r.cohort_ok = s.ok;
        r.cohort_failed = s.failed;
    }
    return r;
}

}  // namespace planecast::cohort
