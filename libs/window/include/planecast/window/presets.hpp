// SPDX-License-Identifier: Apache-2.0 — planecast/window/presets.hpp: named 2-D window presets
// (presets.md §1, cited in docs/window.md) and user presets from JSON text.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace planecast::window {

/// A named window: width W and level (centre) L in HU, with its group and source.
struct WindowPreset {
    std::string name;    ///< e.g. "brain"
    std::string group;   ///< head, chest, heart, abdomen, any, user
    double width = 0.0;  ///< W
    double level = 0.0;  ///< L (window centre)
    std::string source;  ///< citation
};

/// The built-in table, in presets.md §1 order.
const std::vector<WindowPreset>& builtin_window_presets();

/// A preset set: the built-ins, optionally extended or overridden (same name) by user presets.
class WindowPresets {
public:
    WindowPresets();  ///< the built-ins
    /// Adds or replaces presets from JSON text (docs/window.md):
    /// {"presets": [{"name": "x", "width": 80, "level": 40, "group": "..", "source": ".."}]}.
    /// `name`, `width`, `level` are required; throws Error{BadInput} naming `source` and the
    /// missing or bad key, e.g. `f.json: presets[1]: missing key "width"`.
    void add_json(std::string_view text, std::string_view source);

    const std::vector<WindowPreset>& all() const noexcept { return m_presets; }
    std::optional<WindowPreset> find(std::string_view name) const;
    /// The preset or Error{Usage}: `unknown window preset "x" (valid: brain, subdural, ...)`.
    const WindowPreset& get(std::string_view name) const;
    /// "brain, subdural, ..." in table order.
    std::string names() const;

private:
    std::vector<WindowPreset> m_presets;
};

}  // namespace planecast::window
