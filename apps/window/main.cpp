// SPDX-License-Identifier: Apache-2.0 — apps/window/main.cpp: planecast-window IN --out IMAGE
// (--preset NAME | --window W,L | --file-window [INDEX]) [view options]: a windowed 2-D plane or
// montage of a volume file or a DICOM series folder. Flags and exit codes: docs/window.md.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <planecast/app/app.hpp>
#include <planecast/core/output_paths.hpp>
#include <planecast/core/text_file.hpp>
#include <planecast/imageio/image.hpp>
#include <planecast/imageio/render_image.hpp>
#include <planecast/volume/source.hpp>
#include <planecast/window/request.hpp>

namespace fs = std::filesystem;
namespace pw = planecast::window;
using planecast::Errc;
using planecast::Error;

int main(int argc, char** argv) {
    CLI::App cli{
        "Window a CT volume or DICOM series into an 8/16-bit grey image of one plane "
        "(axial, coronal, sagittal, oblique, or an acquired slice as stored) or a montage.",
        "planecast-window"};
    pw::WindowRequest r;
    std::string in, out, presets_file, which, preset, wl;
    std::vector<int> file_window;
    int threads = 0, montage = 0;
    bool list = false, json = false;
    cli.add_option("IN", in, "volume file (.nrrd, .nii, .nii.gz, .mha) or DICOM series folder");
    cli.add_option("--out", out, "output image: .png, .tif or .tiff");
    auto* o_preset = cli.add_option("--preset", preset, "named window (see --list)");
    auto* o_window = cli.add_option("--window", wl, "explicit window W,L in HU, e.g. 80,40");
    auto* o_file = cli.add_option("--file-window", file_window,
                                  "the DICOM file's own window (0-based INDEX, default 0)")
                       ->expected(0, 1);
    o_preset->excludes(o_window)->excludes(o_file);
    o_window->excludes(o_file);
    cli.add_option("--function", r.function, "VOI function: linear, linear-exact or sigmoid")
        ->capture_default_str();
    cli.add_option("--view", r.view,
                   "axial, coronal, sagittal, oblique:NX,NY,NZ (true LPS planes) or acquired "
                   "(slice K as stored)")
        ->capture_default_str();
    cli.add_option("--slice", r.slice, "mid, a plane INDEX, or a position in mm (e.g. -35mm)")
        ->capture_default_str();
    cli.add_option("--bits", r.bits, "8 or 16")->capture_default_str();
    cli.add_option("--montage", montage, "N evenly spaced planes in a grid (ignores --slice)");
    cli.add_option("--presets", presets_file, "JSON file adding/overriding window presets");
    cli.add_option("--series", which, "series index or SeriesInstanceUID (DICOM folders)");
    cli.add_option("--threads", threads, "threads for DICOM decoding (0 = all cores)");
    cli.add_flag("--list", list, "print the window and transfer-function presets and exit");
    cli.add_flag("--json", json, "with --list: print JSON");

    return planecast::app::run(cli, argc, argv, [&] {
        pw::WindowPresets presets;
        if (!presets_file.empty())
            presets.add_json(planecast::core::read_text_file(presets_file), presets_file);
        if (list) {
            std::fputs(pw::presets_listing(presets, json).c_str(), stdout);
            return 0;
        }

        // Validate every option before reading any input
        if (in.empty()) throw Error(Errc::Usage, "IN is required (see --help)");
        if (out.empty()) throw Error(Errc::Usage, "--out is required (see --help)");
        planecast::core::check_output_paths({in, presets_file}, {{out, "--out"}});
        if (o_preset->count() > 0) r.preset = preset;
        if (o_window->count() > 0) r.wl = wl;
        if (cli.count("--montage") > 0) r.montage = montage;
        if (o_file->count() > 0) r.file_window = file_window.empty() ? 0 : file_window[0];
        const pw::CheckedRequest request = pw::check_request(r, presets);

        // The one volume source: a volume file as it is; a DICOM series as stored for the
        // acquired view, else as acquired unless sheared or irregular (then resampled to LPS at
        // the true positions, so that the LPS views are true LPS planes)
        std::error_code ec;
        if (!fs::exists(in, ec)) throw Error(Errc::InputMissing, in + ": no such file or folder");
        namespace pv = planecast::volume;
        const pv::VolumeSource src = pv::load_volume_source(
            in, {.threads = threads,
                 .series = which,
                 .grid = request.view.kind == pw::ViewKind::Acquired
                             ? pv::SourceGrid::Acquired
                             : pv::SourceGrid::AcquiredUnlessIrregularOrSheared});
        for (const auto& note : src.provenance.notes)
            std::fprintf(stderr, "planecast-window: note: %s\n", note.c_str());
        const auto& p = src.provenance;
        const pw::StoredWindows stored{p.dicom,
                                       p.meta.window_centers,
                                       p.meta.window_widths,
                                       p.slice_window_centers,
                                       p.slice_window_widths,
                                       p.slice_positions};
        const pw::WindowedImage w = pw::window_image(src.volume, stored, request, in);
        if (!w.note.empty()) std::fprintf(stderr, "planecast-window: note: %s\n", w.note.c_str());

        // Write the image with its parameters (no PHI) in the file's metadata
        namespace io = planecast::imageio;
        io::Image image = io::grey_to_image(w.grey.pixels, w.grey.width, w.grey.height,
                                            r.bits == 8 ? io::PixelType::U8 : io::PixelType::U16);
        image.metadata.emplace_back("planecast:window", w.params);
        planecast::imageio::write_image(out, image);
        return 0;
    });
}
