// SPDX-License-Identifier: Apache-2.0 — planecast/volume/volume_io.hpp: read and write gridded
// volumes as NRRD, NIfTI (.nii, .nii.gz) and MetaImage (.mha) through ITK's image IO.
#pragma once

#include <filesystem>

#include <planecast/core/volume.hpp>

namespace planecast::volume {

/// Reads a scalar 3-D volume (int16 kept as int16, everything else as float32) with its LPS
/// geometry. Throws Error{InputMissing} if absent/unreadable, Error{BadInput} if not a 3-D
/// scalar volume, naming the file.
core::Volume read_volume(const std::filesystem::path& path);
/// Writes by extension (.nrrd, .nii, .nii.gz, .mha) atomically (temporary `.NAME.tmp-PID-N.EXT`
/// renamed on success). NIfTI follows NIfTI's RAS sform convention (ITK converts); a
/// non-orthogonal (sheared) direction is written as-is in NRRD/MHA and refused for NIfTI
/// (Error{Unsupported}: ITK would read it back as a rotation). Other extensions: Unsupported.
void write_volume(const std::filesystem::path& path, const core::Volume& volume);

}  // namespace planecast::volume
