// SPDX-License-Identifier: Apache-2.0 — testing/fuzz/presets_fuzz.cpp: libFuzzer entry for the
// two presets files a user hands planecast: 3D Slicer's presets.xml (every <VolumeProperty>, then
// the lookup table of each transfer function it yields) and the window-presets JSON of
// `planecast-window --presets` (docs/window.md; then each preset is looked up by name). The first
// input byte picks the parser. A planecast::Error is an accepted outcome.
#include <cstdint>
#include <string_view>

#include <planecast/core/error.hpp>
#include <planecast/window/presets.hpp>
#include <planecast/window/transfer.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
    try {
        if (data[0] & 1) {
            for (const auto& tf : planecast::window::parse_slicer_presets_xml(text, "fuzz.xml")) {
                (void)planecast::window::build_lut(tf);
                (void)tf.opacity_at(0.0), (void)tf.color_at(100.0);
            }
        } else {
            planecast::window::WindowPresets presets;
            presets.add_json(text, "fuzz.json");
            for (const auto& p : presets.all()) (void)presets.get(p.name);
            (void)presets.names();
        }
    } catch (const planecast::Error&) {
    }
    return 0;
}
