// SPDX-License-Identifier: Apache-2.0 — testing/common/src/process.cpp
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <sys/wait.h>

#include <planecast/testing/process.hpp>

namespace planecast::testing {

Outcome run(const std::string& command) {
    Outcome r;
    std::string c = command;
    c.append(" 2>&1");
    std::FILE* p = ::popen(c.c_str(), "r");
    if (!p) return r;
    char buf[4096];
    while (std::fgets(buf, sizeof buf, p)) r.out += buf;
    const int st = ::pclose(p);
    r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    return r;
}

int run(const std::string& command, const std::filesystem::path& log) {
    std::string c = command;
    c.append(" > ").append(q(log)).append(" 2>&1");
    const int st = std::system(c.c_str());
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

bool have(const std::string& tool) {
    std::string c("command -v ");
    c.append(tool).append(" > /dev/null 2>&1");
    return std::system(c.c_str()) == 0;
}

// Built by append: GCC 12 warns falsely (-Wrestrict) on chains of std::string operator+.
std::string q(const std::filesystem::path& p) {
    std::string s(1, '\'');
    s.append(p.string()).append(1, '\'');
    return s;
}

std::string cmd(std::initializer_list<std::string> parts) {
    std::string s;
    for (const auto& part : parts) s.append(s.empty() ? "" : " ").append(part);
    return s;
}

std::string bytes_of(const std::filesystem::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

}  // namespace planecast::testing
