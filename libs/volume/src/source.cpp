// SPDX-License-Identifier: Apache-2.0 — libs/volume/src/source.cpp: the one volume source: a
// volume file as it is, or a DICOM folder scanned, its series chosen by one rule, imported and
// gridded (planecast/volume/source.hpp, docs/volume.md "One volume source").
#include <chrono>
#include <string>
#include <system_error>
#include <utility>

#include <planecast/core/error.hpp>
#include <planecast/volume/source.hpp>
#include <planecast/volume/volume_io.hpp>

namespace planecast::volume {

namespace fs = std::filesystem;

namespace {

double seconds_since(std::chrono::steady_clock::time_point& t) {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - t).count();
    t = now;
    return s;
}

// The series of a folder: the one named, else choose_series(); nothing to choose fails with the
// most specific reason the scan knows (see load_volume_source's contract)
const dicom::SeriesInfo& pick(const std::vector<dicom::SeriesInfo>& all,
                              const dicom::ScanReport& report, const fs::path& path,
                              const std::string& which) {
    if (!which.empty()) return dicom::select_series(all, report, path.string(), which);
    if (const auto chosen = choose_series(all)) return all[*chosen];
    const dicom::SeriesInfo* stack = nullptr;
    for (const auto& s : all)
        if (s.kind == dicom::SeriesKind::ImageStack && !stack) stack = &s;
    if (!stack && !report.skipped.empty())
        throw Error(report.skipped.front().code, report.skipped.front().reason);
    if (stack) return *stack;              // import_series() refuses it, naming why
    if (!all.empty()) return all.front();  // colour images or documents: refused likewise
    throw Error(Errc::BadDicom, path.string() + ": no importable image series in the folder (" +
                                    std::to_string(report.files_seen) + " files seen)");
}

}  // namespace

std::optional<std::size_t> choose_series(const std::vector<dicom::SeriesInfo>& series) {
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

// Clears every slice's row flip (SliceRef::flip_rows); whether any was set.
bool unflip_rows(dicom::SeriesInfo& info) {
    bool any = false;
    const auto clear = [&any](std::vector<dicom::SliceRef>& slices) {
        for (auto& sl : slices) any = std::exchange(sl.flip_rows, false) || any;
    };
    clear(info.slices);
    for (auto& t : info.time_points) clear(t.slices);
    return any;
}

bool positions_irregular(const core::Geometry& g, const std::vector<core::Vec3>& positions) {
    if (positions.size() != static_cast<std::size_t>(g.extent[2])) return false;
    for (std::size_t k = 0; k < positions.size(); ++k)
        if (core::norm(positions[k] - g.origin -
                       g.direction.column(2) * (static_cast<double>(k) * g.spacing[2])) >
            0.01 * g.spacing[2])
            return true;
    return false;
}

ResampleResult grid_stack(core::Volume volume, const std::vector<core::Vec3>& positions,
                          const SourceOptions& options, bool& resampled) {
    switch (options.grid) {
        case SourceGrid::Lps:
            resampled = true;
            break;
        case SourceGrid::AcquiredUnlessIrregularOrSheared:
            resampled = positions_irregular(volume.geometry(), positions) ||
                        !volume.geometry().is_orthonormal(1e-4);
            break;
        case SourceGrid::Acquired:
            resampled = false;
            break;
    }
    if (!resampled) {
        ResampleResult kept;
        kept.volume = std::move(volume);
        return kept;
    }
    const auto nz = static_cast<std::size_t>(volume.geometry().extent[2]);
    Stack stack;
    if (positions.size() == nz && nz > 1)
        stack = stack_from_positions(std::move(volume), positions);
    else
        stack.volume = std::move(volume);
    ResampleOptions ro;
    ro.orientation = Orientation::Lps;
    ro.threads = options.threads;
    ro.pad_hu = options.pad;
    return resample(std::move(stack), ro);
}

VolumeSource load_volume_source(const fs::path& path, const SourceOptions& options) {
    VolumeSource out;
    VolumeProvenance& p = out.provenance;
    p.path = path;
    std::error_code ec;
    auto clock = std::chrono::steady_clock::now();
    if (!fs::is_directory(path, ec)) {
        VolumeFile file = read_volume_file(path);
        out.volume = std::move(file.volume);
        p.file_slice_offsets_mm = std::move(file.slice_offsets_mm);
        p.import_seconds = seconds_since(clock);
        return out;
    }

    p.dicom = true;
    dicom::ScanReport report;
    dicom::ScanOptions so;
    so.threads = options.threads;
    const std::vector<dicom::SeriesInfo> all = dicom::scan(path, report, so);
    dicom::SeriesInfo info = pick(all, report, path, options.series);
    p.scan_seconds = seconds_since(clock);
    // The acquired view shows each image as its file stores it: vendor rules that reorder
    // pixels (GE epi_pepolar reversed volumes' row flip) are for the assembled volume only.
    if (options.grid == SourceGrid::Acquired && unflip_rows(info))
        p.notes.push_back(path.string() +
                          ": rows shown as stored (the reversed-polarity row "
                          "flip of the imported volume is not applied)");

    dicom::ImportOptions io;
    io.threads = options.threads;
    io.time_point =
        options.time_point.empty() ? 0 : dicom::parse_time_point(options.time_point, info);
    if (io.time_point == dicom::kAllTimePoints)
        throw Error(Errc::Usage, path.string() +
                                     ": --time-point all is one volume per time point; "
                                     "name one (N or a phase such as 75%)");
    dicom::ImportedSeries imported = dicom::import_series(info, io);
    if (!info.time_points.empty()) {
        p.time_point = io.time_point;
        p.time_points = info.time_points.size();
        p.time_key = info.time_key;
        p.time = imported.time_points.front();
        p.notes.push_back(path.string() + ": 4-D series of " + std::to_string(p.time_points) +
                          " time points: time point " + std::to_string(p.time_point) + " (" +
                          p.time->label + ") used" +
                          (options.time_point.empty() ? "; --time-point names another" : ""));
    }
    p.series_index = info.index;
    p.series_count = all.size();
    p.series_uid = imported.series_uid;
    p.modality = imported.meta.modality;
    p.meta = imported.meta;
    p.acquired = imported.volume.geometry();
    p.slice_positions = std::move(imported.slice_positions);
    p.slice_window_centers = std::move(imported.slice_window_centers);
    p.slice_window_widths = std::move(imported.slice_window_widths);
    p.import_warnings = std::move(imported.warnings);
    p.import_seconds = seconds_since(clock);

    bool resampled = false;
    ResampleResult rs =
        grid_stack(std::move(imported.volume), p.slice_positions, options, resampled);
    p.resample_seconds = seconds_since(clock);
    out.volume = std::move(rs.volume);
    if (resampled) {
        p.resample = std::move(rs.transform);
        p.resample_warnings = std::move(rs.warnings);
    }
    if (options.grid == SourceGrid::Lps) {
        std::string note = path.string() + ": DICOM series " + std::to_string(info.index) + " (" +
                           std::to_string(info.slices.size()) + " slices";
        if (all.size() > 1 && options.series.empty())
            note += ", the largest of " + std::to_string(all.size()) + " series";
        note += ") imported and resampled to LPS";
        p.notes.push_back(std::move(note));
        for (const auto& w : p.resample_warnings) p.notes.push_back(path.string() + ": " + w);
    } else {
        std::size_t stacks = 0;
        for (const auto& s : all) stacks += s.kind == dicom::SeriesKind::ImageStack ? 1 : 0;
        if (stacks > 1 && options.series.empty())
            p.notes.push_back(path.string() + ": DICOM series " + std::to_string(info.index) +
                              " (" + std::to_string(info.slices.size()) + " slices) chosen of " +
                              std::to_string(stacks) +
                              " image series (the CT stack with the most slices, else the "
                              "largest); --series names another");
    }
    if (options.grid != SourceGrid::Lps && resampled) {
        const bool irregular = positions_irregular(p.acquired, p.slice_positions);
        p.notes.push_back(
            path.string() + ": " +
            (irregular ? "irregular slice positions" : "sheared (gantry-tilted) stack") +
            ": resampled to LPS at the true positions (planes index the resampled "
            "grid; --view acquired shows the stored slices)");
    }
    return out;
}

}  // namespace planecast::volume
