// SPDX-License-Identifier: Apache-2.0 — libs/dicom/test/perfusion_fixture.hpp: a small CT
// perfusion-like series written with DCMTK (issue 31): time points at repeated positions, files
// named in shuffled order, the time in AcquisitionTime and TemporalPositionIdentifier.
#pragma once

#include <algorithm>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "synthetic_fixture.hpp"

namespace planecast::dicom::test {

constexpr int kTimes = 20, kSlices = 12;

// The stored value of slice k at time point t: every voxel of the slice says where it came from
inline std::uint16_t value_of(int t, int k) {
    return static_cast<std::uint16_t>(1100 + 40 * t + k);
}

struct Perfusion {
    std::vector<double> times_s;        ///< acquisition time of each time point from the first
    double z_shift_mm = 0.0;            ///< added to every slice of time point `shifted`
    int shifted = -1, short_time = -1;  ///< a time point moved / missing slice 5
    std::string phase_tag;              ///< "percent": NominalPercentageOfCardiacPhase instead
};

// A CT perfusion-like series: kTimes × kSlices files named in shuffled order, the time in
// AcquisitionTime and TemporalPositionIdentifier (as scanners write it)
inline void write_perfusion(const std::filesystem::path& dir, const Perfusion& p = {}) {
    std::vector<int> names(kTimes * kSlices);
    for (int i = 0; i < kTimes * kSlices; ++i) names[static_cast<std::size_t>(i)] = i;
    std::mt19937 rng(31);
    std::shuffle(names.begin(), names.end(), rng);
    for (int t = 0; t < kTimes; ++t)
        for (int k = 0; k < kSlices; ++k) {
            if (t == p.short_time && k == 5) continue;
            Slice s;
            s.z = 2.0 * k + (t == p.shifted ? p.z_shift_mm : 0.0);
            s.pixels.assign(static_cast<std::size_t>(s.rows * s.columns), value_of(t, k));
            const double sec = p.times_s.empty() ? 1.5 * t : p.times_s[static_cast<std::size_t>(t)];
            const bool percent = p.phase_tag == "percent";
            s.edit = [t, sec, percent](DcmDataset& ds) {
                char tm[32];
                std::snprintf(tm, sizeof tm, "1015%05.2f", 10.0 + sec);
                ds.putAndInsertString(DCM_AcquisitionTime, tm);
                if (percent)
                    ds.putAndInsertString(DCM_NominalPercentageOfCardiacPhase,
                                          std::to_string(10 * t).c_str());
                else
                    ds.putAndInsertString(DCM_TemporalPositionIdentifier,
                                          std::to_string(t + 1).c_str());
            };
            char name[32];
            std::snprintf(name, sizeof name, "f%03d.dcm",
                          names[static_cast<std::size_t>(t * kSlices + k)]);
            write_slice(dir / name, s);
        }
}

}  // namespace planecast::dicom::test
