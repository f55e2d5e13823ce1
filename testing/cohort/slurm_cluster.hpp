// SPDX-License-Identifier: Apache-2.0 — testing/cohort/slurm_cluster.hpp: a single-node Slurm
// cluster on 127.0.0.1 for the cohort's Slurm tests (munged, slurmctld -D, slurmd -D;
// temporary key, state, spool and ephemeral ports), stopped by its destructor; slurmctld can be
// stopped and started again while jobs run (issue 25).
#pragma once

#include <chrono>
#include <csignal>
#include <thread>

#include "cohort_fixture.hpp"
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

namespace cohort_test {

/// A free TCP port on 127.0.0.1 (bound once, then released for the daemon)
inline int free_port() {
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

inline std::string trim(std::string s) {
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ' || s.back() == '\r')) s.pop_back();
    return s;
}

// Output of a shell command (stdout only)
inline std::string output_of(const std::string& cmd) {
    std::string out;
    if (FILE* p = ::popen(cmd.c_str(), "r")) {
        char buf[4096];
        for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
        ::pclose(p);
    }
    return out;
}

inline int pid_from(const fs::path& file) {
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
        start_controller();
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
    /// slurmctld -D in the background (its state survives a stop: StateSaveLocation)
    void start_controller() {
        const std::string conf = (m_dir / "slurm.conf").string();
        std::system(("slurmctld -D -f '" + conf + "' >> '" + (m_dir / "slurmctld.out").string() +
                     "' 2>&1 &")
                        .c_str());
    }
    /// Stops slurmctld (SIGTERM to the pid it wrote) and waits, bounded, until it is gone;
    /// running jobs go on under slurmd
    bool stop_controller() {
        const int pid = pid_from(m_dir / "slurmctld.pid");
        if (pid <= 0 || ::kill(pid, SIGTERM) != 0) return false;
        for (int i = 0; i < 100 && ::kill(pid, 0) == 0; ++i)
            std::this_thread::sleep_for(std::chrono::milliseconds(100));
        return ::kill(pid, 0) != 0;
    }
    /// Waits (bounded) until slurmctld answers again
    bool controller_answers(int seconds) const {
        for (int i = 0; i < seconds * 5; ++i) {
            if (planecast::testing::run_argv({"squeue", "-h", "-o", "%i"}).code == 0) return true;
            std::this_thread::sleep_for(std::chrono::milliseconds(200));
        }
        return false;
    }
    const std::string& error() const { return m_error; }

private:
    void fail(const std::string& why) { m_error = why; }
    fs::path m_dir;
    bool m_ok = false;
    std::string m_error;
};

// Waits (bounded) until none of `jobs` is pending or running
inline bool wait_jobs(const std::string& jobs, int seconds) {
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

}  // namespace cohort_test
