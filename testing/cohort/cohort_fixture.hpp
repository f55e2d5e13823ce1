// SPDX-License-Identifier: Apache-2.0 — testing/cohort/cohort_fixture.hpp: a phantom cohort on
// disk (studies alone, two sharing a folder, one split over two folders, one corrupt, one
// non-image, one carrying canary PHI, a stray text file) and helpers to run the apps.
#pragma once

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include <planecast/dicom/write.hpp>
#include <planecast/phantom/scene.hpp>
#include <planecast/testing/canaries.hpp>
#include <planecast/testing/chromium.hpp>
#include <planecast/testing/process.hpp>

namespace cohort_test {

namespace fs = std::filesystem;

inline const fs::path kBin = fs::path(PLANECAST_BINARY_DIR) / "bin";
inline const std::string kCohort = (kBin / "planecast-cohort").string();
// Small and fast: every report is a 32-pixel render of a 32 × 32 × 10 stack, no bench sweep
inline const std::string kReportArgs = "--size 32 --planes 3 --no-bench";

// The canaries and the search for them, the apps run as processes, files read
using planecast::testing::expect_no_canary;
using planecast::testing::have;
using planecast::testing::kCanaries;
using planecast::testing::run;
inline constexpr auto& slurp = planecast::testing::bytes_of;

inline fs::path fresh_dir(const std::string& name) {
    const fs::path d = fs::path(PLANECAST_BINARY_DIR) / "testing-cohort" / name;
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

// A small head/heart phantom scene; `extra` adds JSON keys
inline std::vector<std::string> write_scene(const fs::path& dir, int seed,
                                            const std::string& extra = {},
                                            const char* phantom = "head", int extent = 32) {
    const double mm = 250.0 / extent;
    const std::string text =
        "{\"phantom\": \"" + std::string(phantom) + "\", \"seed\": " + std::to_string(seed) +
        ", \"geometry\": {\"extent\": [" + std::to_string(extent) + ", " + std::to_string(extent) +
        ", 10], \"spacing\": [" + std::to_string(mm) + ", " + std::to_string(mm) +
        ", 12]}, \"storage\": {\"rescale_intercept\": -1024}, \"series\": "
        "{\"number\": " +
        std::to_string(seed) + "}" + (extra.empty() ? "" : ", " + extra) + "}";
    const auto scene =
        planecast::phantom::parse_scene(text, "scene " + std::to_string(seed), "cohort");
    fs::create_directories(dir);
    std::vector<fs::path> before;
    for (const auto& e : fs::directory_iterator(dir)) before.push_back(e.path());
    planecast::dicom::write_study(scene, dir, 1);
    std::vector<std::string> names;  // the files this study added to the folder
    for (const auto& e : fs::directory_iterator(dir))
        if (std::find(before.begin(), before.end(), e.path()) == before.end())
            names.push_back(e.path().string());
    std::sort(names.begin(), names.end());
    return names;
}

struct Study {
    std::string name;
    std::vector<std::string> files;  ///< absolute paths of its files
    bool good = true;
};

inline const std::string kCanaryIdentity =
    "\"patient\": {\"name\": \"ZQXCANARYNAME^ZQX\", \"id\": \"ZQXID4711\", "
    "\"birth_date\": \"19230817\"}, \"study\": {\"accession\": \"ZQXACC0815\", "
    "\"institution\": \"ZQXINSTITUT\", \"date\": \"20190923\", \"time\": \"235959\"}";

// The cohort of issue 16's acceptance 1 (14 studies), under `root`
inline std::vector<Study> make_cohort(const fs::path& root) {
    std::vector<Study> s;
    for (int i = 1; i <= 6; ++i) {
        std::string extra;
        if (i == 2) extra = "\"acquisition\": {\"tilt_deg\": 15}";
        if (i == 3) extra = "\"acquisition\": {\"missing_slices\": [4]}";
        if (i == 4)
            extra =
                "\"acquisition\": {\"slice_offsets_mm\": [0, 12, 24, 36, 50, 62, 74, 86, 98, "
                "110]}";
        char name[16];
        std::snprintf(name, sizeof name, "s%02d", i);
        s.push_back(
            {name, write_scene(root / "site-a" / name, i, extra, i % 2 ? "head" : "heart")});
    }
    for (int i = 7; i <= 8; ++i)
        s.push_back({"s0" + std::to_string(i),
                     write_scene(root / "site-b" / ("s0" + std::to_string(i)), i)});
    // Two studies in one folder (different series numbers, so different file names)
    s.push_back({"shared-9", write_scene(root / "site-b" / "shared", 9)});
    s.push_back({"shared-10", write_scene(root / "site-b" / "shared", 10, {}, "heart")});
    // One study split over two folders
    {
        Study split{"split", {}};
        const auto files = write_scene(root / "split" / "part1", 11);
        fs::create_directories(root / "split" / "part2");
        for (std::size_t i = 0; i < files.size(); ++i) {
            fs::path f = files[i];
            if (i % 2) {
                const fs::path moved = root / "split" / "part2" / f.filename();
                fs::rename(f, moved);
                f = moved;
            }
            split.files.push_back(f.string());
        }
        s.push_back(split);
    }
    // A corrupt study: headers intact, pixel data cut short in every file
    {
        Study bad{"corrupt", write_scene(root / "site-c" / "corrupt", 12), false};
        for (const auto& f : bad.files) fs::resize_file(f, fs::file_size(f) - 600);
        s.push_back(bad);
    }
    // A non-image study: only its Basic Text SR is left
    {
        Study sr{"non-image", {}, false};
        for (const auto& f : write_scene(root / "site-c" / "report-only", 13,
                                         "\"extras\": {\"structured_report\": true}")) {
            if (fs::path(f).filename().string().rfind("CT", 0) == 0)
                fs::remove(f);
            else
                sr.files.push_back(f);
        }
        s.push_back(sr);
    }
    // The canary study: identity in every tag the report must never show
    s.push_back({"canary", write_scene(root / "site-c" / "canary", 14, kCanaryIdentity)});
    // Not DICOM at all
    std::ofstream(root / "README.txt") << "cohort notes\n";
    return s;
}

// plan.json's task holding `file`, or -1
inline int task_of(const nlohmann::json& plan, const std::string& file) {
    for (const auto& t : plan["tasks"])
        for (const auto& f : t["files"])
            if (f.get<std::string>() == file) return t["index"].get<int>();
    return -1;
}

inline std::string key_of(const nlohmann::json& plan, const Study& s) {
    const int i = task_of(plan, s.files.front());
    return i < 0 ? std::string()
                 : plan["tasks"][static_cast<std::size_t>(i)]["key"].get<std::string>();
}

// cohort.json rows by key, without what depends on the machine or the engine (timings)
inline std::map<std::string, nlohmann::json> comparable_rows(const fs::path& out) {
    std::map<std::string, nlohmann::json> rows;
    const auto summary = nlohmann::json::parse(slurp(out / "cohort.json"));
    for (auto row : summary["rows"]) {
        row.erase("seconds");
        rows[row["key"].get<std::string>()] = row;
    }
    return rows;
}

}  // namespace cohort_test
