// SPDX-License-Identifier: Apache-2.0 — planecast/dicom/write.hpp: write a phantom scene as a
// complete, valid DICOM CT study (DCMTK behind this header; docs/phantom.md).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <planecast/phantom/scene.hpp>

namespace planecast::dicom {

/// One file written, relative to the study folder.
struct WrittenFile {
    std::string name;
    std::uintmax_t bytes = 0;
    int series_number = 0;
};

/// One series (or non-image object) written.
struct WrittenSeries {
    int number = 0;
    std::string modality;     ///< "CT" or "SR"
    std::string kind;         ///< "axial", "enhanced", "second", "localizer", "report"
    std::string description;  ///< SeriesDescription (never PHI)
    int files = 0;
    int frames = 0;  ///< images (slices or frames) in the series
};

struct WriteSummary {
    std::vector<WrittenFile> files;  ///< sorted by name
    std::vector<WrittenSeries> series;
    std::uintmax_t bytes = 0;
};

/// Writes the study the scene declares into the existing folder `dir`: one CT Image Storage
/// file per slice (or one Enhanced CT file), plus the scene's extras. Slices are written in
/// parallel on `threads` threads (0 = default). Deterministic: the same scene and seed give
/// byte-identical files. Throws Error{WriteFailed} naming the file on any failure.
WriteSummary write_study(const phantom::Scene& scene, const std::filesystem::path& dir,
                         int threads = 0);

/// A UID derived from the scene content, seed and `purpose`: "2.25." followed by the decimal
/// value of a 128-bit hash (PS3.5 B.2), so no clock or host enters a UID.
std::string derive_uid(const phantom::Scene& scene, std::string_view purpose);

/// A Decimal String value (PS3.5 6.2, at most 16 characters) as close to `v` as fits.
std::string format_ds(double v);

/// The stored pixel value of `hu`: round((hu − intercept) / slope), clamped to the range of
/// BitsStored and the pixel representation. This is the quantisation tests check against.
std::int32_t stored_value(const phantom::Storage& s, double hu) noexcept;

}  // namespace planecast::dicom
