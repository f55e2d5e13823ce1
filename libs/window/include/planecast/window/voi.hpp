// SPDX-License-Identifier: Apache-2.0 — planecast/window/voi.hpp: the DICOM VOI LUT functions
// LINEAR, LINEAR_EXACT and SIGMOID (PS3.3 C.11.2.1.2, presets.md §2) and their integer output.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <planecast/core/volume.hpp>

namespace planecast::window {

/// VOI LUT Function (0028,1056). LINEAR is the default when the attribute is absent.
enum class VoiFunction { Linear, LinearExact, Sigmoid };

/// "linear", "linear-exact", "sigmoid" (also the DICOM spellings LINEAR, LINEAR_EXACT, SIGMOID).
std::optional<VoiFunction> parse_voi_function(std::string_view text) noexcept;
/// "linear", "linear-exact" or "sigmoid".
const char* to_string(VoiFunction f) noexcept;

/// A window: centre c and width w in modality units (HU), and the function applying it.
struct VoiWindow {
    double center = 40.0;
    double width = 80.0;
    VoiFunction function = VoiFunction::Linear;
};

/// Throws Error{Usage} naming `what` when the width is invalid for the function (LINEAR needs
/// w >= 1, LINEAR_EXACT and SIGMOID w > 0) or a value is not finite.
void check_window(const VoiWindow& w, const std::string& what);

/// The continuous output y in [y_min, y_max] for modality value x (PS3.3 C.11.2.1.2):
///  LINEAR:       x <= c-0.5-(w-1)/2 → y_min; x > c-0.5+(w-1)/2 → y_max;
///                else ((x-(c-0.5))/(w-1) + 0.5)·(y_max-y_min) + y_min
///  LINEAR_EXACT: x <= c-w/2 → y_min; x > c+w/2 → y_max; else ((x-c)/w + 0.5)·(y_max-y_min)+y_min
///  SIGMOID:      (y_max-y_min) / (1 + exp(-4(x-c)/w)) + y_min
/// NaN maps to y_min. The window must have passed check_window().
double voi(const VoiWindow& w, double x, double y_min, double y_max) noexcept;

/// Integer output in [0, out_max] (255 for 8-bit, 65535 for 16-bit): voi() with y_min = 0,
/// y_max = out_max, truncated toward zero, as DCMTK's dcm2pnm does (its LINEAR arithmetic is
/// reproduced term for term so that 8-bit output is bit-identical).
std::uint32_t voi_quantized(const VoiWindow& w, double x, std::uint32_t out_max) noexcept;

/// A table of voi_quantized() for every int16 value: entry x + 32768. Built in ~1 ms.
class Int16Lut {
public:
    Int16Lut(const VoiWindow& w, std::uint32_t out_max);
    std::uint16_t operator()(std::int16_t x) const noexcept {
        return m_table[static_cast<std::size_t>(static_cast<int>(x) + 32768)];
    }
    /// Entry x + 32768 for x in [-32768, 32767].
    const std::uint16_t* data() const noexcept { return m_table.data(); }

private:
    std::vector<std::uint16_t> m_table;
};

/// Windows every voxel of `volume` into `out` (same size) on `threads` threads (0 = default):
/// the whole-volume path for the benchmark and for montages. int16 volumes go through an
/// Int16Lut; float32 volumes through voi_quantized() per voxel (NaN → 0).
void window_volume_u8(const core::Volume& volume, const VoiWindow& w, std::span<std::uint8_t> out,
                      int threads = 0);
void window_volume_u16(const core::Volume& volume, const VoiWindow& w, std::span<std::uint16_t> out,
                       int threads = 0);

}  // namespace planecast::window
