// SPDX-License-Identifier: Apache-2.0 — libs/cohort/src/slurm.cpp: what the Slurm commands
// print, read (sbatch --parsable, scontrol show config, squeue), the arrays and their task
// lists, and squeue asked again through a controller outage (issue 25). Unit-tested on outputs
// recorded from Slurm 22.05 (libs/cohort/test/fixtures).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <thread>

#include "cohort_internal.hpp"

#include <planecast/core/error.hpp>

namespace planecast::cohort::detail {

namespace {

std::string first_line(const std::string& text) {
    const std::size_t b = text.find_first_not_of(" \r\n");
    if (b == std::string::npos) return {};
    std::string line = text.substr(b, text.find_first_of("\r\n", b) - b);
    return line;
}

}  // namespace

std::string parse_sbatch_id(int exit_code, const std::string& output) {
    // "123" or "123;cluster" (a federation or --clusters names the cluster after the id)
    const std::string line = first_line(output);
    const std::string id = line.substr(0, line.find(';'));
    if (exit_code != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
        throw Error(Errc::Unsupported, "sbatch failed (exit " + std::to_string(exit_code) + "): " +
                                           (line.empty() ? std::string("no output") : line));
    return id;
}

std::size_t parse_max_array_size(int exit_code, const std::string& text) {
    constexpr std::size_t kSlurmDefault = 1001;
    if (exit_code != 0) return kSlurmDefault;
    const std::size_t at = text.find("MaxArraySize");
    if (at == std::string::npos) return kSlurmDefault;
    const std::size_t eq = text.find('=', at);
    const long v = eq == std::string::npos ? 0 : std::strtol(text.c_str() + eq + 1, nullptr, 10);
    return v > 0 ? static_cast<std::size_t>(v) : kSlurmDefault;
}

std::vector<std::vector<int>> split_arrays(const std::vector<int>& todo, std::size_t shard) {
    shard = std::max<std::size_t>(1, shard);
    std::vector<std::vector<int>> arrays;
    for (std::size_t first = 0; first < todo.size(); first += shard)
        arrays.emplace_back(
            todo.begin() + static_cast<std::ptrdiff_t>(first),
            todo.begin() + static_cast<std::ptrdiff_t>(std::min(first + shard, todo.size())));
    return arrays;
}

std::string task_list(const std::vector<int>& tasks) {
    std::ostringstream list;
    for (const int i : tasks) list << i << '\n';
    return list.str();
}

QueueAnswer parse_squeue(int exit_code, const std::string& output) {
    QueueAnswer a;
    if (exit_code != 0) {
        // Every job named has left the controller's memory (MinJobAge passed): none is queued.
        // Anything else (no controller, a timeout) is no answer
        a.answered = output.find("Invalid job id specified") != std::string::npos;
        if (!a.answered) a.error = first_line(output);
        if (a.error.empty() && !a.answered) a.error = "exit " + std::to_string(exit_code);
        return a;
    }
    a.answered = true;
    std::istringstream in(output);
    for (std::string line; std::getline(in, line);) {
        const std::size_t b = line.find_first_not_of(" \t\r");
        if (b == std::string::npos) continue;
        const std::string id = line.substr(b, line.find_first_of(" \t\r_", b) - b);
        if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
            a.answered = false;  // not squeue's list: a message on stdout
            a.error = first_line(line);
            a.active.clear();
            return a;
        }
        a.active.insert(id);
    }
    return a;
}

QueueAnswer query_queue(const std::vector<std::string>& jobs, double retry_seconds,
                        double first_pause) {
    std::string list;
    for (const auto& j : jobs) list += (list.empty() ? "" : ",") + j;
    const auto t0 = std::chrono::steady_clock::now();
    double pause = std::max(0.05, first_pause);
    bool told = false;
    for (;;) {
        std::string output;
        const int rc =
            capture({"squeue", "--noheader", "--jobs=" + list,
                     "--states=PENDING,RUNNING,SUSPENDED,COMPLETING,CONFIGURING", "--format=%F"},
                    output);
        QueueAnswer a = parse_squeue(rc, output);
        if (a.answered) return a;
        const double waited =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (waited >= retry_seconds) {
            std::ostringstream m;
            m << "squeue has not answered for " << waited << " s (" << a.error << "); jobs " << list
              << " may still be running, so no summary was written: run again with "
              << "--wait once the controller answers";
            throw Error(Errc::Unsupported, m.str());
        }
        if (!told) {
            std::fprintf(stderr, "cohort: squeue failed (%s); asking again for up to %.0f s\n",
                         a.error.c_str(), retry_seconds);
            told = true;
        }
        std::this_thread::sleep_for(
            std::chrono::duration<double>(std::min(pause, retry_seconds - waited)));
        pause = std::min(pause * 2.0, 60.0);
    }
}

}  // namespace planecast::cohort::detail
