// SPDX-License-Identifier: Apache-2.0 — testing/fuzz/tf_fuzz.cpp: libFuzzer entry for the two
// transfer-function parsers (our JSON format, docs/transfer-functions.md, and 3D Slicer's
// presets.xml) and the lookup table built from what they return. The first input byte picks the
// parser. A planecast::Error is an accepted outcome.
#include <cstdint>
#include <string_view>

#include <planecast/core/error.hpp>
#include <planecast/window/transfer.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
    try {
        if (data[0] & 1) {
            for (const auto& tf : planecast::window::parse_slicer_presets_xml(text, "fuzz.xml"))
                (void)planecast::window::build_lut(tf);
        } else {
            (void)planecast::window::build_lut(planecast::window::parse_tf_json(text, "fuzz.json"));
        }
    } catch (const planecast::Error&) {
    }
    return 0;
}
