// SPDX-License-Identifier: Apache-2.0 — libs/volume/src/nifti_sform.hpp: a sheared (gantry-tilt)
// grid in NIfTI through the NIfTI library itself (ITK's bundled niftiio): sheared sform, closest
// orthogonal qform (private; nifti_sform_itk.cpp).
#pragma once

#include <filesystem>
#include <optional>

#include <planecast/core/volume.hpp>

namespace planecast::volume::detail {

/// Rewrites the NIfTI file `file` (written by ITK with the same voxels and extent) so that its
/// sform is the full, sheared affine of `g` (RAS, code scanner) and its qform the closest
/// orthogonal frame (NIfTI's polar decomposition). Throws Error{WriteFailed} naming `file`.
void write_sheared_sform(const std::filesystem::path& file, const core::Geometry& g);

/// The LPS geometry of a NIfTI file's sform when it is set and sheared (not orthogonal), which
/// ITK 5.2 would otherwise replace by the qform; nullopt for any other file.
std::optional<core::Geometry> sheared_sform_geometry(const std::filesystem::path& file);

}  // namespace planecast::volume::detail
