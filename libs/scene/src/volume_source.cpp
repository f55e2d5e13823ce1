// SPDX-License-Identifier: Apache-2.0 — libs/scene/src/volume_source.cpp: the volume a scene
// names, read from a gridded volume file or imported from a DICOM folder and resampled on the
// fly onto an orthogonal LPS grid (the same chain as planecast-import + planecast-resample).
#include <filesystem>
#include <optional>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include <planecast/core/error.hpp>
#include <planecast/dicom/series.hpp>
#include <planecast/scene/scene.hpp>
#include <planecast/volume/resample.hpp>
#include <planecast/volume/volume_io.hpp>

namespace planecast::scene {

namespace fs = std::filesystem;

namespace {

/// The series a folder's scene renders: the CT image stack with the most slices (else any
/// importable stack with the most slices).
std::optional<std::size_t> pick_stack(const std::vector<dicom::SeriesInfo>& series) {
    std::optional<std::size_t> best;
    auto score = [&](std::size_t i) {
        return std::pair{series[i].meta.modality == "CT" ? 1 : 0,
                         static_cast<long long>(series[i].slices.size())};
    };
    for (std::size_t i = 0; i < series.size(); ++i)
        if (series[i].importable() && !series[i].slices.empty() &&
            (!best || score(i) > score(*best)))
            best = i;
    return best;
}

}  // namespace

core::Volume load_scene_volume(const fs::path& path, int threads, std::vector<std::string>& notes) {
    std::error_code ec;
    if (!fs::is_directory(path, ec)) return volume::read_volume(path);

    dicom::ScanReport report;
    dicom::ScanOptions so;
    so.threads = threads;
    const std::vector<dicom::SeriesInfo> series = dicom::scan(path, report, so);
    const std::optional<std::size_t> chosen = pick_stack(series);
    if (!chosen)
        throw Error(Errc::BadDicom, path.string() + ": no importable image series in the folder (" +
                                        std::to_string(report.files_seen) + " files seen)");
    const dicom::SeriesInfo& info = series[*chosen];
    dicom::ImportOptions io;
    io.threads = threads;
    dicom::ImportedSeries imported = dicom::import_series(info, io);

    // Resample onto an orthogonal, patient-aligned grid (de-shear gantry tilt, regularise gaps)
    volume::ResampleResult rs = volume::resample_acquired_to_lps(std::move(imported.volume),
                                                                 imported.slice_positions, threads);

    std::string note = path.string() + ": DICOM series " + std::to_string(info.index) + " (" +
                       std::to_string(info.slices.size()) + " slices";
    if (series.size() > 1) note += ", the largest of " + std::to_string(series.size()) + " series";
    note += ") imported and resampled to LPS";
    notes.push_back(note);
    for (const auto& w : rs.warnings) notes.push_back(path.string() + ": " + w);
    return std::move(rs.volume);
}

}  // namespace planecast::scene
