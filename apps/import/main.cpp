// SPDX-License-Identifier: Apache-2.0 — apps/import/main.cpp: planecast-import DIR [--series
// INDEX|UID]
// --out FILE.nrrd|.nii|.nii.gz|.mha [--sidecar FILE.json] [--time-point N|all|75%]; outputs
// written atomically. A 4-D series (issue 31) is written whole with a time axis by default.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <planecast/app/app.hpp>
#include <planecast/app/outputs.hpp>
#include <planecast/core/atomic_file.hpp>
#include <planecast/core/output_paths.hpp>
#include <planecast/dicom/report_json.hpp>
#include <planecast/dicom/series.hpp>
#include <planecast/volume/resample.hpp>
#include <planecast/volume/volume_io.hpp>

namespace {

using planecast::Errc;
using planecast::Error;
namespace dicom = planecast::dicom;

// The 4th axis' spacing: the median interval between time points (1 s without times)
double median_interval(const std::vector<dicom::TimePoint>& tps) {
    std::vector<double> d;
    for (std::size_t t = 1; t < tps.size(); ++t)
        if (tps[t].time_s && tps[t - 1].time_s) d.push_back(*tps[t].time_s - *tps[t - 1].time_s);
    if (d.size() + 1 != tps.size() || d.empty()) return 1.0;
    std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
    const double m = d[d.size() / 2];
    return m > 0.0 ? m : 1.0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App cli{"Import one DICOM series as an oriented volume with a JSON sidecar.",
                 "planecast-import"};
    std::string dir, which, out, sidecar;
    int threads = 0;
    cli.add_option("DIR", dir, "folder (searched recursively) or one file")->required();
    cli.add_option("--series", which, "series index (planecast-scan) or SeriesInstanceUID");
    cli.add_option("--out", out, "output volume: .nrrd, .nii, .nii.gz or .mha")->required();
    cli.add_option("--sidecar", sidecar, "JSON sidecar (default: OUT with .json)");
    cli.add_option("--threads", threads, "decoding threads (0 = all cores)");
    std::string philips = "display";
    cli.add_option("--philips-scaling", philips,
                   "Philips MR values: display (public rescale, default) or float (private "
                   "MRScaleSlope, dcm2niix's default); recorded in the sidecar")
        ->check(CLI::IsMember({"display", "float"}))
        ->capture_default_str();
    std::string time_point = "all";
    cli.add_option("--time-point", time_point,
                   "4-D series: all (a 4-D file, time the 4th axis), an index N (0-based) or a "
                   "cardiac phase such as 75% (the nearest phase)")
        ->capture_default_str();
    return planecast::app::run(cli, argc, argv, [&] {
        // Outputs checked before anything is read: never an input, never each other
        const std::string ext = planecast::app::volume_extension(out);
        std::string side = sidecar;
        if (side.empty()) side = out.substr(0, out.size() - ext.size()) + ".json";
        planecast::core::check_output_paths({dir}, {{out, "--out"}, {side, "--sidecar"}});

        dicom::ScanReport report;
        const auto all = dicom::scan(dir, report, {threads});
        const auto& series = dicom::select_series(all, report, dir, which);
        dicom::ImportOptions options;
        options.threads = threads;
        options.philips_scaling =
            philips == "float" ? dicom::PhilipsScaling::Float : dicom::PhilipsScaling::Display;
        options.time_point = dicom::parse_time_point(time_point, series);
        const auto imported = dicom::import_series(series, options);

        // Both to temporaries, then committed together: a failure leaves neither
        planecast::core::AtomicOutput side_out(side), vol_out(out, ext);
        {
            std::ofstream f(side_out.temp_path());
            f << dicom::sidecar_json(imported);
            f.close();
            if (!f) throw Error(Errc::WriteFailed, side + ": could not be written");
        }
        // The true slice positions travel in the file (NRRD/MHA; NIfTI refuses an uneven stack)
        const bool four_d = imported.time_point == dicom::kAllTimePoints;
        const auto& grid = four_d ? imported.time_geometry : imported.volume.geometry();
        const auto offsets =
            planecast::volume::slice_offsets_from_positions(grid, imported.slice_positions);
        if (four_d && planecast::volume::offsets_needed(grid, offsets))
            throw Error(Errc::Unsupported,
                        out +
                            ": a 4-D file cannot keep an uneven stack's slice positions; "
                            "import one --time-point N (NRRD/MHA keep them)");
        planecast::app::write_temporary(vol_out, [&](const std::filesystem::path& t) {
            if (four_d)
                planecast::volume::write_volume_4d(
                    t, imported.volume, imported.time_geometry,
                    static_cast<std::int64_t>(imported.time_points.size()),
                    median_interval(imported.time_points));
            else
                planecast::volume::write_volume(t, imported.volume, offsets);
        });
        planecast::core::AtomicOutput::commit_all({&vol_out, &side_out});
        // Grouped: unreadable files of no known series (maybe slices of this one) are among
        // them as unreadable_file_skipped; the sidecar lists every instance
        for (const auto& line : dicom::warning_lines(imported.warnings))
            std::fprintf(stderr, "planecast-import: warning: %s\n", line.c_str());
        const bool nifti = out.size() > 4 && (out.compare(out.size() - 4, 4, ".nii") == 0 ||
                                              out.compare(out.size() - 3, 3, ".gz") == 0);
        if (nifti && !imported.volume.geometry().is_orthonormal(1e-6))
            std::fprintf(stderr,
                         "planecast-import: warning: %s: sheared (gantry-tilt) grid in NIfTI: the "
                         "sform holds the sheared affine, the qform only the closest orthogonal "
                         "frame (tools that read the qform see the slices unsheared)\n",
                         out.c_str());
        return 0;
    });
}
