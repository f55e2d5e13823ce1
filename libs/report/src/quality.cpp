// SPDX-License-Identifier: Apache-2.0 — libs/report/src/quality.cpp: the quality-control metrics
// of one series without the rest of the report (scan → choose → import → QC → grid → QC).
#include "qc_section.hpp"

#include <planecast/core/error.hpp>
#include <planecast/report/html.hpp>
#include <planecast/report/quality.hpp>
#include <planecast/volume/source.hpp>

namespace planecast::report {

std::string quality_json(const std::filesystem::path& dir, std::optional<int> series,
                         const std::filesystem::path& thumbnail_dir, int threads) {
    detail::ReportData d;
    const std::vector<dicom::SeriesInfo> all = dicom::scan(dir, d.scan);
    std::optional<std::size_t> chosen;
    if (series) {
        for (std::size_t i = 0; i < all.size(); ++i)
            if (all[i].index == *series) chosen = i;
    } else {
        chosen = volume::choose_series(all);
    }
    if (!chosen)
        throw Error(Errc::Usage, dir.string() + ": no such image series" +
                                     (series ? " (index " + std::to_string(*series) + ")" : ""));
    const dicom::SeriesInfo& info = all[*chosen];
    if (info.meta.modality != "CT")
        throw Error(Errc::Unsupported, dir.string() + ": series " + std::to_string(info.index) +
                                           " is " + info.meta.modality +
                                           ", not CT: the quality metrics are for CT (HU)");
    d.source = dicom::read_source_study(info.slices.front().file);
    d.key = pseudonym_key(d.source.study_uid);
    d.region =
        decide_region({info.meta.body_part.empty() ? d.source.body_part : info.meta.body_part,
                       info.meta.description, d.source.study_description, d.source.protocol_name});
    dicom::ImportOptions io;
    io.threads = threads;
    dicom::ImportedSeries imported = dicom::import_series(info, io);
    ReportOptions o;
    o.dicom_dir = dir;
    o.threads = threads;
    detail::qc_acquired(o, info, imported.volume, d);
    volume::SourceOptions so;
    so.threads = threads;
    so.grid = volume::SourceGrid::Lps;
    so.pad = -1024.0;
    bool resampled = false;
    const core::Volume vol =
        volume::grid_stack(std::move(imported.volume), imported.slice_positions, so, resampled)
            .volume;
    detail::qc_gridded(o, vol, thumbnail_dir, d);
    nlohmann::ordered_json j = {
        {"key", d.key}, {"region", to_string(d.region.region)}, {"series", info.index}};
    j.update(detail::qc_json(d));
    return j.dump(2);
}

}  // namespace planecast::report
