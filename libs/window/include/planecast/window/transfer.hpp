// SPDX-License-Identifier: Apache-2.0 — planecast/window/transfer.hpp: volume-rendering transfer
// functions (piecewise-linear colour and opacity over HU, presets.md §3) and their 1-D lookup
// table.
#pragma once

#include <algorithm>
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace planecast::window {

/// One opacity node: opacity per `unit_distance_mm` at `hu`.
struct OpacityNode {
    double hu;
    double opacity;
};
/// One colour node: linear RGB in [0, 1] at `hu`.
struct ColorNode {
    double hu;
    double r, g, b;
};
/// Blinn-Phong coefficients (Slicer's shade/ambient/diffuse/specular/specularPower).
struct Shading {
    bool enabled = false;
    double ambient = 0.1, diffuse = 0.9, specular = 0.2, power = 10.0;
};

/// A transfer function. Nodes are sorted by HU; outside the node range the end values hold.
/// `gradient_opacity` nodes map gradient magnitude (HU/mm) to an opacity factor; empty means
/// constant 1 (the renderer then never computes a gradient for opacity).
struct TransferFunction {
    std::string name;
    std::vector<OpacityNode> opacity;
    std::vector<ColorNode> color;
    std::vector<OpacityNode> gradient_opacity;
    double unit_distance_mm = 1.0;
    Shading shading;

    double opacity_at(double hu) const noexcept;               ///< piecewise-linear
    std::array<double, 3> color_at(double hu) const noexcept;  ///< piecewise-linear per channel
    double gradient_opacity_at(double gradient) const noexcept;
    /// True when gradient opacity is absent or constant 1 over its whole range.
    bool gradient_opacity_is_constant() const noexcept;
};

/// The TF sampled on a regular HU grid, built once per render. Entry = {r, g, b, opacity per
/// unit distance}. The step is fine enough for the steepest ramp of the TF (at most a tenth of
/// the narrowest node interval, at least 1/16 HU) and covers [hu_min, hu_max] of the nodes; when
/// that would take more than 2^20 entries (far end nodes, e.g. at ±1e9 HU) it covers only the
/// interval where the TF varies (the end values hold outside it), and if even that is too wide
/// for the fine step the step is coarser and `coarse` says so (the renderer warns).
struct TransferLut {
    double hu_min = 0.0;
    double inv_step = 1.0;  ///< entries per HU
    bool coarse = false;    ///< the step is coarser than the TF's narrowest interval needs
    std::vector<std::array<float, 4>> rgba;

    /// Linear interpolation between entries; clamps outside the range; NaN maps to entry 0.
    std::array<float, 4> lookup(float hu) const noexcept {
        const float x = (hu - static_cast<float>(hu_min)) * static_cast<float>(inv_step);
        const float last = static_cast<float>(rgba.size() - 1);
        const float xc = x > 0.0f ? (x < last ? x : last) : 0.0f;  // NaN → 0
        const auto i = static_cast<std::size_t>(xc);
        const std::size_t j = std::min(i + 1, rgba.size() - 1);
        const float f = xc - static_cast<float>(i);
        const auto& a = rgba[i];
        const auto& b = rgba[j];
        return {a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2]),
                a[3] + f * (b[3] - a[3])};
    }
};
TransferLut build_lut(const TransferFunction& tf);

/// Built-in presets (CT-Bone, CT-Muscle, CT-Soft-Tissue, CT-MIP, CT-Cardiac, CT-Cardiac2,
/// CT-Coronary-Arteries-3, CT-Chest-Contrast-Enhanced, ...), values from presets.md §3.
std::vector<std::string> tf_preset_names();
std::optional<TransferFunction> tf_preset(std::string_view name);
/// Parses our JSON TF format (docs/transfer-functions.md); throws Error{BadInput} naming
/// `source` and the missing/unknown key.
TransferFunction parse_tf_json(std::string_view text, std::string_view source);
/// Parses the <VolumeProperty> entries of a 3D Slicer presets.xml text.
std::vector<TransferFunction> parse_slicer_presets_xml(std::string_view text,
                                                       std::string_view source);

}  // namespace planecast::window
