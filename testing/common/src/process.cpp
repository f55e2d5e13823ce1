// SPDX-License-Identifier: Apache-2.0 — testing/common/src/process.cpp: apps run through the
// one process runner (core::run_process): argv vectors as they are, command lines through sh.
#include <fstream>
#include <sstream>

#include <planecast/core/error.hpp>
#include <planecast/core/process.hpp>
#include <planecast/testing/process.hpp>

namespace planecast::testing {

namespace {

int code_of(const core::ProcessResult& r) { return r.signal == 0 ? r.exit_code : -1; }

}  // namespace

Outcome run_argv(const std::vector<std::string>& argv) {
    Outcome r;
    core::ProcessSpec spec;
    spec.argv = argv;
    try {
        r.code = code_of(core::run_capture(spec, r.out));
    } catch (const Error& e) {
        r.out = e.what();  // the program could not be started: code stays -1
    }
    return r;
}

int run_argv(const std::vector<std::string>& argv, const std::filesystem::path& log) {
    core::ProcessSpec spec;
    spec.argv = argv;
    spec.stdout_file = log;
    try {
        return code_of(core::run_process(spec));
    } catch (const Error& e) {
        std::ofstream(log) << e.what() << '\n';
        return -1;
    }
}

Outcome run(const std::string& command) { return run_argv({"sh", "-c", command}); }

int run(const std::string& command, const std::filesystem::path& log) {
    return run_argv({"sh", "-c", command}, log);
}

bool have(const std::string& tool) { return core::find_executable(tool).has_value(); }

// Built by append: GCC 12 warns falsely (-Wrestrict) on chains of std::string operator+.
std::string q(const std::filesystem::path& p) {
    std::string s(1, '\'');
    for (const char c : p.string()) {
        if (c == '\'')
            s.append("'\\''");
        else
            s.append(1, c);
    }
    return s.append(1, '\'');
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
