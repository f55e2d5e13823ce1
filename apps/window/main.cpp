// SPDX-License-Identifier: Apache-2.0 — apps/window/main.cpp: planecast-window IN --out IMAGE
// (--preset NAME | --window W,L | --file-window [INDEX]) [view options]: a windowed 2-D plane or
// montage of a volume file or a DICOM series folder. Flags and exit codes: docs/window.md.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <planecast/app/app.hpp>
#include <planecast/core/output_paths.hpp>
#include <planecast/dicom/series.hpp>
#include <planecast/imageio/image.hpp>
#include <planecast/volume/resample.hpp>
#include <planecast/volume/volume_io.hpp>
#include <planecast/window/file_window.hpp>
#include <planecast/window/mpr.hpp>
#include <planecast/window/presets.hpp>
#include <planecast/window/transfer.hpp>
#include <planecast/window/voi.hpp>

namespace {

namespace fs = std::filesystem;
namespace pw = planecast::window;
namespace dicom = planecast::dicom;
using planecast::Errc;
using planecast::Error;

struct Input {
    planecast::core::Volume volume;
    std::vector<double> centers, widths;  // the file's own windows (DICOM only)
    std::vector<std::vector<double>> slice_centers, slice_widths;  // each slice's own
    std::vector<planecast::core::Vec3> slice_positions;
    bool dicom = false;
};

// A DICOM folder (scan + import one series) or a volume file (read_volume).
Input read_input(const std::string& in, const std::string& which, int threads) {
    std::error_code ec;
    if (!fs::exists(in, ec)) throw Error(Errc::InputMissing, in + ": no such file or folder");
    Input out;
    if (!fs::is_directory(in, ec)) {
        out.volume = planecast::volume::read_volume(in);
        return out;
    }
    dicom::ScanReport report;
    const auto all = dicom::scan(in, report, {threads});
    const dicom::SeriesInfo* pick = &dicom::select_series(all, report, in, which);
    dicom::ImportOptions options;
    options.threads = threads;
    auto imported = dicom::import_series(*pick, options);
    // An irregular stack (missing slice, varying spacing) is resampled at the slices' true
    // positions, as planecast-resample and planecast-render do, so every view and every mm
    // address is where the patient is (issue 18)
    std::vector<planecast::core::Vec3> positions;
    for (const auto& s : pick->slices) positions.push_back(s.position);
    const auto& g = imported.volume.geometry();
    bool irregular = false;
    for (std::size_t k = 0; k < positions.size() && positions.size() == std::size_t(g.extent[2]);
         ++k)
        irregular =
            irregular || planecast::core::norm(positions[k] - g.origin -
                                               g.direction.column(2) * (double(k) * g.spacing[2])) >
                             0.01 * g.spacing[2];
    if (irregular) {
        auto rs = planecast::volume::resample_acquired_to_lps(std::move(imported.volume), positions,
                                                              threads);
        std::fprintf(stderr,
                     "planecast-window: note: %s: irregular slice positions: resampled to LPS "
                     "at the true positions (planes index the resampled grid)\n",
                     in.c_str());
        imported.volume = std::move(rs.volume);
    }
    out.volume = std::move(imported.volume);
    out.centers = imported.meta.window_centers;
    out.widths = imported.meta.window_widths;
    out.slice_centers = std::move(imported.slice_window_centers);
    out.slice_widths = std::move(imported.slice_window_widths);
    out.slice_positions = std::move(imported.slice_positions);
    out.dicom = true;
    return out;
}

// "W,L" → {centre L, width W}.
pw::VoiWindow parse_wl(const std::string& text) {
    const auto comma = text.find(',');
    double w = 0, l = 0;
    std::istringstream ws(text.substr(0, comma)),
        ls(comma == std::string::npos ? std::string() : text.substr(comma + 1));
    ws.imbue(std::locale::classic());
    ls.imbue(std::locale::classic());
    if (comma == std::string::npos || !(ws >> w) || !(ls >> l) || !(ws >> std::ws).eof() ||
        !(ls >> std::ws).eof())
        throw Error(Errc::Usage, "--window " + text + ": expected W,L (e.g. 80,40)");
    return {l, w, pw::VoiFunction::Linear};
}

std::string read_text(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw Error(Errc::InputMissing, path + ": cannot read");
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

void print_list(const pw::WindowPresets& presets, bool json) {
    if (json) {
        nlohmann::json j;
        for (const auto& p : presets.all())
            j["window_presets"].push_back({{"name", p.name},
                                           {"group", p.group},
                                           {"width", p.width},
                                           {"level", p.level},
                                           {"source", p.source}});
        j["transfer_function_presets"] = pw::tf_preset_names();
        std::printf("%s\n", j.dump(2).c_str());
        return;
    }
    std::printf("%-18s %-8s %7s %7s  %s\n", "window preset", "group", "W", "L", "source");
    for (const auto& p : presets.all())
        std::printf("%-18s %-8s %7g %7g  %s\n", p.name.c_str(), p.group.c_str(), p.width, p.level,
                    p.source.c_str());
    std::printf("\ntransfer-function presets (planecast-render):");
    for (const auto& n : pw::tf_preset_names()) std::printf(" %s", n.c_str());
    std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App cli{
        "Window a CT volume or DICOM series into an 8/16-bit grey image of one plane "
        "(axial, coronal, sagittal, oblique) or a montage.",
        "planecast-window"};
    std::string in, out, preset, wl, function = "linear", view_text = "axial", slice_text = "mid";
    std::string presets_file, which;
    std::vector<int> file_window;
    int bits = 8, montage = 0, threads = 0;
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
    cli.add_option("--function", function, "VOI function: linear, linear-exact or sigmoid")
        ->capture_default_str();
    cli.add_option("--view", view_text, "axial, coronal, sagittal or oblique:NX,NY,NZ (LPS)")
        ->capture_default_str();
    cli.add_option("--slice", slice_text, "mid, a plane INDEX, or a position in mm (e.g. -35mm)")
        ->capture_default_str();
    cli.add_option("--bits", bits, "8 or 16")->capture_default_str();
    cli.add_option("--montage", montage, "N evenly spaced planes in a grid (ignores --slice)");
    cli.add_option("--presets", presets_file, "JSON file adding/overriding window presets");
    cli.add_option("--series", which, "series index or SeriesInstanceUID (DICOM folders)");
    cli.add_option("--threads", threads, "threads for DICOM decoding (0 = all cores)");
    cli.add_flag("--list", list, "print the window and transfer-function presets and exit");
    cli.add_flag("--json", json, "with --list: print JSON");

    return planecast::app::run(cli, argc, argv, [&] {
        pw::WindowPresets presets;
        if (!presets_file.empty()) presets.add_json(read_text(presets_file), presets_file);
        if (list) {
            print_list(presets, json);
            return 0;
        }

        // Validate every option before reading any input
        if (in.empty()) throw Error(Errc::Usage, "IN is required (see --help)");
        if (out.empty()) throw Error(Errc::Usage, "--out is required (see --help)");
        planecast::core::check_output_paths({in, presets_file}, {{out, "--out"}});
        if (bits != 8 && bits != 16)
            throw Error(Errc::Usage, "--bits " + std::to_string(bits) + ": must be 8 or 16");
        if (cli.count("--montage") > 0 && montage < 1)
            throw Error(Errc::Usage, "--montage " + std::to_string(montage) + ": must be >= 1");
        const auto func = pw::parse_voi_function(function);
        if (!func)
            throw Error(Errc::Usage,
                        "--function " + function + ": expected linear, linear-exact or sigmoid");
        const pw::View view = pw::parse_view(view_text);
        const pw::SliceSelect slice = pw::parse_slice(slice_text);
        const bool from_file = o_file->count() > 0;
        pw::VoiWindow window;
        std::string window_label, window_note;
        std::size_t file_index = 0;
        if (o_preset->count() > 0) {
            const auto& p = presets.get(preset);
            window = {p.level, p.width, *func};
            window_label = "preset " + p.name;
        } else if (o_window->count() > 0) {
            window = parse_wl(wl);
            window.function = *func;
            window_label = "--window " + wl;
        } else if (!from_file) {
            throw Error(Errc::Usage, "one of --preset, --window or --file-window is required");
        }
        if (!from_file) pw::check_window(window, window_label);

        // Read, pick the file's window if asked, cut the plane(s)
        const Input input = read_input(in, which, threads);
        if (from_file) {
            const std::size_t index =
                file_window.empty() ? 0 : static_cast<std::size_t>(std::max(0, file_window[0]));
            if (!input.dicom)
                throw Error(Errc::Usage, in + ": --file-window needs a DICOM series folder "
                                              "(a volume file carries no window)");
            const std::size_t n = std::min(input.centers.size(), input.widths.size());
            if (n == 0)
                throw Error(Errc::BadInput, in + ": the series has no WindowCenter/WindowWidth");
            if ((!file_window.empty() && file_window[0] < 0) || index >= n)
                throw Error(Errc::Usage,
                            in + ": --file-window " +
                                std::to_string(file_window.empty() ? 0 : file_window[0]) +
                                ": the file has " + std::to_string(n) + " window(s), 0.." +
                                std::to_string(n - 1));
            window = {input.centers[index], input.widths[index], *func};
            window_label = in + ": file window " + std::to_string(index);
            file_index = index;
        }
        const pw::Mpr mpr(input.volume, view, in);
        if (from_file) {
            // One acquired slice: its own file's window, as every viewer shows it; a montage or
            // another plane: the first slice's, and said so when the slices differ
            const int k = montage > 0
                              ? -1
                              : pw::acquired_slice(input.volume.geometry(), input.slice_positions,
                                                   mpr, mpr.resolve(slice));
            const pw::FileWindowChoice c = pw::choose_file_window(
                input.slice_centers, input.slice_widths, file_index, k, window);
            window = c.window;
            const std::size_t use = c.slice;
            const bool differ = c.slices_differ;
            window_label = in + ": file window " + std::to_string(file_index) + " of slice " +
                           std::to_string(use);
            pw::check_window(window, window_label);
            window_note = c.note;
            if (differ && k < 0)
                std::fprintf(stderr,
                             "planecast-window: note: slices store different windows; this %s "
                             "uses slice %zu's file window %zu (W=%g L=%g)\n",
                             montage > 0 ? "montage" : "plane", use, file_index, window.width,
                             window.center);
        }
        const std::uint32_t out_max = bits == 8 ? 255u : 65535u;
        pw::GreyImage grey;
        std::string where;
        if (montage > 0) {
            grey = pw::render_montage(mpr, montage, window, out_max);
            where = "montage " + std::to_string(montage);
        } else {
            const double index = mpr.resolve(slice);
            grey = pw::render_view(mpr, index, window, out_max);
            where = "plane " + std::to_string(index) + " (" + std::to_string(mpr.plane_mm(index)) +
                    " mm)";
        }

        // Write the image with its parameters (no PHI) in the file's metadata
        auto image = planecast::imageio::Image::make(
            grey.width, grey.height, 1,
            bits == 8 ? planecast::imageio::PixelType::U8 : planecast::imageio::PixelType::U16);
        for (std::size_t i = 0; i < grey.pixels.size(); ++i) {
            if (bits == 8)
                image.u8[i] = static_cast<std::uint8_t>(grey.pixels[i]);
            else
                image.u16[i] = grey.pixels[i];
        }
        char params[320];
        std::snprintf(params, sizeof params, "view=%s %s W=%g L=%g function=%s pixel=%gmm%s%s",
                      pw::to_string(view).c_str(), where.c_str(), window.width, window.center,
                      pw::to_string(window.function), mpr.pixel_mm(),
                      window_note.empty() ? "" : " ", window_note.c_str());
        image.metadata.emplace_back("planecast:window", params);
        planecast::imageio::write_image(out, image);
        return 0;
    });
}
