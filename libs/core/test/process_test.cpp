// SPDX-License-Identifier: Apache-2.0 — the process runner: exit codes, signals, the time limit
// (the whole process group ends), output files, odd paths passed verbatim, missing programs.
#include <chrono>
#include <csignal>
#include <fstream>
#include <iterator>
#include <thread>

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <planecast/core/error.hpp>
#include <planecast/core/process.hpp>

namespace planecast::core {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
    const fs::path d = fs::path(PLANECAST_BINARY_DIR) / "test-data" / "core-process" / name;
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

std::string read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Every name that a shell would read as code, quoting or an option
const char* const kOddName = "a b'c\"d $(touch M1) `touch M2`;touch M3; -é\\x";

TEST(Process, ExitStatusIsReturned) {
    const ProcessResult r = run_process({.argv = {"sh", "-c", "exit 3"}});
    EXPECT_EQ(r.exit_code, 3);
    EXPECT_EQ(r.signal, 0);
    EXPECT_FALSE(r.ok());
    EXPECT_EQ(r.describe(), "exit status 3");
    EXPECT_TRUE(run_process({.argv = {"true"}}).ok());
}

TEST(Process, SignalIsReturned) {
    const ProcessResult r = run_process({.argv = {"sh", "-c", "kill -SEGV $$"}});
    EXPECT_EQ(r.signal, SIGSEGV);
    EXPECT_EQ(r.exit_code, -1);
    EXPECT_FALSE(r.ok());
    EXPECT_NE(r.describe().find("killed by signal 11"), std::string::npos) << r.describe();
}

TEST(Process, TimeLimitEndsTheChildAndItsProcessGroup) {
    const fs::path d = fresh_dir("limit");
    const fs::path pid_file = d / "grandchild.pid";
    const auto t0 = std::chrono::steady_clock::now();
    const ProcessResult r =
        run_process({.argv = {"sh", "-c", "sleep 60 & echo $! > \"$0\"; wait", pid_file.string()},
                     .time_limit_seconds = 0.5});
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_TRUE(r.timed_out);
    EXPECT_FALSE(r.ok());
    EXPECT_LT(seconds, 10.0);
    EXPECT_GE(seconds, 0.5);
    EXPECT_EQ(r.describe(), "stopped after the time limit of 0.5 s");
    // The background sleep (same process group) is gone too: no longer running or sleeping
    const std::string pid = read(pid_file).substr(0, read(pid_file).find('\n'));
    ASSERT_FALSE(pid.empty());
    bool alive = true;
    for (int i = 0; i < 100 && alive; ++i) {
        const std::string stat = read("/proc/" + pid + "/stat");
        const std::size_t close = stat.rfind(')');
        alive = close != std::string::npos && stat.size() > close + 2 && stat[close + 2] != 'Z';
        if (alive) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    EXPECT_FALSE(alive) << "sleep " << pid << " outlived the time limit";
}

TEST(Process, WithinTheTimeLimitTheExitStatusIsKept) {
    const ProcessResult r = run_process({.argv = {"sh", "-c", "exit 4"}, .time_limit_seconds = 30});
    EXPECT_FALSE(r.timed_out);
    EXPECT_EQ(r.exit_code, 4);
}

TEST(Process, StdoutAndStderrGoToTheFile) {
    const fs::path d = fresh_dir("stdout");
    const fs::path log = d / "out.txt";
    ASSERT_TRUE(
        run_process({.argv = {"sh", "-c", "echo one; echo two >&2"}, .stdout_file = log}).ok());
    EXPECT_EQ(read(log), "one\ntwo\n");
    ASSERT_TRUE(run_process({.argv = {"sh", "-c", "echo three; echo err >&2"},
                             .stdout_file = log,
                             .append = true,
                             .stderr_to_stdout = false})
                    .ok());
    EXPECT_EQ(read(log), "one\ntwo\nthree\n");
    ASSERT_TRUE(run_process({.argv = {"sh", "-c", "echo o; echo e >&2"},
                             .stdout_file = d / "o.txt",
                             .stderr_to_stdout = false,
                             .stderr_file = d / "e.txt"})
                    .ok());
    EXPECT_EQ(read(d / "o.txt"), "o\n");
    EXPECT_EQ(read(d / "e.txt"), "e\n");
    std::string out;
    ASSERT_TRUE(run_capture({.argv = {"printf", "%s|", "x", "y z"}}, out).ok());
    EXPECT_EQ(out, "x|y z|");
}

TEST(Process, StdinIsDevNullAndEnvAndCwdApply) {
    std::string out;
    ASSERT_TRUE(run_capture({.argv = {"readlink", "/proc/self/fd/0"}}, out).ok());
    EXPECT_EQ(out, "/dev/null\n");
    const fs::path d = fresh_dir(kOddName);
    ASSERT_TRUE(run_capture({.argv = {"sh", "-c", "pwd; printf '%s\\n' \"$PLANECAST_PROCESS_T\""},
                             .cwd = d,
                             .env = {{"PLANECAST_PROCESS_T", kOddName}}},
                            out)
                    .ok());
    EXPECT_EQ(out, fs::canonical(d).string() + "\n" + kOddName + "\n");
}

TEST(Process, NoDescriptorOfOursReachesTheChild) {
    const fs::path d = fresh_dir("fds");
    const int fd = ::open((d / "held").c_str(), O_WRONLY | O_CREAT, 0644);  // no O_CLOEXEC
    ASSERT_GE(fd, 3);
    const std::string probe = "[ ! -e /proc/$$/fd/" + std::to_string(fd) + " ]";
    const ProcessResult r = run_process({.argv = {"sh", "-c", probe}});
    ::close(fd);
    EXPECT_TRUE(r.ok()) << "descriptor " << fd << " was inherited";
}

TEST(Process, OddPathsAndArgumentsPassVerbatim) {
    const fs::path d = fresh_dir(kOddName);
    const fs::path exe = d / "-run me's $(touch M4).sh";
    std::ofstream(exe) << "#!/bin/sh\nprintf '%s\\n' \"$@\"\n";
    fs::permissions(exe, fs::perms::owner_all);
    const fs::path log = d / (std::string(kOddName) + ".log");
    const ProcessResult r =
        run_process({.argv = {exe.string(), kOddName, "-x", "$(touch M5)"}, .stdout_file = log});
    ASSERT_TRUE(r.ok()) << r.describe();
    EXPECT_EQ(read(log), std::string(kOddName) + "\n-x\n$(touch M5)\n");
    // No name was run as a command anywhere
    for (const auto& e : fs::recursive_directory_iterator(d.parent_path()))
        EXPECT_NE(e.path().filename().string().rfind("M", 0), 0u) << e.path();
    for (const char* m : {"M1", "M2", "M3", "M4", "M5"}) EXPECT_FALSE(fs::exists(m)) << m;
}

TEST(Process, MissingProgramIsAClearError) {
    try {
        run_process({.argv = {"planecast-no-such-program"}});
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), Errc::InputMissing);
        EXPECT_STREQ(e.what(), "planecast-no-such-program: not found on PATH");
    }
    try {
        run_process({.argv = {"/nonexistent/tool"}});
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "/nonexistent/tool: no such executable file");
    }
    const fs::path d = fresh_dir("unwritable");
    try {
        run_process({.argv = {"true"}, .stdout_file = d / "no" / "such" / "log"});
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), Errc::WriteFailed);
        EXPECT_NE(std::string(e.what()).find("cannot write"), std::string::npos) << e.what();
    }
}

TEST(Process, FindExecutableSearchesPathWithoutAShell) {
    const auto sh = find_executable("sh");
    ASSERT_TRUE(sh);
    EXPECT_TRUE(sh->is_absolute());
    EXPECT_TRUE(fs::exists(*sh));
    EXPECT_FALSE(find_executable("planecast-no-such-program"));
    EXPECT_FALSE(find_executable(""));
    EXPECT_FALSE(find_executable("sh; touch M6"));
    EXPECT_FALSE(fs::exists("M6"));
    const fs::path d = fresh_dir("find");
    fs::create_directories(d / "adir");
    EXPECT_FALSE(find_executable((d / "adir").string()));  // a folder is not a program
    std::ofstream(d / "plain") << "x";
    EXPECT_FALSE(find_executable((d / "plain").string()));  // not executable
}

}  // namespace
}  // namespace planecast::core
