// SPDX-License-Identifier: Apache-2.0 — planecast/testing/dicom_series.hpp (planecast_testing):
// the largest series of a folder imported, with the slices the scan saw (header-only: the tests
// that use it link planecast::dicom themselves).
#pragma once

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include <planecast/dicom/series.hpp>
#include <planecast/testing/slice_truth.hpp>

namespace planecast::testing {

struct Imported {
    dicom::SeriesInfo info;
    dicom::ImportedSeries series;
};

/// The series with the most slices in `dir`, imported. Throws when there is none.
inline Imported import_largest(const std::filesystem::path& dir) {
    dicom::ScanReport report;
    auto all = dicom::scan(dir, report);
    if (all.empty()) throw std::runtime_error(dir.string() + ": no series");
    const auto it = std::max_element(all.begin(), all.end(), [](const auto& a, const auto& b) {
        return a.slices.size() < b.slices.size();
    });
    return {*it, dicom::import_series(*it)};
}

/// The imported stack as its files describe it: each slice at its own ImagePositionPatient.
inline AcquiredSlices describe(const Imported& im) {
    std::vector<core::Vec3> positions;
    for (const auto& s : im.info.slices) positions.push_back(s.position);
    return slices_of(im.series.volume, std::move(positions));
}

}  // namespace planecast::testing
