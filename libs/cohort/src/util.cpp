// SPDX-License-Identifier: Apache-2.0 — libs/cohort/src/util.cpp: hashing, CSV, atomic text
// files and child processes (core::spawn_process: no shell, so no quoting of paths).
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>

#include "cohort_internal.hpp"

#include <planecast/core/atomic_file.hpp>
#include <planecast/core/error.hpp>
#include <planecast/core/hash.hpp>
#include <planecast/core/process.hpp>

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
    core::ProcessSpec spec;
    spec.argv = argv;
    spec.stdout_file = log;
    spec.append = true;
    spec.env = env;
    return core::spawn_process(spec);
}

int wait_for(int pid) {
    const core::ProcessResult r = core::wait_process(pid);
    return r.signal != 0 ? -r.signal : r.exit_code;
}

int capture(const std::vector<std::string>& argv, std::string& output) {
    core::ProcessSpec spec;
    spec.argv = argv;
    const core::ProcessResult r = core::run_capture(spec, output);
    return r.signal != 0 ? -r.signal : r.exit_code;
}

}  // namespace planecast::cohort::detail
