// SPDX-License-Identifier: Apache-2.0 — libs/window/src/transfer_presets.cpp: the built-in
// volume-rendering presets, kept as 3D Slicer's own presets.xml entries and parsed at first use.
#include <string>

#include <planecast/window/transfer.hpp>

namespace planecast::window {
namespace {

// Verbatim optical attributes of 3D Slicer's Modules/Loadable/VolumeRendering/Resources/
// presets.xml (repository Slicer/Slicer, commit 1a889b0d8dc3b034ac11631a237a54ada115ef7e),
// the set presets.md §3 tabulates (and abbreviates for CT-MIP and CT-Coronary-Arteries-3).
// Only the name and the optics are kept; id/selected/userTags carry nothing for rendering.
constexpr const char* kSlicerPresets = R"xml(<MRML>
<VolumeProperty name="CT-Bone" gradientOpacity="4 0 1 255 1" specularPower="10" scalarOpacity="8 -3024 0 -16.4458 0 641.385 0.715686 3071 0.705882" specular="0.2" shade="1" ambient="0.1" colorTransfer="16 -3024 0 0 0 -16.4458 0.729412 0.254902 0.301961 641.385 0.905882 0.815686 0.552941 3071 1 1 1" diffuse="0.9"/>
<VolumeProperty name="CT-Muscle" gradientOpacity="4 0 1 255 1" specularPower="10" scalarOpacity="10 -3024 0 -155.407 0 217.641 0.676471 419.736 0.833333 3071 0.803922" specular="0.2" shade="1" ambient="0.1" colorTransfer="20 -3024 0 0 0 -155.407 0.54902 0.25098 0.14902 217.641 0.882353 0.603922 0.290196 419.736 1 0.937033 0.954531 3071 0.827451 0.658824 1" diffuse="0.9"/>
<VolumeProperty name="CT-Soft-Tissue" gradientOpacity="4 0 1 255 1" specularPower="1" scalarOpacity="10 -2048 0 -167.01 0 -160 1 240 1 3661 1" specular="0" shade="0" ambient="0.2" colorTransfer="20 -2048 0 0 0 -167.01 0 0 0 -160 0.0556356 0.0556356 0.0556356 240 1 1 1 3661 1 1 1" diffuse="1"/>
<VolumeProperty name="CT-MIP" gradientOpacity="4 0 1 255 1" specularPower="10" scalarOpacity="8 -3024 0 -637.62 0 700 1 3071 1" specular="0.2" shade="1" ambient="0.1" colorTransfer="16 -3024 0 0 0 -637.62 1 1 1 700 1 1 1 3071 1 1 1" diffuse="0.9"/>
<VolumeProperty name="CT-Cardiac" gradientOpacity="4 0 1 255 1" specularPower="10" scalarOpacity="12 -3024 0 -77.6875 0 94.9518 0.285714 179.052 0.553571 260.439 0.848214 3071 0.875" specular="0.2" shade="1" ambient="0.1" colorTransfer="24 -3024 0 0 0 -77.6875 0.54902 0.25098 0.14902 94.9518 0.882353 0.603922 0.290196 179.052 1 0.937033 0.954531 260.439 0.615686 0 0 3071 0.827451 0.658824 1" diffuse="0.9"/>
<VolumeProperty name="CT-Cardiac2" gradientOpacity="4 0 1 255 1" specularPower="10" scalarOpacity="12 -3024 0 42.8964 0 163.488 0.428571 277.642 0.776786 1587 0.754902 3071 0.754902" specular="0.2" shade="1" ambient="0.1" colorTransfer="24 -3024 0 0 0 42.8964 0.54902 0.25098 0.14902 163.488 0.917647 0.639216 0.0588235 277.642 1 0.878431 0.623529 1587 1 1 1 3071 0.827451 0.658824 1" diffuse="0.9"/>
<VolumeProperty name="CT-Coronary-Arteries-3" gradientOpacity="4 0 1 255 1" specularPower="10" scalarOpacity="14 -2048 0 128.643 0 129.982 0.0982143 173.636 0.669643 255.884 0.857143 584.878 0.866071 3661 1" specular="0.2" shade="1" ambient="0.1" colorTransfer="28 -2048 0 0 0 128.643 0 0 0 129.982 0.615686 0 0.0156863 173.636 0.909804 0.454902 0 255.884 0.886275 0.886275 0.886275 584.878 0.968627 0.968627 0.968627 3661 1 1 1" diffuse="0.9"/>
<VolumeProperty name="CT-Chest-Contrast-Enhanced" gradientOpacity="4 0 1 255 1" specularPower="10" scalarOpacity="10 -3024 0 67.0106 0 251.105 0.446429 439.291 0.625 3071 0.616071" specular="0.2" shade="1" ambient="0.1" colorTransfer="20 -3024 0 0 0 67.0106 0.54902 0.25098 0.14902 251.105 0.882353 0.603922 0.290196 439.291 1 0.937033 0.954531 3071 0.827451 0.658824 1" diffuse="0.9"/>
</MRML>)xml";

const std::vector<TransferFunction>& builtin() {
    static const std::vector<TransferFunction> kAll =
        parse_slicer_presets_xml(kSlicerPresets, "built-in presets");
    return kAll;
}

}  // namespace

std::vector<std::string> tf_preset_names() {
    std::vector<std::string> names;
    for (const auto& tf : builtin()) names.push_back(tf.name);
    return names;
}

std::optional<TransferFunction> tf_preset(std::string_view name) {
    for (const auto& tf : builtin())
        if (tf.name == name) return tf;
    return std::nullopt;
}

}  // namespace planecast::window
