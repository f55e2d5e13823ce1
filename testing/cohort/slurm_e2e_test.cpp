// SPDX-License-Identifier: Apache-2.0 — testing/cohort/slurm_e2e_test.cpp: planecast-cohort with
// the Slurm engine (issue 16, acceptance 2) on a single-node cluster this fixture starts on
// 127.0.0.1 (munged, slurmctld -D, slurmd -D; temporary key, state, spool and ephemeral ports):
// the array runs through sbatch, the group job writes the summary, results equal the local
// engine's, and an array task cancelled with scancel while it runs is rerun alone.
#include "slurm_cluster.hpp"

using namespace cohort_test;
using nlohmann::json;

TEST(CohortSlurm, ArrayAndGroupJobMatchLocalAndCancelledTaskRerunsAlone) {
    for (const char* tool : {"munged", "mungekey", "slurmctld", "slurmd", "sbatch", "squeue"})
        if (!have(tool)) GTEST_SKIP() << tool << " is not installed (Debian slurm-wlm, munge)";
    const fs::path dir = fresh_dir("slurm");
    SlurmCluster cluster(dir / "cluster", 4);
    ASSERT_TRUE(cluster.ok()) << cluster.error();

    // A small cohort: five good studies (one tilted, one in two folders) and a corrupt one
    const fs::path root = dir / "root";
    std::vector<Study> studies;
    for (const int i : {1, 2, 3, 4}) {
        const std::string name = std::string("s").append(std::to_string(i));
        studies.push_back({name, write_scene(root / name, 20 + i,
                                             i == 2 ? "\"acquisition\": {\"tilt_deg\": 15}" : "",
                                             i % 2 ? "head" : "heart")});
    }
    studies.push_back({"shared", write_scene(root / "s4", 30)});
    Study bad{"corrupt", write_scene(root / "bad", 31), false};
    for (const auto& f : bad.files) fs::resize_file(f, fs::file_size(f) - 600);
    studies.push_back(bad);
    const fs::path out = dir / "out-slurm", out_local = dir / "out-local";
    for (const auto& o : {out, out_local})
        ASSERT_EQ(run(kCohort + " plan '" + root.string() + "' --out '" + o.string() +
                          "' --report-args '" + kReportArgs + "'",
                      dir / "plan.log"),
                  0)
            << slurp(dir / "plan.log");
    const json plan = json::parse(slurp(out / "plan.json"));
    ASSERT_EQ(plan["tasks"].size(), studies.size());

    // Submit without waiting; cancel array task 1 once squeue shows it running
    ASSERT_EQ(run(kCohort + " run '" + out.string() + "' --engine slurm --jobs 2", dir / "sub.log"),
              0)
        << slurp(dir / "sub.log");
    const json jobs = json::parse(slurp(out / "slurm" / "run-0001" / "jobs.json"));
    const std::string array = jobs["array_job"], group = jobs["group_job"];
    EXPECT_NE(slurp(dir / "sub.log").find("(array job " + array + ", summary job " + group + ")"),
              std::string::npos)
        << slurp(dir / "sub.log");
    ASSERT_EQ(jobs["tasks"].size(), studies.size());
    ASSERT_EQ(jobs["array_jobs"].size(), 2u);  // MaxArraySize=4: tasks 0-3, then 4-5
    const std::string all_jobs =
        array + "," + jobs["array_jobs"][1].get<std::string>() + "," + group;
    const int cancelled_index = jobs["tasks"][1].get<int>();
    bool cancelled = false;
    for (int i = 0; i < 300 && !cancelled; ++i) {
        const std::string running = output_of("squeue -h -r -j " + array + " -t RUNNING -o %K");
        if (("\n" + running).find("\n1\n") != std::string::npos) {
            // Cancelled at once: a small study's report takes ~0.3 s, so a pause here let the
            // task finish before scancel (seen failing: its status.json written, 6 of 6 done)
            cancelled = run("scancel " + array + "_1", dir / "scancel.log") == 0;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    ASSERT_TRUE(cancelled) << "array task 1 was never seen running: " << slurp(dir / "scancel.log");
    ASSERT_TRUE(wait_jobs(all_jobs, 180)) << "jobs still queued after 180 s";

    // The array ran through sbatch; the group job (afterany) wrote the summary anyway
    const std::string states = output_of("scontrol -o show job " + array);
    EXPECT_NE(states.find("JobName=planecast-cohort"), std::string::npos) << states;
    EXPECT_NE(states.find("ArrayTaskId=1 "), std::string::npos) << states;
    EXPECT_NE(states.find("JobState=CANCELLED"), std::string::npos) << states;
    EXPECT_NE(output_of("scontrol -o show job " + jobs["array_jobs"][1].get<std::string>())
                  .find("JobState=COMPLETED"),
              std::string::npos);
    ASSERT_TRUE(fs::exists(out / "cohort.json"))
        << slurp(out / "slurm" / "run-0001" / "summary.log");
    const json first = json::parse(slurp(out / "cohort.json"));
    EXPECT_EQ(first["pending"], 1) << first.dump(1);
    EXPECT_EQ(first["ok"].get<int>() + first["failed"].get<int>(),
              static_cast<int>(studies.size()) - 1);
    const std::string cancelled_key = plan["tasks"][cancelled_index]["key"];
    EXPECT_FALSE(fs::exists(out / "studies" / cancelled_key / "status.json"));
    for (const auto& t : plan["tasks"]) {
        if (t["key"] == cancelled_key) continue;
        const json st =
            json::parse(slurp(out / "studies" / t["key"].get<std::string>() / "status.json"));
        EXPECT_EQ(st["engine"], "slurm");
    }

    // The next run submits the cancelled task alone, and waits for it and the summary
    ASSERT_EQ(run(kCohort + " run '" + out.string() +
                      "' --engine slurm --jobs 2 --wait "
                      "--wait-timeout 180",
                  dir / "rerun.log"),
              1)  // 1: the corrupt study failed (its input), everything else is ok
        << slurp(dir / "rerun.log");
    EXPECT_NE(slurp(dir / "rerun.log")
                  .find("tasks, " + std::to_string(studies.size() - 1) + " skipped, 1 ran"),
              std::string::npos)
        << slurp(dir / "rerun.log");
    const json second = json::parse(slurp(out / "slurm" / "run-0002" / "jobs.json"));
    EXPECT_EQ(second["tasks"], json::array({cancelled_index}));
    EXPECT_TRUE(fs::exists(out / "studies" / cancelled_key / "status.json"));
    const json done = json::parse(slurp(out / "cohort.json"));
    EXPECT_EQ(done["pending"], 0);
    EXPECT_EQ(done["failed"], 1);

    // The local engine gives the same rows (timings aside)
    ASSERT_EQ(run(kCohort + " run '" + out_local.string() + "' --jobs 2", dir / "local.log"), 1)
        << slurp(dir / "local.log");
    const auto a = comparable_rows(out), b = comparable_rows(out_local);
    ASSERT_EQ(a.size(), studies.size());
    for (const auto& [key, row] : a) EXPECT_EQ(row, b.at(key)) << key;
}

// The benchmark of docs/cohort.md (only with PLANECAST_COHORT_BENCH=N studies set): N small
// phantoms, the local engine and the Slurm engine with 2 tasks at once, studies per minute and
// the per-task overhead (wall × 2 / N minus the mean planecast-report time).
TEST(CohortSlurm, Benchmark) {
    const char* n_text = std::getenv("PLANECAST_COHORT_BENCH");
    if (!n_text) GTEST_SKIP() << "set PLANECAST_COHORT_BENCH=100 to run the benchmark";
    const int n = std::atoi(n_text);
    const fs::path dir = fresh_dir("bench");
    SlurmCluster cluster(dir / "cluster");
    ASSERT_TRUE(cluster.ok()) << cluster.error();
    const fs::path root = dir / "root";
    for (int i = 0; i < n; ++i)
        write_scene(root / std::string("s").append(std::to_string(1000 + i)), 100 + i);
    for (const char* engine : {"local", "slurm"}) {
        const fs::path out = dir / engine;
        ASSERT_EQ(run(kCohort + " plan '" + root.string() + "' --out '" + out.string() +
                          "' --report-args '" + kReportArgs + "'",
                      dir / "plan.log"),
                  0);
        const auto t0 = std::chrono::steady_clock::now();
        ASSERT_EQ(run(kCohort + " run '" + out.string() + "' --engine " + engine +
                          " --jobs 2 --wait --wait-timeout 1800",
                      dir / (std::string(engine) + ".log")),
                  0)
            << slurp(dir / (std::string(engine) + ".log"));
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        double report = 0.0;
        const json summary = json::parse(slurp(out / "cohort.json"));
        for (const auto& row : summary["rows"]) report += row["seconds"].get<double>();
        std::printf(
            "%s: %d studies in %.1f s = %.1f studies/min; mean report %.2f s; "
            "per-task overhead %.2f s\n",
            engine, n, wall, 60.0 * n / wall, report / n, wall * 2.0 / n - report / n);
    }
}
