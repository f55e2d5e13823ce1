// SPDX-License-Identifier: Apache-2.0 — planecast/testing/scene_files.hpp (planecast_testing):
// the render scene files the end-to-end tests write (docs/scene.md), built in one place
// (header-only: the tests that use it link planecast::volume and nlohmann_json themselves).
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include <planecast/phantom/phantom.hpp>
#include <planecast/testing/phantom_volume.hpp>
#include <planecast/volume/volume_io.hpp>

namespace planecast::testing {

/// SPEC §8's oblique view (azimuth 30, elevation 20), and the plain anterior one.
inline const std::string kObliqueCamera = R"({"view": "anterior", "azimuth": 30, "elevation": 20})";
inline const std::string kAnteriorCamera = R"({"view": "anterior"})";

/// The text of a CT-Bone scene of `volume` (a path, escaped as JSON), a width × height image
/// seen by `camera` (a JSON object), then `extra`: further members, each after a comma
/// (e.g. `, "step": 0.4`), written as given so that a test may name a key the parser refuses.
inline std::string scene_json(const std::string& volume, int width, int height,
                              const std::string& extra = {},
                              const std::string& camera = kObliqueCamera) {
    std::string s = R"({"volume": )";
    s.append(nlohmann::json(volume).dump())
        .append(R"(, "transfer_function": "CT-Bone", "camera": )")
        .append(camera);
    s.append(R"(, "image": {"width": )").append(std::to_string(width));
    s.append(R"(, "height": )").append(std::to_string(height)).append("}");
    return s.append(extra).append("}");
}

/// A 32³ head phantom volume, 7 mm voxels centred on the LPS origin, in `dir`/vol.nrrd, and a
/// size × size oblique scene of it in `dir`/scene.json (`dir` is created).
inline void write_head_scene(const std::filesystem::path& dir, int size) {
    std::filesystem::create_directories(dir);
    volume::write_volume(dir / "vol.nrrd",
                         small_phantom(phantom::Anatomy::Head, {32, 32, 32}, {7.0, 7.0, 7.0}));
    std::ofstream(dir / "scene.json") << scene_json("vol.nrrd", size, size);
}

}  // namespace planecast::testing
