// SPDX-License-Identifier: Apache-2.0 — planecast/render/camera.hpp: pinhole and orthographic
// cameras in LPS mm, built from a look-at or from a patient-axis view plus azimuth/elevation.
#pragma once

#include <optional>
#include <string_view>

#include <planecast/core/geometry.hpp>
#include <planecast/core/volume.hpp>

namespace planecast::render {

enum class Projection { Perspective, Orthographic };

/// Where the eye sits relative to the patient before azimuth/elevation are applied.
enum class PatientView { Anterior, Posterior, Left, Right, Superior, Inferior };
std::optional<PatientView> parse_patient_view(std::string_view name) noexcept;
const char* to_string(PatientView v) noexcept;

/// A camera in LPS mm. Rays start at the eye (perspective) or on the eye plane (orthographic);
/// t >= 0 only, so a camera inside the volume sees what lies in front of it.
struct Camera {
    core::Vec3 eye{0, -500, 0};
    core::Vec3 target{0, 0, 0};
    core::Vec3 up{0, 0, 1};
    Projection projection = Projection::Perspective;
    double fov_y_deg = 30.0;        ///< perspective: full vertical field of view
    double half_height_mm = 100.0;  ///< orthographic: half the image height on the eye plane
};

/// Eye at `distance_mm` from the volume's bounds centre along the view axis rotated by azimuth
/// (about the view's up axis) and elevation (toward up). distance <= 0 chooses a distance that
/// frames the whole volume (R / sin(fov/2) / 1.4, R = half the bounds diagonal, as the VTK peer).
/// `zoom` > 1 magnifies.
Camera patient_view_camera(const core::Geometry& volume, PatientView view, double azimuth_deg,
                           double elevation_deg, Projection projection, double fov_y_deg = 30.0,
                           double distance_mm = 0.0, double zoom = 1.0);

/// Orthonormal camera frame and per-pixel ray generation; rays have unit direction in LPS.
class RayGenerator {
public:
    /// Throws Error{Usage} when eye == target, up is parallel to the view direction, the field
    /// of view is not in (0, 180) or a value is not finite.
    RayGenerator(const Camera& camera, int width, int height);
    /// Ray through the centre of pixel (x, y); y = 0 is the top row.
    core::Ray ray(int x, int y) const noexcept;

private:
    Camera m_camera;
    core::Vec3 m_forward, m_right, m_up;
    double m_scale_x = 1.0, m_scale_y = 1.0;
    int m_width = 1, m_height = 1;
};

}  // namespace planecast::render
