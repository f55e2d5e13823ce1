// SPDX-License-Identifier: Apache-2.0 — what the cohort reads from Slurm's commands, on outputs
// recorded from Slurm 22.05 (fixtures/README.md): sbatch --parsable ids and errors,
// MaxArraySize, squeue's answers (a controller outage is no answer), the arrays and task lists.
#include <fstream>
#include <iterator>

#include "cohort_internal.hpp"
#include <gtest/gtest.h>

#include <planecast/core/error.hpp>

namespace planecast::cohort::detail {
namespace {

namespace fs = std::filesystem;

struct Recorded {
    int rc = -1;
    std::string out;
};

Recorded recorded(const std::string& name) {
    const fs::path dir =
        fs::path(PLANECAST_SOURCE_DIR) / "libs" / "cohort" / "test" / "fixtures" / "slurm-22.05";
    std::ifstream out(dir / (name + ".out"), std::ios::binary), rc(dir / (name + ".rc"));
    Recorded r;
    EXPECT_TRUE(out && rc) << name << ": no such fixture";
    r.out.assign(std::istreambuf_iterator<char>(out), std::istreambuf_iterator<char>());
    rc >> r.rc;
    return r;
}

std::string sbatch_error(const std::string& name) {
    const Recorded r = recorded(name);
    try {
        parse_sbatch_id(r.rc, r.out);
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), Errc::Unsupported);
        return e.what();
    }
    return "no error";
}

TEST(SlurmOutput, SbatchParsableGivesTheJobId) {
    const Recorded r = recorded("sbatch-parsable");
    ASSERT_EQ(r.rc, 0);
    EXPECT_EQ(parse_sbatch_id(r.rc, r.out), "5");
    // A federation or --clusters appends the cluster (the sbatch manual's form)
    EXPECT_EQ(parse_sbatch_id(0, "123;cluster\n"), "123");
    EXPECT_EQ(parse_sbatch_id(0, "123;planecast-test"), "123");
}

TEST(SlurmOutput, SbatchFailuresAreOneLineNamingSlurmsReason) {
    EXPECT_EQ(sbatch_error("sbatch-array-too-large"),
              "sbatch failed (exit 1): sbatch: error: Batch job submission failed: Invalid job "
              "array specification");
    EXPECT_EQ(sbatch_error("sbatch-bad-partition"),
              "sbatch failed (exit 1): sbatch: error: invalid partition specified: nosuch");
    EXPECT_EQ(sbatch_error("sbatch-controller-down"),
              "sbatch failed (exit 1): sbatch: error: Batch job submission failed: Unable to "
              "contact slurm controller (connect failure)");
    EXPECT_EQ(sbatch_error("sbatch-unknown-cluster"),
              "sbatch failed (exit 1): sbatch: error: Problem talking to database");
    EXPECT_NE(sbatch_error("sbatch-no-such-script").find("Unable to open file"), std::string::npos);
    // Exit 0 but no id (a wrapper printing something else) is a failure too, never an id
    EXPECT_THROW(parse_sbatch_id(0, "Submitted batch job 12\n"), Error);
    EXPECT_THROW(parse_sbatch_id(0, ""), Error);
    EXPECT_THROW(parse_sbatch_id(1, "77\n"), Error);
}

TEST(SlurmOutput, MaxArraySizeFromScontrolOrSlurmsDefault) {
    const Recorded r = recorded("scontrol-show-config");
    EXPECT_EQ(parse_max_array_size(r.rc, r.out), 4u);
    const Recorded down = recorded("scontrol-controller-down");
    EXPECT_NE(down.rc, 0);
    EXPECT_EQ(parse_max_array_size(down.rc, down.out), 1001u);
    EXPECT_EQ(parse_max_array_size(0, "Configuration data as of …\nMpiDefault = none\n"), 1001u);
}

TEST(SlurmOutput, SqueueListsQueuedJobsAndAnOutageIsNoAnswer) {
    const Recorded active = recorded("squeue-active");
    const QueueAnswer a = parse_squeue(active.rc, active.out);
    EXPECT_TRUE(a.answered);
    EXPECT_EQ(a.active, (std::set<std::string>{"5", "6"}));
    const Recorded finished = recorded("squeue-finished");
    const QueueAnswer f = parse_squeue(finished.rc, finished.out);
    EXPECT_TRUE(f.answered);
    EXPECT_TRUE(f.active.empty());
    // Purged jobs (MinJobAge passed): the controller answers that it knows none of them
    const Recorded invalid = recorded("squeue-invalid-job");
    const QueueAnswer i = parse_squeue(invalid.rc, invalid.out);
    EXPECT_TRUE(i.answered);
    EXPECT_TRUE(i.active.empty());
    // slurmctld stopped: no answer, so the jobs may still run (issue 25: not "finished")
    const Recorded down = recorded("squeue-controller-down");
    const QueueAnswer d = parse_squeue(down.rc, down.out);
    EXPECT_FALSE(d.answered);
    EXPECT_EQ(d.error,
              "slurm_load_jobs error: Unable to contact slurm controller (connect failure)");
    EXPECT_FALSE(parse_squeue(0, "slurm_load_jobs error: Socket timed out\n").answered);
}

TEST(SlurmOutput, ArraysOfAtMostMaxArraySizeInPlanOrder) {
    const std::vector<int> six{0, 2, 3, 5, 7, 9};
    EXPECT_EQ(split_arrays(six, 4), (std::vector<std::vector<int>>{{0, 2, 3, 5}, {7, 9}}));
    EXPECT_EQ(split_arrays(six, 1001), (std::vector<std::vector<int>>{six}));
    EXPECT_EQ(split_arrays(six, 3), (std::vector<std::vector<int>>{{0, 2, 3}, {5, 7, 9}}));
    EXPECT_EQ(split_arrays(six, 1).size(), 6u);
    EXPECT_EQ(split_arrays(six, 0).size(), 6u);  // a nonsensical limit still makes progress
    EXPECT_TRUE(split_arrays({}, 4).empty());
    std::size_t total = 0;
    for (const auto& a : split_arrays(std::vector<int>(2003, 1), 1001)) {
        EXPECT_LE(a.size(), 1001u);
        total += a.size();
    }
    EXPECT_EQ(total, 2003u);
}

TEST(SlurmOutput, TaskListLineKPlusOneIsArrayTaskK) {
    EXPECT_EQ(task_list({7, 2, 9}), "7\n2\n9\n");
    EXPECT_EQ(task_list({}), "");
}

}  // namespace
}  // namespace planecast::cohort::detail
