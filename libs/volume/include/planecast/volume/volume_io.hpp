// SPDX-License-Identifier: Apache-2.0 — planecast/volume/volume_io.hpp: read and write gridded
// volumes as NRRD, NIfTI (.nii, .nii.gz) and MetaImage (.mha) through ITK's image IO.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <planecast/core/volume.hpp>

namespace planecast::volume {

/// Reads a scalar 3-D volume (int16 kept as int16, everything else as float32) with its LPS
/// geometry. Throws Error{InputMissing} if absent/unreadable, Error{BadInput} if not a 3-D
/// scalar volume, naming the file.
core::Volume read_volume(const std::filesystem::path& path);
/// Writes by extension (.nrrd, .nii, .nii.gz, .mha) atomically (temporary `.NAME.tmp-PID-N.EXT`
/// renamed on success). NIfTI follows NIfTI's RAS sform convention (ITK converts); a
/// non-orthogonal (sheared) direction is written as-is in NRRD/MHA, and in NIfTI as the sheared
/// sform with the closest orthogonal frame as qform (read_volume reads that sform back).
/// Other extensions: Unsupported.
void write_volume(const std::filesystem::path& path, const core::Volume& volume);

/// The key/value field (NRRD `key:=value`, MetaImage header line) that carries an uneven stack's
/// slice offsets: mm along direction column 2 from the origin, one per slice, space-separated.
inline constexpr const char* kSliceOffsetsKey = "planecast_slice_offsets_mm";

/// A volume and, for an uneven stack, every slice's offset (mm along direction column 2 from
/// the origin; empty = k · spacing[2]), as resample() takes them (volume::Stack).
struct VolumeFile {
    core::Volume volume;
    std::vector<double> slice_offsets_mm;
};

/// read_volume() plus the slice offsets stored under kSliceOffsetsKey (NRRD, MHA). Throws
/// Error{BadInput} naming the file when the field is malformed or its count is not the extent.
VolumeFile read_volume_file(const std::filesystem::path& path);

/// True when `offsets` (one per slice) are not k · spacing within 1e-3 mm (resample()'s own
/// test of a regular stack), i.e. a file must carry them.
bool offsets_needed(const core::Geometry& g, const std::vector<double>& offsets) noexcept;

/// write_volume() keeping the slice offsets: NRRD and MHA store them under kSliceOffsetsKey when
/// offsets_needed(); NIfTI cannot store them and throws Error{Unsupported} (one line saying to
/// write .nrrd/.mha or resample first) when some slice is more than a tenth of the slice spacing
/// off the even grid, and otherwise writes the even grid.
void write_volume(const std::filesystem::path& path, const core::Volume& volume,
                  const std::vector<double>& slice_offsets_mm);

/// A 4-D series (issue 31): `volumes` holds `count` volumes of grid `g` one after another (time
/// slowest; planecast::dicom::ImportedSeries with every time point), written by extension with
/// a 4th (time) axis of `interval_s` seconds (NIfTI pixdim[4]; NRRD/MHA 4th spacing; ≤ 0 or
/// not finite = 1). The buffer is viewed, not copied. Throws Error{BadInput} when the counts
/// disagree, Error{Unsupported} for another extension, Error{WriteFailed}.
void write_volume_4d(const std::filesystem::path& path, const core::Volume& volumes,
                     const core::Geometry& g, std::int64_t count, double interval_s);

}  // namespace planecast::volume
