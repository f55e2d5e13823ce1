// SPDX-License-Identifier: Apache-2.0 — planecast/volume/source.hpp: the one volume source (issue
// 13 point 1): a gridded volume file or a DICOM folder turned into a core::Volume with its
// provenance, the series chosen by one rule and an acquired stack gridded one way. Used by
// planecast-render, -bench, -report, -window and the Python module. Details: docs/volume.md.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <planecast/core/geometry.hpp>
#include <planecast/core/volume.hpp>
#include <planecast/dicom/series.hpp>
#include <planecast/volume/resample.hpp>

namespace planecast::volume {

/// What becomes of a DICOM folder's acquired stack.
enum class SourceGrid {
    /// Always resampled onto an orthogonal LPS grid at its own spacing, linear, at the slices'
    /// true positions (planecast-import + planecast-resample --orient lps): gantry tilt
    /// de-sheared, uneven or missing slices regularised. planecast-render, -bench, -report.
    Lps,
    /// Kept as acquired when every LPS plane can be cut from it directly (an orthonormal
    /// stack, slices on an even grid); a sheared (gantry-tilted) stack or one whose slice
    /// positions are irregular (a slice more than 1 % of the spacing off the even grid) is
    /// gridded as Lps. planecast-window's axial/coronal/sagittal/oblique views.
    AcquiredUnlessIrregularOrSheared,
    /// Always kept as acquired, never resampled (tilted, gapped or reversed alike): the stored
    /// slices in the importer's k order. planecast-window --view acquired.
    Acquired,
};

struct SourceOptions {
    int threads = 0;     ///< 0 = all cores
    std::string series;  ///< "" = choose_series(); else a scan index or SeriesInstanceUID
    SourceGrid grid = SourceGrid::Lps;
    double pad = -1024.0;  ///< value outside the acquired field when resampled (HU)
    /// A 4-D DICOM series' time point (issue 31): "" = the first, "N" (0-based) or a cardiac
    /// phase "75%" (the nearest); dicom::parse_time_point's rules ("all" is refused: one
    /// volume). Ignored for a volume file.
    std::string time_point = {};
};

/// Where a volume came from and what was done to it (no patient data).
struct VolumeProvenance {
    std::filesystem::path path;  ///< as given
    bool dicom = false;          ///< a DICOM folder (else a volume file)
    /// A volume file's stored per-slice offsets (planecast_slice_offsets_mm), read but not
    /// applied: a file is taken as the gridded volume it declares.
    std::vector<double> file_slice_offsets_mm;
    // DICOM folder only
    int series_index = 0;          ///< scan index of the series used
    std::size_t series_count = 0;  ///< series the scan found
    std::string series_uid, modality;
    dicom::SeriesMetadata meta;
    core::Geometry acquired;                  ///< the imported stack before gridding
    std::vector<core::Vec3> slice_positions;  ///< every acquired slice's voxel (0,0), k order
    std::vector<std::vector<double>> slice_window_centers, slice_window_widths;
    std::vector<dicom::Warning> import_warnings;
    std::optional<ResampleTransform> resample;  ///< set when the stack was resampled
    /// A 4-D series (issue 31): the time point used (0-based), how many there are (0 = a 3-D
    /// series), its record (label, time s, phase % R-R) and the key that tells them apart.
    int time_point = 0;
    std::size_t time_points = 0;
    std::optional<dicom::TimePoint> time;
    std::string time_key;
    std::vector<std::string> resample_warnings;
    /// What was done, one line each, naming the path (the apps print them as notes).
    std::vector<std::string> notes;
    double scan_seconds = 0.0, import_seconds = 0.0, resample_seconds = 0.0;
};

struct VolumeSource {
    core::Volume volume;
    VolumeProvenance provenance;
};

/// THE series rule, when none is named: the CT image stack with the most slices; without CT,
/// the importable image stack (any modality) with the most slices; ties go to the first in
/// scan order. Colour images, documents and stacks that are not importable() are never chosen.
/// nullopt when there is none.
std::optional<std::size_t> choose_series(const std::vector<dicom::SeriesInfo>& series);

/// True when the positions (one per slice, k order) leave the volume's even slice grid by more
/// than 1 % of its slice spacing anywhere (a missing slice, varying spacing).
bool positions_irregular(const core::Geometry& g, const std::vector<core::Vec3>& positions);

/// The gridding step alone: an imported stack (`positions` one per slice in k order; any other
/// count = taken as regular) as options.grid says. `resampled` is false when the stack was kept
/// as acquired (Acquired, or AcquiredUnlessIrregularOrSheared on a regular orthonormal stack); then
/// result.transform is empty.
ResampleResult grid_stack(core::Volume volume, const std::vector<core::Vec3>& positions,
                          const SourceOptions& options, bool& resampled);

/// A volume file (read_volume: NRRD, NIfTI, MHA) as it is, or a DICOM folder scanned, the series
/// chosen (options.series, else choose_series()), imported and gridded (grid_stack). Errors:
/// the file reader's for a path that is not a folder (InputMissing when absent), the scan's and the
/// importer's own; a folder with nothing to choose: the first skipped file's error when no image
/// stack exists, the importer's Unsupported for a stack it cannot import, else BadDicom ("no
/// importable image series in the folder (N files seen)").
VolumeSource load_volume_source(const std::filesystem::path& path,
                                const SourceOptions& options = {});

}  // namespace planecast::volume
