// SPDX-License-Identifier: Apache-2.0 — planecast/window/file_window.hpp: which of a DICOM
// series' stored windows a `--file-window INDEX` image uses (docs/window.md): one acquired slice
// takes its own file's window, as every viewer shows it; a montage or any other plane takes the
// first slice's, and says so when the slices differ. planecast-window and the Python module share
// it.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <planecast/core/geometry.hpp>
#include <planecast/core/volume.hpp>
#include <planecast/window/mpr.hpp>
#include <planecast/window/voi.hpp>

namespace planecast::window {

/// The acquired slice (index into `positions`) that plane `index` of `mpr` shows, or -1 when the
/// view is not parallel to the slices (within 0.5°) or no slice lies within a quarter of the slice
/// spacing of the plane.
int acquired_slice(const core::Geometry& volume, const std::vector<core::Vec3>& positions,
                   const Mpr& mpr, double index);

struct FileWindowChoice {
    VoiWindow window;            ///< the chosen slice's window INDEX (or `fallback`)
    std::size_t slice = 0;       ///< the slice whose file window is used
    bool slices_differ = false;  ///< some slice stores another window INDEX than slice 0
    std::string note;            ///< image metadata: "file-window=INDEX@sliceK"
};

/// Window `index` of slice `slice` (-1: none, i.e. a montage or a plane between slices, which
/// take slice 0's); per-slice `centers`/`widths` as ImportedSeries carries them. `fallback` (the
/// series' first window) is used where a slice stores no window `index`.
FileWindowChoice choose_file_window(const std::vector<std::vector<double>>& centers,
                                    const std::vector<std::vector<double>>& widths,
                                    std::size_t index, int slice, const VoiWindow& fallback);

}  // namespace planecast::window
