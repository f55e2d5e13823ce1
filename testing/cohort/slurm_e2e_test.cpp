// SPDX-License-Identifier: Apache-2.0 — testing/cohort/slurm_e2e_test.cpp: planecast-cohort with
// the Slurm engine (issue 16, acceptance 2) on a single-node cluster this fixture starts on
// 127.0.0.1 (munged, slurmctld -D, slurmd -D; temporary key, state, spool and ephemeral ports):
// the array runs through sbatch, the group job writes the summary, results equal the local
// engine's, and an array task cancelled with scancel while it runs is rerun alone.
#include <chrono>
#include <csignal>
#include <thread>

#include "cohort_fixture.hpp"
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

using namespace cohort_test;
using nlohmann::json;

namespace {

// A free TCP port on 127.0.0.1 (bound once, then released for the daemon)
int free_port() {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = 0;
    socklen_t len = sizeof a;
    if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
        ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0)
        return -1;
    ::close(fd);
    return ntohs(a.sin_port);
}

std::string trim(std::string s) {
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ' || s.back() == '\r')) s.pop_back();
    return s;
}

// Output of a shell command (stdout only)
std::string output_of(const std::string& cmd) {
    std::string out;
    if (FILE* p = ::popen(cmd.c_str(), "r")) {
        char buf[4096];
        for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
        ::pclose(p);
    }
    return out;
}

int pid_from(const fs::path& file) {
    const std::string text = trim(slurp(file));
    return text.empty() ? -1 : std::atoi(text.c_str());
}

// munged + slurmctld + slurmd on loopback, all state under `dir`; stopped by the destructor
class SlurmCluster {
public:
    explicit SlurmCluster(const fs::path& dir, int max_array = 1001) : m_dir(dir) {
        fs::create_directories(dir / "munge");
        fs::create_directories(dir / "state");
        fs::create_directories(dir / "spool");
        fs::permissions(dir / "munge",
                        fs::perms::owner_all | fs::perms::group_exec | fs::perms::others_exec);
        const fs::path key = dir / "munge" / "munge.key", sock = dir / "munge" / "munge.socket";
        if (run("mungekey --create --keyfile='" + key.string() + "'", dir / "mungekey.log") != 0) {
            fail("mungekey --create failed: " + slurp(dir / "mungekey.log"));
            return;
        }
        if (run("munged --force --socket='" + sock.string() + "' --key-file='" + key.string() +
                    "' --pid-file='" + (dir / "munge" / "munged.pid").string() + "' --log-file='" +
                    (dir / "munge" / "munged.log").string() + "' --seed-file='" +
                    (dir / "munge" / "munged.seed").string() + "'",
                dir / "munged.out") != 0) {
            fail("munged failed: " + slurp(dir / "munged.out") +
                 slurp(dir / "munge" / "munged.log"));
            return;
        }
        const int ctld_port = free_port(), d_port = free_port();
        std::ofstream(dir / "slurm.conf")
            << "ClusterName=planecast-test\nSlurmctldHost=localhost\n"
            << "SlurmctldPort=" << ctld_port << "\nSlurmdPort=" << d_port << "\n"
            << "SlurmUser=root\nSlurmdUser=root\nAuthType=auth/munge\nCredType=cred/munge\n"
            << "AuthInfo=socket=" << sock.string() << "\n"
            << "StateSaveLocation=" << (dir / "state").string() << "\n"
            << "SlurmdSpoolDir=" << (dir / "spool").string() << "\n"
            << "SlurmctldPidFile=" << (dir / "slurmctld.pid").string() << "\n"
            << "SlurmdPidFile=" << (dir / "slurmd.pid").string() << "\n"
            << "SlurmctldLogFile=" << (dir / "slurmctld.log").string() << "\n"
            << "SlurmdLogFile=" << (dir / "slurmd.log").string() << "\n"
            << "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n"
            << "SelectType=select/cons_tres\nSelectTypeParameters=CR_Core\n"
            << "JobAcctGatherType=jobacct_gather/none\nAccountingStorageType="
               "accounting_storage/none\nJobCompType=jobcomp/none\nMpiDefault=none\n"
            << "SchedulerType=sched/builtin\nReturnToService=2\nMinJobAge=600\n"
            // A small MaxArraySize, so that a 6-study cohort is sharded into two arrays
            << "MaxArraySize=" << max_array << "\n"
            << "NodeName=localhost NodeAddr=127.0.0.1 CPUs=2 RealMemory=2000 State=UNKNOWN\n"
            << "PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP\n";
        const std::string conf = (dir / "slurm.conf").string();
        ::setenv("SLURM_CONF", conf.c_str(), 1);
        std::system(
            ("slurmctld -D -f '" + conf + "' > '" + (dir / "slurmctld.out").string() + "' 2>&1 &")
                .c_str());
        std::system(("slurmd -D -N localhost -f '" + conf + "' > '" +
                     (dir / "slurmd.out").string() + "' 2>&1 &")
                        .c_str());
        // Bounded wait for the node to come up idle
        for (int i = 0; i < 150; ++i) {
            if (trim(output_of("sinfo -h -n localhost -o %T 2>/dev/null")) == "idle") {
                m_ok = true;
                return;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(200));
        }
        fail("the node did not become idle in 30 s: " + slurp(dir / "slurmctld.out") +
             slurp(dir / "slurmd.out"));
    }
    ~SlurmCluster() {
        // Stop what this fixture started, by the pids the daemons wrote
        for (const char* f : {"slurmd.pid", "slurmctld.pid", "munge/munged.pid"}) {
            const int pid = pid_from(m_dir / f);
            if (pid <= 0) continue;
            ::kill(pid, SIGTERM);
            for (int i = 0; i < 100 && ::kill(pid, 0) == 0; ++i)
                std::this_thread::sleep_for(std::chrono::milliseconds(100));
        }
        ::unsetenv("SLURM_CONF");
    }
    bool ok() const { return m_ok; }
    const std::string& error() const { return m_error; }

private:
    void fail(const std::string& why) { m_error = why; }
    fs::path m_dir;
    bool m_ok = false;
    std::string m_error;
};

// Waits (bounded) until none of `jobs` is pending or running
bool wait_jobs(const std::string& jobs, int seconds) {
    for (int i = 0; i < seconds * 5; ++i) {
        if (trim(output_of("squeue -h -j " + jobs +
                           " -t PENDING,RUNNING,SUSPENDED,COMPLETING,CONFIGURING -o %i "
                           "2>/dev/null"))
                .empty())
            return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    return false;
}

}  // namespace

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
            std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the task is under way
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
