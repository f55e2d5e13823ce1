// SPDX-License-Identifier: Apache-2.0 — apps/resample/main.cpp: planecast-resample IN --out OUT
// [--spacing keep|iso|SX,SY,SZ] [--interp ...] [--orient ...] [--pad HU]; see docs/volume.md.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include <planecast/app/app.hpp>
#include <planecast/app/outputs.hpp>
#include <planecast/core/atomic_file.hpp>
#include <planecast/core/output_paths.hpp>
#include <planecast/volume/resample.hpp>
#include <planecast/volume/stack_file.hpp>
#include <planecast/volume/volume_io.hpp>

using planecast::Errc;
using planecast::Error;
namespace fs = std::filesystem;
namespace volume = planecast::volume;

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

        // Read (offsets from the file unless --slice-offsets), plan (refuses an oversized grid
        // before allocating), resample
        volume::Stack stack = volume::read_stack(in, offsets);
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
