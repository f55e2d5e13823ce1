// SPDX-License-Identifier: Apache-2.0 — libs/cohort/src/task.cpp: one study = one task. Stage
// its files as links, run planecast-report, record status.json atomically (resume key).
#include <chrono>
#include <string>

#include "cohort_internal.hpp"
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <planecast/cohort/cohort.hpp>
#include <planecast/core/error.hpp>

namespace planecast::cohort {

namespace fs = std::filesystem;

namespace {

// Removes `prefix` (a folder, with or without its slash) wherever it occurs in `text`
std::string scrub(std::string text, const std::string& prefix) {
    for (const std::string& p : {prefix + "/", prefix}) {
        if (p.size() < 2 || p == "//") continue;
        for (std::size_t at = text.find(p); at != std::string::npos; at = text.find(p, at))
            text.replace(at, p.size(), "");
    }
    return text;
}

// The last non-empty line of a log
std::string last_line(const std::string& log) {
    std::size_t end = log.find_last_not_of("\r\n \t");
    if (end == std::string::npos) return {};
    const std::size_t begin = log.rfind('\n', end);
    return log.substr(begin == std::string::npos ? 0 : begin + 1,
                      end + 1 - (begin == std::string::npos ? 0 : begin + 1));
}

// Leftovers of a run that was killed: temporaries of the report folder and of our own files
void remove_stale(const fs::path& study_dir, const fs::path& work, const std::string& key) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(study_dir, ec)) {
        const std::string name = e.path().filename().string();
        if (name.starts_with(".") && name.find(".tmp-") != std::string::npos)
            fs::remove_all(e.path(), ec);
    }
    for (const auto& e : fs::directory_iterator(work, ec))
        if (e.path().filename().string().starts_with(key + "-")) fs::remove_all(e.path(), ec);
}

}  // namespace

std::optional<Status> read_status(const fs::path& out, const std::string& key) {
    const fs::path file = out / "studies" / key / "status.json";
    std::error_code ec;
    if (!fs::exists(file, ec)) return std::nullopt;
    try {
        const auto j = nlohmann::json::parse(detail::slurp(file));
        Status s;
        s.key = j.at("key").get<std::string>();
        s.content_key = j.at("content_key").get<std::string>();
        s.exit_code = j.at("exit_code").get<int>();
        s.error = j.at("error").get<std::string>();
        s.seconds = j.at("seconds").get<double>();
        s.engine = j.at("engine").get<std::string>();
        return s;
    } catch (const nlohmann::json::exception&) {
        return std::nullopt;  // unreadable: the task runs again
    }
}

bool needs_run(const fs::path& out, const Task& task, bool retry_failed) {
    const auto s = read_status(out, task.key);
    if (!s || s->content_key != task.content_key) return true;
    std::error_code ec;
    if (!fs::exists(out / "studies" / task.key / "report" / "report.html", ec)) return true;
    if (s->exit_code == 0) return false;
    const bool input_failure = s->exit_code >= 2 && s->exit_code <= 8;
    return retry_failed || !input_failure;
}

Status run_task(const fs::path& out, int index, const fs::path& report_exe,
                const std::string& engine) {
    const Plan plan = read_plan(out);
    if (index < 0 || index >= static_cast<int>(plan.tasks.size()))
        throw Error(Errc::Usage, "task " + std::to_string(index) + ": the plan has " +
                                     std::to_string(plan.tasks.size()) + " tasks");
    const Task& task = plan.tasks[static_cast<std::size_t>(index)];
    const fs::path study_dir = out / "studies" / task.key;
    const fs::path work = out / "work";
    fs::create_directories(study_dir);
    fs::create_directories(work);
    remove_stale(study_dir, work, task.key);

    // Stage the study's own files as links (a shared folder holds other studies' files too)
    const fs::path stage = work / (task.key + "-" + std::to_string(::getpid()));
    fs::create_directories(stage);
    for (std::size_t i = 0; i < task.files.size(); ++i) {
        char prefix[32];
        std::snprintf(prefix, sizeof prefix, "f%05zu-", i);
        fs::create_symlink(task.files[i], stage / (prefix + task.files[i].filename().string()));
    }

    // planecast-report into the study's report folder (fresh, or the previous report)
    std::vector<std::string> argv{report_exe.string(), stage.string(), "--out",
                                  (study_dir / "report").string()};
    argv.insert(argv.end(), plan.report_args.begin(), plan.report_args.end());
    const fs::path log_tmp = study_dir / (".report.log.tmp-" + std::to_string(::getpid()));
    std::error_code ec;
    fs::remove(log_tmp, ec);
    const auto t0 = std::chrono::steady_clock::now();
    Status s;
    s.key = task.key;
    s.content_key = task.content_key;
    s.engine = engine;
    try {
        s.exit_code = detail::wait_for(detail::spawn(argv, log_tmp, {{"PLANECAST_QUIET", "1"}}));
    } catch (const Error& e) {
        s.exit_code = static_cast<int>(e.code());
        s.error = e.what();
    }
    s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // The report names its input folder: here the staging folder, which stands for the study
    std::string log = scrub(detail::slurp(log_tmp), stage.string() + "/");
    for (std::size_t at = log.find(stage.string()); at != std::string::npos;
         at = log.find(stage.string(), at))
        log.replace(at, stage.string().size(), task.key);
    log = scrub(log, fs::absolute(out).string());
    fs::remove(log_tmp, ec);
    fs::remove_all(stage, ec);
    if (s.exit_code < 0)
        s.error = "planecast-report was killed by signal " + std::to_string(-s.exit_code);
    else if (s.exit_code != 0 && s.error.empty())
        s.error = last_line(log);
    if (s.exit_code != 0 && s.error.empty())
        s.error = "planecast-report exited with " + std::to_string(s.exit_code);

    // The log, then the status last: a status names a finished task
    detail::write_atomic(study_dir / "report.log", log);
    nlohmann::ordered_json j{{"format", "planecast-cohort-status/1"},
                             {"key", s.key},
                             {"content_key", s.content_key},
                             {"exit_code", s.exit_code},
                             {"error", s.error},
                             {"seconds", s.seconds},
                             {"engine", s.engine}};
    detail::write_atomic(study_dir / "status.json", j.dump(2) + "\n");
    return s;
}

}  // namespace planecast::cohort
