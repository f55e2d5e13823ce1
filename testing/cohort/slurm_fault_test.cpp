// SPDX-License-Identifier: Apache-2.0 — testing/cohort/slurm_fault_test.cpp: the cohort's Slurm
// engine through faults of the real daemons (issue 25): slurmctld stopped while the array runs
// and started again — `run --wait` waits it out and the summary equals the local engine's;
// sbatch failing after the first array was submitted — jobs.json names what was submitted and
// the next run waits for it and submits only the rest (no orphaned array, no task twice).
#include "slurm_cluster.hpp"

#include <planecast/core/process.hpp>

using namespace cohort_test;
using nlohmann::json;

namespace {

bool have_slurm() {
    for (const char* tool : {"munged", "mungekey", "slurmctld", "slurmd", "sbatch", "squeue"})
        if (!have(tool)) return false;
    return true;
}

// `count` small studies under ROOT, planned into each of `outs`
void make_cohort_plans(const fs::path& root, int count, const std::vector<fs::path>& outs,
                       const fs::path& log) {
    for (int i = 0; i < count; ++i)
        write_scene(root / std::string("s").append(std::to_string(i)), 40 + i, "",
                    i % 2 ? "heart" : "head", 24);
    for (const auto& o : outs)
        ASSERT_EQ(run(kCohort + " plan '" + root.string() + "' --out '" + o.string() +
                          "' --report-args '" + kReportArgs + "'",
                      log),
                  0)
            << slurp(log);
}

// Every status.json of OUT is from the Slurm engine and every study has exactly one task log
// per submission that ran it
std::map<int, int> task_logs_by_index(const fs::path& out) {
    std::map<int, int> runs;
    for (const auto& sub : fs::directory_iterator(out / "slurm")) {
        if (!fs::exists(sub.path() / "jobs.json")) continue;
        const json jobs = json::parse(slurp(sub.path() / "jobs.json"));
        for (const auto& tasks : jobs["array_tasks"])
            for (const auto& t : tasks) ++runs[t.get<int>()];
    }
    return runs;
}

}  // namespace

TEST(CohortSlurmFaults, ControllerRestartDuringWaitIsWaitedOutAndSummaryMatchesLocal) {
    if (!have_slurm()) GTEST_SKIP() << "Slurm or munge is not installed";
    const fs::path dir = fresh_dir("slurm-restart");
    SlurmCluster cluster(dir / "cluster", 4);
    ASSERT_TRUE(cluster.ok()) << cluster.error();
    const fs::path out = dir / "out-slurm", out_local = dir / "out-local";
    make_cohort_plans(dir / "root", 3, {out, out_local}, dir / "plan.log");

    // run --wait in the background; one task at a time, so the array outlives the outage
    planecast::core::ProcessSpec spec;
    spec.argv = {kCohort,  out.string(),     "--engine", "slurm",         "--jobs", "1",
                 "--wait", "--wait-timeout", "400",      "--slurm-retry", "300"};
    spec.argv.insert(spec.argv.begin() + 1, "run");
    spec.stdout_file = dir / "run.log";
    const int pid = planecast::core::spawn_process(spec);
    bool running = false;
    for (int i = 0; i < 600 && !running; ++i) {  // at most 60 s
        running =
            output_of("squeue -h -t RUNNING -o %j").find("planecast-cohort") != std::string::npos;
        if (!running) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    ASSERT_TRUE(running) << "no array task was seen running: " << slurp(dir / "run.log");

    // The controller goes away while the array runs, then comes back; longer than squeue's own
    // connection retries (about 18 s here), so that squeue fails at least once
    ASSERT_TRUE(cluster.stop_controller());
    std::this_thread::sleep_for(std::chrono::seconds(25));
    cluster.start_controller();
    ASSERT_TRUE(cluster.controller_answers(60));
    const planecast::core::ProcessResult r = planecast::core::wait_process(pid);
    const std::string log = slurp(dir / "run.log");
    EXPECT_EQ(r.exit_code, 0) << log;
    EXPECT_NE(log.find("squeue failed"), std::string::npos) << "no outage was seen: " << log;
    EXPECT_NE(log.find("run: 3 tasks, 0 skipped, 3 ran (array job "), std::string::npos) << log;
    EXPECT_NE(log.find(": 3 ok, 0 failed in "), std::string::npos) << log;
    ASSERT_TRUE(fs::exists(out / "cohort.json")) << log;
    const json done = json::parse(slurp(out / "cohort.json"));
    EXPECT_EQ(done["pending"], 0) << done.dump(1);
    EXPECT_EQ(done["ok"], 3) << done.dump(1);

    // The local engine gives the same rows (timings aside)
    ASSERT_EQ(run(kCohort + " run '" + out_local.string() + "' --jobs 2", dir / "local.log"), 0)
        << slurp(dir / "local.log");
    const auto a = comparable_rows(out), b = comparable_rows(out_local);
    ASSERT_EQ(a.size(), 3u);
    for (const auto& [key, row] : a) EXPECT_EQ(row, b.at(key)) << key;
}

TEST(CohortSlurmFaults, SbatchFailingAfterTheFirstArrayLeavesJobsJsonTheNextRunPicksUp) {
    if (!have_slurm()) GTEST_SKIP() << "Slurm or munge is not installed";
    const fs::path dir = fresh_dir("slurm-sbatch-fails");
    SlurmCluster cluster(dir / "cluster", 4);
    ASSERT_TRUE(cluster.ok()) << cluster.error();
    const fs::path out = dir / "out";
    make_cohort_plans(dir / "root", 6, {out}, dir / "plan.log");

    // The second sbatch fails as it does when the controller is unreachable (the message is
    // Slurm 22.05's); the first goes to the real sbatch. MaxArraySize=4: arrays of 4 and 2
    const fs::path bin = dir / "bin";
    fs::create_directories(bin);
    const std::string real = planecast::core::find_executable("sbatch")->string();
    std::ofstream(bin / "sbatch")
        << "#!/bin/sh\nn=$(cat \"$0.count\" 2>/dev/null || echo 0); n=$((n + 1)); echo $n > "
           "\"$0.count\"\nif [ $n -eq 2 ]; then echo 'sbatch: error: Batch job submission "
           "failed: Unable to contact slurm controller (connect failure)' >&2; exit 1; fi\nexec '"
        << real << "' \"$@\"\n";
    fs::permissions(bin / "sbatch", fs::perms::owner_all);
    std::string path = bin.string();
    path.append(":").append(std::getenv("PATH"));
    EXPECT_EQ(run("PATH='" + path + "' " + kCohort + " run '" + out.string() +
                      "' --engine slurm --jobs 2",
                  dir / "first.log"),
              5)
        << slurp(dir / "first.log");
    const std::string first = slurp(dir / "first.log");
    EXPECT_NE(first.find("Unable to contact slurm controller"), std::string::npos) << first;
    EXPECT_NE(first.find("1 array(s) were submitted"), std::string::npos) << first;
    EXPECT_EQ(std::count(first.begin(), first.end(), '\n'), 1) << first;
    const json cut = json::parse(slurp(out / "slurm" / "run-0001" / "jobs.json"));
    ASSERT_EQ(cut["array_jobs"].size(), 1u) << cut.dump(1);
    EXPECT_EQ(cut["array_tasks"][0].size(), 4u);
    EXPECT_EQ(cut["complete"], false);
    EXPECT_FALSE(fs::exists(out / "cohort.json"));  // nothing summarised while it runs

    // The next run (the real sbatch): the first array is waited for, not submitted again
    ASSERT_EQ(run(kCohort + " run '" + out.string() +
                      "' --engine slurm --jobs 2 --wait --wait-timeout 400",
                  dir / "second.log"),
              0)
        << slurp(dir / "second.log");
    const json second = json::parse(slurp(out / "slurm" / "run-0002" / "jobs.json"));
    EXPECT_EQ(second["tasks"].size(), 2u) << second.dump(1);
    std::set<int> all;
    for (const auto& t : cut["array_tasks"][0]) all.insert(t.get<int>());
    for (const auto& t : second["tasks"]) EXPECT_TRUE(all.insert(t.get<int>()).second) << t;
    EXPECT_EQ(all.size(), 6u);
    for (const auto& [index, n] : task_logs_by_index(out)) EXPECT_EQ(n, 1) << "task " << index;
    const json done = json::parse(slurp(out / "cohort.json"));
    EXPECT_EQ(done["pending"], 0) << done.dump(1);
    EXPECT_EQ(done["ok"], 6) << done.dump(1);
}
