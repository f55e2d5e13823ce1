// SPDX-License-Identifier: Apache-2.0 — apps/phantom/main.cpp: planecast-phantom writes the
// synthetic DICOM CT study a scene declares. Flags and exit codes: docs/phantom.md.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>

#include <nlohmann/json.hpp>

#include <planecast/app/app.hpp>
#include <planecast/core/atomic_file.hpp>
#include <planecast/core/error.hpp>
#include <planecast/core/output_paths.hpp>
#include <planecast/dicom/write.hpp>
#include <planecast/phantom/scene.hpp>

namespace {

namespace fs = std::filesystem;
using planecast::Errc;
using planecast::Error;

struct Options {
    std::string scene, out;
    bool force = false, json = false;
    int threads = 0;
};

// Refuses an existing non-empty output unless --force (then it is replaced on commit only).
void check_target(const fs::path& out, bool force) {
    std::error_code ec;
    if (!fs::exists(out, ec)) return;
    if (!fs::is_directory(out, ec))
        throw Error(Errc::WriteFailed, out.string() + ": exists and is not a folder");
    if (!force && !fs::is_empty(out, ec))
        throw Error(Errc::WriteFailed, out.string() + ": folder is not empty (use --force)");
}

void print_text(const planecast::phantom::Scene& scene, const fs::path& out,
                const planecast::dicom::WriteSummary& s) {
    std::printf("planecast-phantom: %s -> %s: %zu files, %zu series, %.1f MB\n", scene.name.c_str(),
                out.string().c_str(), s.files.size(), s.series.size(), double(s.bytes) / 1e6);
    for (const auto& series : s.series)
        std::printf("  series %3d %s %-9s %4d files %4d images  %s\n", series.number,
                    series.modality.c_str(), series.kind.c_str(), series.files, series.frames,
                    series.description.c_str());
}

void print_json(const planecast::phantom::Scene& scene, const fs::path& out,
                const planecast::dicom::WriteSummary& s, double seconds) {
    const auto& e = scene.geometry.extent;
    const double voxels = double(e[0]) * double(e[1]) * double(e[2]);
    nlohmann::json j{{"scene", scene.name},
                     {"phantom", to_string(scene.anatomy)},
                     {"out", out.string()},
                     {"seconds", seconds},
                     {"ns_per_voxel", seconds * 1e9 / voxels},
                     {"files", s.files.size()},
                     {"bytes", s.bytes},
                     {"transfer_syntax", to_string(scene.storage.syntax)}};
    for (const auto& series : s.series)
        j["series"].push_back({{"number", series.number},
                               {"modality", series.modality},
                               {"kind", series.kind},
                               {"description", series.description},
                               {"files", series.files},
                               {"images", series.frames}});
    for (const auto& f : s.files)
        j["file_list"].push_back(
            {{"name", f.name}, {"bytes", f.bytes}, {"series", f.series_number}});
    for (const auto& p : planecast::phantom::plaques(scene.anatomy))
        j["plaques"].push_back({{"vessel", p.vessel},
                                {"calcified", p.calcified},
                                {"centre_lps_mm", {p.centre.x, p.centre.y, p.centre.z}},
                                {"radius_mm", p.radius_mm},
                                {"hu", p.hu},
                                {"volume_mm3", p.volume_mm3},
                                {"calcium_mass_mg", p.calcium_mass_mg}});
    std::printf("%s\n", j.dump(2).c_str());
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App cli{"Write the synthetic DICOM CT study a scene file declares (docs/phantom.md).",
                 "planecast-phantom"};
    Options o;
    cli.add_option("--scene", o.scene, "scene file (data-synthetic/scenes/NAME.json)")->required();
    cli.add_option("--out", o.out, "output study folder (created atomically)")->required();
    cli.add_flag("--force", o.force, "replace an existing non-empty output folder");
    cli.add_flag("--json", o.json, "print what was written as JSON");
    cli.add_option("--threads", o.threads, "worker threads (0 = all cores)")
        ->check(CLI::Range(0, 256));
    return planecast::app::run(cli, argc, argv, [&] {
        // Validate everything before creating anything: scene, then the target folder.
        const planecast::phantom::Scene scene = planecast::phantom::read_scene(o.scene);
        fs::path out = fs::path(o.out).lexically_normal();
        if (out.filename().empty()) out = out.parent_path();  // "study/" names "study"
        planecast::core::check_output_paths({o.scene}, {{out, "--out", true}});
        check_target(out, o.force);
        planecast::core::AtomicDirectory dir(out);
        const auto t0 = std::chrono::steady_clock::now();
        const auto summary = planecast::dicom::write_study(scene, dir.temp_path(), o.threads);
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        dir.commit();
        if (o.json)
            print_json(scene, out, summary, seconds);
        else
            print_text(scene, out, summary);
        return 0;
    });
}
