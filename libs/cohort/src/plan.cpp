// SPDX-License-Identifier: Apache-2.0 — libs/cohort/src/plan.cpp: find the studies of a cohort
// (every file's StudyInstanceUID), key their inputs by content, write/read plan.json + plan.csv.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <string_view>

#include "cohort_internal.hpp"
#include <nlohmann/json.hpp>

#include <planecast/cohort/cohort.hpp>
#include <planecast/core/error.hpp>
#include <planecast/core/parallel.hpp>
#include <planecast/dicom/derived.hpp>
#include <planecast/report/html.hpp>

namespace planecast::cohort {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace {

// The folders of a manifest: first CSV column, relative to the manifest; "folder" header allowed
std::vector<fs::path> read_manifest(const fs::path& manifest) {
    std::ifstream in(manifest);
    if (!in) throw Error(Errc::InputMissing, manifest.string() + ": cannot be read");
    std::vector<fs::path> folders;
    int line_no = 0;
    for (std::string line; std::getline(in, line);) {
        ++line_no;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        std::string first = line.substr(0, line.find(','));
        if (first.size() >= 2 && first.front() == '"' && first.back() == '"')
            first = first.substr(1, first.size() - 2);
        if (first.empty() || first[0] == '#' || (line_no == 1 && first == "folder")) continue;
        fs::path p =
            fs::path(first).is_absolute() ? fs::path(first) : manifest.parent_path() / first;
        std::error_code ec;
        if (!fs::is_directory(p, ec))
            throw Error(Errc::BadInput, manifest.string() + ":" + std::to_string(line_no) + ": " +
                                            first + " is not a folder");
        folders.push_back(fs::absolute(p).lexically_normal());
    }
    if (folders.empty()) throw Error(Errc::BadInput, manifest.string() + ": lists no folder");
    return folders;
}

// "DICM" at byte 128: a DICOM file (PS3.10 7.1), whether or not the rest can be read
bool has_dicm_preamble(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    char buf[132] = {};
    return in.read(buf, sizeof buf) && std::string_view(buf + 128, 4) == "DICM";
}

std::int64_t mtime_ns(const fs::path& p) {
    std::error_code ec;
    const auto t = fs::last_write_time(p, ec);
    return ec ? 0
              : std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
}

}  // namespace

namespace detail {

std::string content_key(const std::vector<fs::path>& files, const std::vector<std::string>& args,
                        std::uintmax_t* bytes) {
    std::ostringstream content;
    std::uintmax_t total = 0;
    for (const auto& f : files) {
        std::error_code ec;
        const auto size = fs::file_size(f, ec);
        total += ec ? 0 : size;
        content << f.string() << '\0' << (ec ? -1 : static_cast<long long>(size)) << '\0'
                << mtime_ns(f) << '\n';
    }
    for (const auto& a : args) content << a << '\0';
    if (bytes) *bytes = total;
    return hash_hex(content.str());
}

}  // namespace detail

Plan make_plan(const fs::path& input, const std::vector<std::string>& report_args, int threads) {
    std::error_code ec;
    if (!fs::exists(input, ec)) throw Error(Errc::InputMissing, input.string() + ": no such path");
    Plan plan;
    plan.report_args = report_args;
    if (fs::is_directory(input, ec))
        plan.inputs.push_back(fs::absolute(input).lexically_normal());
    else
        plan.inputs = read_manifest(input);

    // Every regular file under the inputs (symbolic links followed), each once
    std::set<fs::path> seen;
    std::vector<fs::path> files;
    for (const auto& root : plan.inputs) {
        for (auto it = fs::recursive_directory_iterator(
                 root, fs::directory_options::follow_directory_symlink |
                           fs::directory_options::skip_permission_denied);
             it != fs::recursive_directory_iterator(); ++it) {
            if (it->path().filename().string().starts_with(".")) {
                if (it->is_directory(ec)) it.disable_recursion_pending();
                continue;  // hidden files and temporaries (.NAME.tmp-PID-N) are never inputs
            }
            if (!it->is_regular_file(ec)) continue;
            const fs::path p = it->path().lexically_normal();
            if (seen.insert(p).second) files.push_back(p);
        }
    }
    std::sort(files.begin(), files.end());

    // Headers in parallel (pixel data is not read)
    std::vector<std::string> study(files.size()), modality(files.size()), why(files.size());
    core::parallel_for(static_cast<std::int64_t>(files.size()), threads, [&](std::int64_t i) {
        try {
            const dicom::SourceStudy s = dicom::read_source_study(files[i]);
            study[i] = s.study_uid;
            modality[i] = s.modality;
            if (s.study_uid.empty()) why[i] = "no StudyInstanceUID";
        } catch (const Error& e) {
            why[i] = e.what();
        }
    });

    // Group by StudyInstanceUID: a study split over folders is one task, a folder holding two
    // studies gives two. An unreadable DICOM file (DICM preamble, bad header) joins the study of
    // its folder when the folder holds exactly one; otherwise the folder's unreadable files are
    // a task of their own, which fails with the report's reason (never silently dropped).
    std::map<fs::path, std::set<std::string>> folder_studies;
    for (std::size_t i = 0; i < files.size(); ++i)
        if (!study[i].empty()) folder_studies[files[i].parent_path()].insert(study[i]);
    for (std::size_t i = 0; i < files.size(); ++i) {
        if (!study[i].empty() || !has_dicm_preamble(files[i])) continue;
        const auto& in_folder = folder_studies[files[i].parent_path()];
        study[i] = in_folder.size() == 1 ? *in_folder.begin()
                                         : "unreadable:" + files[i].parent_path().string();
    }
    std::map<std::string, Task> by_key;
    for (std::size_t i = 0; i < files.size(); ++i) {
        if (study[i].empty()) {
            plan.ignored.push_back({files[i], why[i]});
            continue;
        }
        const std::string key = report::pseudonym_key(study[i]);
        Task& t = by_key[key];
        t.key = key;
        t.files.push_back(files[i]);
        if (!modality[i].empty() && t.modalities.find(modality[i]) == std::string::npos)
            t.modalities.append(t.modalities.empty() ? "" : ",").append(modality[i]);
    }
    for (auto& [key, t] : by_key) {
        std::set<fs::path> folders;
        for (const auto& f : t.files) folders.insert(f.parent_path());
        t.folders.assign(folders.begin(), folders.end());
        t.content_key = detail::content_key(t.files, report_args, &t.bytes);
        t.index = static_cast<int>(plan.tasks.size());
        plan.tasks.push_back(std::move(t));
    }
    return plan;
}

void write_plan(const Plan& plan, const fs::path& out) {
    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec)
        throw Error(Errc::WriteFailed,
                    out.string() + ": cannot create the cohort folder (" + ec.message() + ")");
    ordered_json j;
    j["format"] = "planecast-cohort-plan/1";
    j["inputs"] = ordered_json::array();
    for (const auto& p : plan.inputs) j["inputs"].push_back(p.string());
    j["report_args"] = plan.report_args;
    j["tasks"] = ordered_json::array();
    std::ostringstream csv;
    csv << "index,key,content_key,files,bytes,modalities,folders\n";
    for (const auto& t : plan.tasks) {
        ordered_json tj{{"index", t.index},
                        {"key", t.key},
                        {"content_key", t.content_key},
                        {"bytes", t.bytes},
                        {"modalities", t.modalities}};
        tj["folders"] = ordered_json::array();
        std::string folders;
        for (const auto& f : t.folders) {
            tj["folders"].push_back(f.string());
            folders.append(folders.empty() ? "" : ";").append(f.string());
        }
        tj["files"] = ordered_json::array();
        for (const auto& f : t.files) tj["files"].push_back(f.string());
        j["tasks"].push_back(tj);
        csv << t.index << ',' << t.key << ',' << t.content_key << ',' << t.files.size() << ','
            << t.bytes << ',' << detail::csv_field(t.modalities) << ','
            << detail::csv_field(folders) << '\n';
    }
    j["ignored"] = ordered_json::array();
    for (const auto& g : plan.ignored)
        j["ignored"].push_back({{"file", g.file.string()}, {"reason", g.reason}});
    detail::write_atomic(out / "plan.json", j.dump(2) + "\n");
    detail::write_atomic(out / "plan.csv", csv.str());
}

Plan read_plan(const fs::path& out) {
    const fs::path file = out / "plan.json";
    std::error_code ec;
    if (!fs::exists(file, ec))
        throw Error(Errc::InputMissing,
                    file.string() + ": no such file (run `planecast-cohort plan` first)");
    try {
        const auto j = nlohmann::json::parse(detail::slurp(file));
        if (j.at("format") != "planecast-cohort-plan/1")
            throw Error(Errc::BadInput, file.string() + ": not a planecast-cohort plan");
        Plan plan;
        for (const auto& p : j.at("inputs")) plan.inputs.emplace_back(p.get<std::string>());
        plan.report_args = j.at("report_args").get<std::vector<std::string>>();
        for (const auto& tj : j.at("tasks")) {
            Task t;
            t.index = tj.at("index").get<int>();
            t.key = tj.at("key").get<std::string>();
            t.content_key = tj.at("content_key").get<std::string>();
            t.bytes = tj.at("bytes").get<std::uintmax_t>();
            t.modalities = tj.at("modalities").get<std::string>();
            for (const auto& f : tj.at("folders")) t.folders.emplace_back(f.get<std::string>());
            for (const auto& f : tj.at("files")) t.files.emplace_back(f.get<std::string>());
            if (t.index != static_cast<int>(plan.tasks.size()))
                throw Error(Errc::BadInput, file.string() + ": task indices out of order");
            plan.tasks.push_back(std::move(t));
        }
        for (const auto& g : j.at("ignored"))
            plan.ignored.push_back(
                {g.at("file").get<std::string>(), g.at("reason").get<std::string>()});
        return plan;
    } catch (const nlohmann::json::exception& e) {
        throw Error(Errc::BadInput, file.string() + ": " + e.what());
    }
}

}  // namespace planecast::cohort
