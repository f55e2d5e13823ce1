// SPDX-License-Identifier: Apache-2.0 — planecast/window/request.hpp: planecast-window's request
// (docs/window.md): every option checked before any input is read, then one windowed plane or
// montage of a volume with the image's parameters. No I/O: the app reads and writes.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <planecast/core/geometry.hpp>
#include <planecast/core/volume.hpp>
#include <planecast/window/mpr.hpp>
#include <planecast/window/presets.hpp>
#include <planecast/window/voi.hpp>

namespace planecast::window {

/// The flags as typed.
struct WindowRequest {
    std::optional<std::string> preset;  ///< --preset NAME
    std::optional<std::string> wl;      ///< --window W,L
    /// The window as numbers {W, L} (the Python module's window=(W, L)); labelled "--window W,L"
    std::optional<std::array<double, 2>> wl_values;
    std::optional<int> file_window;  ///< --file-window [INDEX] (given without INDEX: 0)
    std::string function = "linear", view = "axial", slice = "mid";
    int bits = 8;                ///< 8 or 16
    std::optional<int> montage;  ///< --montage N (N >= 1)
};

/// A request whose every option was checked.
struct CheckedRequest {
    WindowRequest flags;
    VoiFunction function = VoiFunction::Linear;
    View view;
    SliceSelect slice;
    VoiWindow window;   ///< from --preset or --window (not yet known for --file-window)
    std::string label;  ///< names the window in messages
};

/// Throws Error{Usage} naming the flag (bits, montage, function, view, slice, more than one
/// window option, an unknown preset, a malformed W,L, no window option, a window check_window()
/// refuses).
CheckedRequest check_request(const WindowRequest& request, const WindowPresets& presets);

/// "W,L" → {centre L, width W}; throws Error{Usage} ("--window TEXT: expected W,L (e.g. 80,40)").
VoiWindow parse_width_level(const std::string& text);

/// The input's own windows (a DICOM series; empty for a volume file): the series' first pair
/// list and every slice's, with the acquired slice positions they belong to.
struct StoredWindows {
    bool dicom = false;
    std::vector<double> centers, widths;
    std::vector<std::vector<double>> slice_centers, slice_widths;
    std::vector<core::Vec3> slice_positions;
};

struct WindowedImage {
    GreyImage grey;
    std::string params;  ///< the image's "planecast:window" text (no patient data)
    std::string note;    ///< a note for stderr (slices store different windows), or empty
};

/// The plane (or montage) of `volume` the request asks for; `what` names the input in
/// messages. --file-window: Error{Usage} on a volume file or an index beyond the file's windows,
/// Error{BadInput} when the series stores none.
WindowedImage window_image(const core::Volume& volume, const StoredWindows& stored,
                           const CheckedRequest& request, const std::string& what);

/// planecast-window --list: the window presets (name, group, W, L, source) and the
/// transfer-function preset names, as a table or (json) a JSON document.
std::string presets_listing(const WindowPresets& presets, bool json);

}  // namespace planecast::window
