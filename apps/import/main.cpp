// SPDX-License-Identifier: Apache-2.0 — apps/import/main.cpp: planecast-import DIR [--series
// INDEX|UID]
// --out FILE.nrrd|.nii|.nii.gz|.mha [--sidecar FILE.json]; outputs written atomically.
#include <cstdio>
#include <fstream>
#include <string>

#include <planecast/app/app.hpp>
#include <planecast/core/atomic_file.hpp>
#include <planecast/dicom/report_json.hpp>
#include <planecast/dicom/series.hpp>
#include <planecast/volume/volume_io.hpp>

namespace {

using planecast::Errc;
using planecast::Error;
namespace dicom = planecast::dicom;

// --series as an index or a SeriesInstanceUID; without it the folder must hold one series.
const dicom::SeriesInfo& pick(const std::vector<dicom::SeriesInfo>& all,
                              const dicom::ScanReport& report, const std::string& dir,
                              const std::string& which) {
    if (all.empty()) {
        // A folder of only bad files fails with the first file's own error
        if (!report.skipped.empty())
            throw Error(report.skipped.front().code, report.skipped.front().reason);
        throw Error(Errc::InputMissing, dir + ": no DICOM image series found");
    }
    if (which.empty()) {
        if (all.size() == 1) return all.front();
        throw Error(Errc::Usage, dir + ": " + std::to_string(all.size()) +
                                     " series found; choose one with --series INDEX|UID "
                                     "(see planecast-scan)");
    }
    for (const auto& s : all)
        if (s.series_uid == which) return s;
    if (which.find_first_not_of("0123456789") == std::string::npos) {
        const auto i = std::stoul(which);
        if (i < all.size()) return all[i];
    }
    throw Error(Errc::Usage, dir + ": no series " + which + " (see planecast-scan)");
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
    return planecast::app::run(cli, argc, argv, [&] {
        dicom::ScanReport report;
        const auto all = dicom::scan(dir, report, {threads});
        const auto& series = pick(all, report, dir, which);
        dicom::ImportOptions options;
        options.threads = threads;
        const auto imported = dicom::import_series(series, options);

        // Sidecar first, then the volume; both atomic, so a failure leaves neither partial
        std::string side = sidecar;
        if (side.empty()) {
            side = out;
            for (const char* ext : {".nii.gz", ".nrrd", ".nii", ".mha"}) {
                const std::string e(ext);
                if (side.size() > e.size() &&
                    side.compare(side.size() - e.size(), e.size(), e) == 0) {
                    side.resize(side.size() - e.size());
                    break;
                }
            }
            side += ".json";
        }
        planecast::core::AtomicOutput side_out(side);
        {
            std::ofstream f(side_out.temp_path());
            f << dicom::sidecar_json(imported);
            f.close();
            if (!f) throw Error(Errc::WriteFailed, side + ": could not be written");
        }
        planecast::volume::write_volume(out, imported.volume);
        side_out.commit();
        for (const auto& w : imported.warnings)
            std::fprintf(stderr, "planecast-import: warning: %s: %s\n", dicom::to_string(w.kind),
                         w.message.c_str());
        return 0;
    });
}
