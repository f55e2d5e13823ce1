// SPDX-License-Identifier: Apache-2.0 — planecast/scene/scene.hpp: the render-scene JSON format
// (docs/scene.md) parsed strictly into render settings: unknown keys are errors naming the key,
// malformed JSON reports line and column.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <planecast/core/volume.hpp>
#include <planecast/render/camera.hpp>
#include <planecast/render/render.hpp>
#include <planecast/window/transfer.hpp>

namespace planecast::scene {

/// The camera as declared: a look-at, or a patient-axis view resolved against the volume.
struct CameraSpec {
    /// Set: view + azimuth/elevation (anterior by default); unset: look-at eye/target/up.
    std::optional<render::PatientView> view = render::PatientView::Anterior;
    double azimuth_deg = 0.0, elevation_deg = 0.0;
    double distance_mm = 0.0;  ///< 0: frame the whole volume
    double zoom = 1.0;
    render::Projection projection = render::Projection::Perspective;
    double fov_y_deg = 30.0;
    double half_height_mm = 0.0;  ///< look-at orthographic; 0: derived from fov and distance
    core::Vec3 eye, target, up{0, 0, 1};
};

struct Scene {
    std::filesystem::path volume;  ///< resolved against the scene file's directory
    CameraSpec camera;
    window::TransferFunction tf;
    render::RenderSettings settings;
    std::vector<std::string> notes;  ///< e.g. an effect the loader dropped as a no-op
    /// "body": render a masked copy of the volume (qc::body_mask: table and headrest set to air,
    /// the input never written; applied by the app, docs/scene.md); empty: the volume as is.
    std::string mask;
};

/// Parses scene JSON. `source` names the file in messages; relative volume paths resolve
/// against `base_dir`. Throws Error{BadInput} ("FILE: line L, column C: ..." for malformed
/// JSON; "FILE: unknown key \"camera.foo\"" ...) and Error{Usage}/Error{LimitExceeded} from the
/// render settings' validation.
Scene parse_scene(std::string_view text, std::string_view source,
                  const std::filesystem::path& base_dir);

/// The text of a scene file; throws Error{InputMissing} naming the file if it is absent or
/// unreadable. Kept apart from parse_scene so callers can also hash the text (bench cache).
std::string read_scene_file(const std::filesystem::path& path);

// The volume a scene names (a gridded volume file or a DICOM folder) is loaded by
// volume::load_volume_source (planecast/volume/source.hpp), the one volume source.

/// The text of a scene file (parse_scene reads it back): `volume` as written, `tf` a preset name
/// or an inline transfer function (a JSON object, spliced as is), an anterior view turned 30°
/// azimuth and 20° elevation, a square image of `size`, the sampler's name and step in mm, early
/// termination at 0.99, shading when asked. The report's render and bench scenes.
std::string scene_json(const std::string& volume, const std::string& tf, const std::string& sampler,
                       int size, double step_mm, bool shading);

/// The camera for a volume's geometry.
render::Camera resolve_camera(const CameraSpec& spec, const core::Geometry& volume);

}  // namespace planecast::scene
