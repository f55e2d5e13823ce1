// SPDX-License-Identifier: Apache-2.0 — libs/core/src/process.cpp: child processes through
// posix_spawn with an argv vector (no shell), a time limit that ends the child's process group.
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <planecast/core/error.hpp>
#include <planecast/core/process.hpp>

extern char** environ;

namespace planecast::core {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

bool is_executable_file(const fs::path& p) {
    struct stat st {};
    return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(p.c_str(), X_OK) == 0;
}

// Our environment with `extra` replacing or adding entries
std::vector<std::string> environment(const std::map<std::string, std::string>& extra) {
    std::vector<std::string> out;
    for (char** e = environ; e && *e; ++e) {
        const std::string entry = *e;
        if (!extra.count(entry.substr(0, entry.find('=')))) out.push_back(entry);
    }
    for (const auto& [k, v] : extra) out.push_back(k + "=" + v);
    return out;
}

std::vector<char*> pointers(std::vector<std::string>& strings) {
    std::vector<char*> p;
    for (auto& s : strings) p.push_back(s.data());
    p.push_back(nullptr);
    return p;
}

// posix_spawn's file actions and attributes, released on every path out
struct SpawnSetup {
    posix_spawn_file_actions_t actions{};
    posix_spawnattr_t attr{};
    int out_fd = -1, err_fd = -1;
    SpawnSetup() {
        posix_spawn_file_actions_init(&actions);
        posix_spawnattr_init(&attr);
    }
    ~SpawnSetup() {
        posix_spawn_file_actions_destroy(&actions);
        posix_spawnattr_destroy(&attr);
        if (out_fd >= 0) ::close(out_fd);
        if (err_fd >= 0) ::close(err_fd);
    }
    SpawnSetup(const SpawnSetup&) = delete;
    SpawnSetup& operator=(const SpawnSetup&) = delete;
};

// Opened here, so a bad output path is our clear error, not the child's silent one; `fd` keeps
// it for the SpawnSetup to close
int open_output(const fs::path& file, bool append, int& fd) {
    const int flags = O_WRONLY | O_CREAT | O_CLOEXEC | (append ? O_APPEND : O_TRUNC);
    fd = ::open(file.c_str(), flags, 0644);
    if (fd < 0)
        throw Error(Errc::WriteFailed, file.string() + ": cannot write: " + std::strerror(errno));
    return fd;
}

void set_streams(const ProcessSpec& spec, SpawnSetup& s) {
    posix_spawn_file_actions_addopen(&s.actions, 0, "/dev/null", O_RDONLY, 0);
    if (spec.stdout_file.empty()) {
        posix_spawn_file_actions_addopen(&s.actions, 1, "/dev/null", O_WRONLY, 0);
    } else {
        posix_spawn_file_actions_adddup2(&s.actions,
                                         open_output(spec.stdout_file, spec.append, s.out_fd), 1);
    }
    if (spec.stderr_to_stdout)
        posix_spawn_file_actions_adddup2(&s.actions, 1, 2);
    else if (spec.stderr_file.empty())
        posix_spawn_file_actions_addopen(&s.actions, 2, "/dev/null", O_WRONLY, 0);
    else
        posix_spawn_file_actions_adddup2(&s.actions,
                                         open_output(spec.stderr_file, spec.append, s.err_fd), 2);
    // No descriptor of ours but these three reaches the child, CLOEXEC or not (after the dup2s)
    posix_spawn_file_actions_addclosefrom_np(&s.actions, 3);
    if (!spec.cwd.empty()) posix_spawn_file_actions_addchdir_np(&s.actions, spec.cwd.c_str());
}

void set_attributes(const ProcessSpec& spec, SpawnSetup& s) {
    // Default dispositions and an empty mask: the child does not inherit our signal state
    sigset_t none, defaults;
    sigemptyset(&none);
    sigemptyset(&defaults);
    for (const int sig : {SIGPIPE, SIGINT, SIGTERM, SIGQUIT, SIGHUP, SIGCHLD})
        sigaddset(&defaults, sig);
    posix_spawnattr_setsigmask(&s.attr, &none);
    posix_spawnattr_setsigdefault(&s.attr, &defaults);
    short flags = POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF;
    // A time-limited child leads a process group of its own, so the limit ends its children too
    if (spec.time_limit_seconds > 0.0) {
        flags |= POSIX_SPAWN_SETPGROUP;
        posix_spawnattr_setpgroup(&s.attr, 0);
    }
    posix_spawnattr_setflags(&s.attr, flags);
}

// Whether `pid` has ended, without reaping it (its pid, and so its process group id, stays
// reserved until waitpid)
bool has_ended(int pid) {
    siginfo_t info{};
    while (::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) < 0)
        if (errno != EINTR) return true;
    return info.si_pid == pid;
}

// Polls until `pid` ends or `deadline` passes; true when it ended
bool wait_until(int pid, Clock::time_point deadline) {
    auto pause = std::chrono::milliseconds(1);
    for (;;) {
        if (has_ended(pid)) return true;
        if (Clock::now() >= deadline) return false;
        std::this_thread::sleep_for(pause);
        pause = std::min(pause * 2, std::chrono::milliseconds(50));
    }
}

}  // namespace

std::string ProcessResult::describe() const {
    std::ostringstream s;
    if (timed_out)
        s << "stopped after the time limit of " << time_limit_seconds << " s";
    else if (signal != 0)
        s << "killed by signal " << signal << " (" << ::strsignal(signal) << ")";
    else
        s << "exit status " << exit_code;
    return s.str();
}

std::optional<fs::path> find_executable(std::string_view name) {
    if (name.empty()) return std::nullopt;
    if (name.find('/') != std::string_view::npos) {
        const fs::path p(name);
        if (!is_executable_file(p)) return std::nullopt;
        return fs::absolute(p);
    }
    const char* env = std::getenv("PATH");
    const std::string path = env ? env : "/usr/local/bin:/usr/bin:/bin";
    for (std::size_t begin = 0;;) {
        const std::size_t end = std::min(path.find(':', begin), path.size());
        // An empty entry is the current folder, as for execvp
        const fs::path dir =
            end == begin ? fs::path(".") : fs::path(path.substr(begin, end - begin));
        const fs::path candidate = dir / fs::path(name);
        if (is_executable_file(candidate)) return fs::absolute(candidate);
        if (end == path.size()) return std::nullopt;
        begin = end + 1;
    }
}

int spawn_process(const ProcessSpec& spec) {
    if (spec.argv.empty() || spec.argv[0].empty())
        throw Error(Errc::Internal, "spawn_process: no program given");
    const std::string& name = spec.argv[0];
    const std::optional<fs::path> exe = find_executable(name);
    if (!exe)
        throw Error(Errc::InputMissing,
                    name + (name.find('/') == std::string::npos ? ": not found on PATH"
                                                                : ": no such executable file"));
    SpawnSetup setup;
    set_streams(spec, setup);
    set_attributes(spec, setup);
    std::vector<std::string> args = spec.argv;
    std::vector<std::string> env = environment(spec.env);
    std::vector<char*> argp = pointers(args), envp = pointers(env);
    pid_t pid = 0;
    const int rc =
        ::posix_spawn(&pid, exe->c_str(), &setup.actions, &setup.attr, argp.data(), envp.data());
    if (rc != 0)
        throw Error(Errc::InputMissing, name + ": cannot be started: " + std::strerror(rc));
    return pid;
}

ProcessResult process_result(int wait_status) noexcept {
    ProcessResult r;
    if (WIFEXITED(wait_status)) r.exit_code = WEXITSTATUS(wait_status);
    if (WIFSIGNALED(wait_status)) r.signal = WTERMSIG(wait_status);
    return r;
}

ProcessResult wait_process(int pid) {
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0)
        if (errno != EINTR)
            throw Error(Errc::Internal, std::string("waitpid: ") + std::strerror(errno));
    return process_result(status);
}

ProcessResult run_process(const ProcessSpec& spec) {
    const int pid = spawn_process(spec);
    if (spec.time_limit_seconds <= 0.0) return wait_process(pid);
    const auto limit = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(spec.time_limit_seconds));
    bool timed_out = false;
    if (!wait_until(pid, Clock::now() + limit)) {
        timed_out = true;
        ::kill(-pid, SIGTERM);
        wait_until(pid, Clock::now() + std::chrono::seconds(2));
    }
    // The leader is not reaped yet, so its group id is still ours: end whatever it left running
    ::kill(-pid, SIGKILL);
    ProcessResult r = wait_process(pid);
    r.timed_out = timed_out;
    r.time_limit_seconds = spec.time_limit_seconds;
    return r;
}

ProcessResult run_capture(ProcessSpec spec, std::string& output) {
    std::string name = (fs::temp_directory_path() / "planecast-run-XXXXXX").string();
    const int fd = ::mkstemp(name.data());
    if (fd < 0) throw Error(Errc::WriteFailed, name + ": cannot create a temporary file");
    ::close(fd);
    struct Remove {
        const std::string& file;
        ~Remove() { ::unlink(file.c_str()); }
    } remove{name};
    spec.stdout_file = name;
    spec.append = false;
    const ProcessResult r = run_process(spec);
    std::ifstream in(name, std::ios::binary);
    output.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    return r;
}

}  // namespace planecast::core
