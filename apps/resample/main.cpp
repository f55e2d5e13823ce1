// SPDX-License-Identifier: Apache-2.0 — apps/resample/main.cpp: planecast-resample IN --out OUT
// [--spacing keep|iso|SX,SY,SZ] [--interp ...] [--orient ...] [--pad HU]; see docs/volume.md.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include <planecast/app/app.hpp>
#include <planecast/app/outputs.hpp>
#include <planecast/core/atomic_file.hpp>
#include <planecast/core/output_paths.hpp>
#include <planecast/volume/resample.hpp>
#include <planecast/volume/volume_io.hpp>

namespace {

using planecast::Errc;
using planecast::Error;
namespace fs = std::filesystem;
namespace volume = planecast::volume;

// Offsets stored in the file (planecast-import of an uneven stack) unless --slice-offsets
// FILE.json gives them: [o0, o1, ...] or {"slice_offsets_mm": [...]} (mm along the
// volume's k axis), or {"slice_positions_lps_mm": [[x,y,z], ...]} (each slice's first voxel).
volume::Stack load_stack(const std::string& in, const std::string& offsets_file) {
    volume::Stack stack;
    auto file = volume::read_volume_file(in);
    stack.volume = std::move(file.volume);
    if (offsets_file.empty()) {
        stack.slice_offsets_mm = std::move(file.slice_offsets_mm);
        return stack;
    }
    std::ifstream f(offsets_file);
    if (!f) throw Error(Errc::InputMissing, offsets_file + ": cannot open for reading");
    nlohmann::json j;
    try {
        f >> j;
        if (j.is_object() && j.contains("slice_positions_lps_mm")) {
            std::vector<planecast::core::Vec3> positions;
            for (const auto& p : j.at("slice_positions_lps_mm"))
                positions.push_back(
                    {p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>()});
            return volume::stack_from_positions(std::move(stack.volume), positions);
        }
        const auto& a = j.is_object() ? j.at("slice_offsets_mm") : j;
        stack.slice_offsets_mm = a.get<std::vector<double>>();
    } catch (const nlohmann::json::exception& e) {
        throw Error(Errc::BadInput, offsets_file +
                                        ": expected a JSON array of slice offsets or "
                                        "\"slice_offsets_mm\" / \"slice_positions_lps_mm\" (" +
                                        std::string(e.what()) + ")");
    }
    return stack;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App cli{
        "Resample an oriented stack onto a regular orthogonal grid (de-shear gantry tilt, "
        "regularise slice spacing, reorient).",
        "planecast-resample"};
    std::string in, out, sidecar, offsets, spacing = "keep", interp = "linear", orient = "keep";
    double pad = -1024.0;
    std::optional<double> padding_value;
    int threads = 0;
    bool json = false;
    cli.add_option("IN", in, "input volume: .nrrd, .nii, .nii.gz or .mha")->required();
    cli.add_option("--out", out, "output volume: .nrrd, .nii, .nii.gz or .mha")->required();
    cli.add_option("--spacing", spacing, "keep | iso (smallest input spacing) | SX,SY,SZ in mm")
        ->capture_default_str();
    cli.add_option("--interp", interp, "nearest | linear | bspline (cubic) | sinc (windowed)")
        ->capture_default_str();
    cli.add_option("--orient", orient, "keep (de-sheared input axes) | lps | ras")
        ->capture_default_str();
    cli.add_option("--pad", pad, "HU outside the acquired field of view")->capture_default_str();
    cli.add_option("--padding-value", padding_value,
                   "input voxels equal to this HU are excluded from interpolation");
    cli.add_option("--slice-offsets", offsets,
                   "JSON per-slice offsets (mm along k) or positions (an import sidecar), "
                   "instead of those the file carries");
    cli.add_option("--threads", threads, "threads (0 = all cores)")->capture_default_str();
    cli.add_option("--sidecar", sidecar, "JSON sidecar recording the transform (default: none)");
    cli.add_flag("--json", json, "print the transform as JSON on stdout");
    return planecast::app::run(cli, argc, argv, [&] {
        // Options first: a usage error never touches the files
        const volume::ResampleOptions o =
            volume::resample_options(spacing, interp, orient, pad, padding_value, threads);
        const std::string ext = planecast::app::volume_extension(out);
        planecast::core::check_output_paths({in, offsets},
                                            {{out, "--out"}, {sidecar, "--sidecar"}});

        // Read, plan (refuses an oversized grid before allocating), resample
        volume::Stack stack = load_stack(in, offsets);
        volume::ResampleResult r;
        try {
            r = volume::resample(std::move(stack), o);
        } catch (const Error& e) {
            throw Error(e.code(), in + ": " + e.what());  // name the file the problem is in
        }
        const std::string transform = volume::to_json(r);

        // Both to temporaries, then committed together: a failure leaves neither
        std::optional<planecast::core::AtomicOutput> side_out;
        planecast::core::AtomicOutput vol_out(out, ext);
        if (!sidecar.empty()) {
            side_out.emplace(sidecar);
            std::ofstream f(side_out->temp_path());
            f << transform << "\n";
            f.close();
            if (!f) throw Error(Errc::WriteFailed, sidecar + ": could not be written");
        }
        planecast::app::write_temporary(
            vol_out, [&](const fs::path& t) { volume::write_volume(t, r.volume); });
        planecast::core::AtomicOutput::commit_all({&vol_out, side_out ? &*side_out : nullptr});
        for (const auto& w : volume::warning_lines(r.warnings, r.transform.gaps))
            std::fprintf(stderr, "planecast-resample: warning: %s\n", w.c_str());
        if (json) std::printf("%s\n", transform.c_str());
        return 0;
    });
}
