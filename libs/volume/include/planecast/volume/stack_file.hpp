// SPDX-License-Identifier: Apache-2.0 — planecast/volume/stack_file.hpp: planecast-resample's
// input, an oriented stack read from a volume file with its slice offsets (docs/volume.md).
#pragma once

#include <filesystem>

#include <planecast/volume/resample.hpp>

namespace planecast::volume {

/// The volume file `path` as a Stack: the slice offsets the file stores (planecast-import of an
/// uneven stack) unless `offsets_file` (non-empty) gives them as JSON: [o0, o1, ...] or
/// {"slice_offsets_mm": [...]} (mm along the volume's k axis), or {"slice_positions_lps_mm":
/// [[x,y,z], ...]} (each slice's first voxel, an import sidecar). Error{InputMissing} when
/// `offsets_file` cannot be opened, Error{BadInput} naming it when its JSON is none of these.
Stack read_stack(const std::filesystem::path& path, const std::filesystem::path& offsets_file);

}  // namespace planecast::volume
