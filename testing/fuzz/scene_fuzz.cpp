// SPDX-License-Identifier: Apache-2.0 — testing/fuzz/scene_fuzz.cpp: libFuzzer entry for the
// render-scene JSON parser (docs/scene.md), then camera resolution and the TF lookup table it
// implies. A planecast::Error is an accepted outcome; crashes, sanitizer reports, hangs and any
// other exception are findings.
#include <cstdint>
#include <string_view>

#include <planecast/core/error.hpp>
#include <planecast/scene/scene.hpp>
#include <planecast/window/transfer.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        const auto scene = planecast::scene::parse_scene(text, "fuzz.json", "/nonexistent");
        (void)planecast::window::build_lut(scene.tf);
        // A small anisotropic grid: resolving the camera exercises view/look-at framing.
        planecast::core::Geometry g;
        g.extent = {16, 12, 5};
        g.spacing = {0.5, 0.5, 2.0};
        (void)planecast::scene::resolve_camera(scene.camera, g);
    } catch (const planecast::Error&) {
    }
    return 0;
}
