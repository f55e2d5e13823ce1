// SPDX-License-Identifier: Apache-2.0 — apps/cohort/main.cpp: planecast-cohort, a cohort as one
// planecast-report task per study: plan, run (local pool or Slurm array), summary (docs/cohort.md).
#include <cstdio>
#include <filesystem>
#include <sstream>

#include <planecast/app/app.hpp>
#include <planecast/cohort/cohort.hpp>
#include <planecast/core/error.hpp>

namespace {

namespace fs = std::filesystem;
namespace cohort = planecast::cohort;

// planecast-report lies beside this executable (the build tree's bin/, or the install's)
fs::path self_exe() { return fs::read_symlink("/proc/self/exe"); }
fs::path report_exe() { return self_exe().parent_path() / "planecast-report"; }

std::vector<std::string> split(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string w; in >> w;) out.push_back(w);
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App cli{
        "Run planecast-report over a cohort, one task per study, on this machine or on "
        "a Slurm cluster; resumable; a de-identified cohort summary. Research use only.",
        "planecast-cohort"};
    cli.require_subcommand(1);
    std::string input, out, report_args;
    auto* plan = cli.add_subcommand("plan", "find the studies and write OUT/plan.json + plan.csv");
    plan->add_option("ROOT_OR_MANIFEST", input, "cohort folder, or a CSV listing folders")
        ->required();
    plan->add_option("--out", out, "cohort output folder")->required();
    plan->add_option("--report-args", report_args,
                     "options for every planecast-report (one string, e.g. \"--size 128\")");
    cohort::RunOptions ro;
    auto* run = cli.add_subcommand("run", "run every task that is new, changed or crashed");
    run->add_option("OUT", out, "cohort output folder (holds plan.json)")->required();
    run->add_option("--engine", ro.engine, "local or slurm")->capture_default_str();
    run->add_option("--jobs", ro.jobs,
                    "tasks at once (local: default all cores; slurm: the array's %K, default 64)");
    run->add_option("--partition", ro.partition, "slurm: sbatch --partition");
    run->add_option("--time", ro.time, "slurm: sbatch --time per task, e.g. 00:30:00");
    run->add_option("--mem", ro.mem, "slurm: sbatch --mem per task, e.g. 4G");
    run->add_flag("--wait", ro.wait, "slurm: wait (squeue) until the summary job has finished");
    run->add_option("--wait-timeout", ro.timeout_seconds, "slurm --wait: give up after S seconds");
    run->add_option("--slurm-retry", ro.slurm_retry_seconds,
                    "slurm: ask a failing squeue again for up to S seconds (controller restart)")
        ->capture_default_str();
    run->add_option("--report-threads", ro.report_threads, "threads per report (0: share cores)");
    run->add_flag("--retry-failed", ro.retry_failed, "also rerun studies whose input failed");
    auto* summary = cli.add_subcommand("summary", "write OUT/cohort.html, cohort.csv, cohort.json");
    summary->add_option("OUT", out, "cohort output folder")->required();
    int index = -1;
    std::string engine = "local";
    auto* task = cli.add_subcommand("task", "run one task of the plan (what the engines call)");
    task->add_option("OUT", out, "cohort output folder")->required();
    task->add_option("INDEX", index, "task index in plan.json")->required();
    task->add_option("--engine", engine, "recorded in status.json")->capture_default_str();

    return planecast::app::run(cli, argc, argv, [&] {
        if (*plan) {
            const auto p = cohort::make_plan(input, split(report_args));
            cohort::write_plan(p, out);
            std::printf("plan: %zu studies, %zu files ignored -> %s/plan.json\n", p.tasks.size(),
                        p.ignored.size(), out.c_str());
            return 0;
        }
        if (*run) {
            ro.self_exe = self_exe();
            ro.report_exe = report_exe();
            const auto r = cohort::run(out, ro);
            std::printf("run: %d tasks, %d skipped, %d ran", r.tasks, r.skipped, r.ran);
            if (ro.engine == "slurm" && !r.array_job.empty())
                std::printf(" (array job %s, summary job %s)", r.array_job.c_str(),
                            r.group_job.c_str());
            if (ro.engine == "local" || ro.wait)
                std::printf(": %d ok, %d failed in %.1f s", r.ok, r.failed, r.seconds);
            if (r.cohort_failed >= 0)
                std::printf("; cohort: %d ok, %d failed", r.cohort_ok, r.cohort_failed);
            std::printf("\n");
            return r.cohort_failed > 0 ? 1 : 0;  // 1: the run worked, some studies failed
        }
        if (*summary) {
            const auto s = cohort::write_summary(out);
            std::printf("summary: %d studies, %d ok, %d failed, %d pending -> %s/cohort.html\n",
                        s.studies, s.ok, s.failed, s.pending, out.c_str());
            return 0;
        }
        const auto s = cohort::run_task(out, index, report_exe(), engine);
        std::printf("%s: exit %d%s%s\n", s.key.c_str(), s.exit_code, s.error.empty() ? "" : ": ",
                    s.error.c_str());
        return s.exit_code == 0 ? 0 : 1;
    });
}
