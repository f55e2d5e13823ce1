// SPDX-License-Identifier: Apache-2.0 — libs/cohort/src/util.cpp: hashing, CSV, atomic text
// files and child processes (posix_spawn; no shell, so no quoting of paths).
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>

#include "cohort_internal.hpp"
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <planecast/core/atomic_file.hpp>
#include <planecast/core/error.hpp>
#include <planecast/core/hash.hpp>

extern char** environ;

namespace planecast::cohort::detail {

namespace fs = std::filesystem;

std::string hash_hex(std::string_view text) {
    const std::uint64_t h = core::fnv1a(text);
    char buf[24];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return buf;
}

std::string csv_field(const std::string& text) {
    if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
    std::string q = "\"";
    for (const char c : text) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}

std::string slurp(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_atomic(const fs::path& file, const std::string& text) {
    core::AtomicOutput out(file);
    {
        std::ofstream f(out.temp_path(), std::ios::binary);
        f << text;
        if (!f.flush()) throw Error(Errc::WriteFailed, file.string() + ": cannot write");
    }
    out.commit();
}

int spawn(const std::vector<std::string>& argv, const fs::path& log,
          const std::map<std::string, std::string>& env) {
    // Environment: ours, with `env` replacing or adding entries
    std::vector<std::string> env_text;
    for (char** e = environ; *e; ++e) {
        const std::string entry = *e;
        const std::string name = entry.substr(0, entry.find('='));
        if (!env.count(name)) env_text.push_back(entry);
    }
    for (const auto& [k, v] : env) env_text.push_back(k + "=" + v);
    std::vector<char*> envp, args;
    for (auto& e : env_text) envp.push_back(e.data());
    envp.push_back(nullptr);
    std::vector<std::string> argv_copy = argv;
    for (auto& a : argv_copy) args.push_back(a.data());
    args.push_back(nullptr);

    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    const std::string target = log.empty() ? std::string("/dev/null") : log.string();
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 1, target.c_str(), O_WRONLY | O_CREAT | O_APPEND,
                                     0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    pid_t pid = 0;
    const int rc = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), envp.data());
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0)
        throw Error(Errc::InputMissing, argv[0] + ": cannot be started: " + std::strerror(rc));
    return pid;
}

int wait_for(int pid) {
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) return -1;
    if (WIFEXITED(status)) return WEXITSTATUS(status);
    return WIFSIGNALED(status) ? -WTERMSIG(status) : -1;
}

int capture(const std::vector<std::string>& argv, std::string& output) {
    char name[] = "/tmp/planecast-cohort-XXXXXX";
    const int fd = ::mkstemp(name);
    if (fd < 0) throw Error(Errc::WriteFailed, "/tmp: cannot create a temporary file");
    ::close(fd);
    int rc = -1;
    try {
        rc = wait_for(spawn(argv, name));
    } catch (...) {
        ::unlink(name);
        throw;
    }
    output = slurp(name);
    ::unlink(name);
    return rc;
}

}  // namespace planecast::cohort::detail
