// SPDX-License-Identifier: Apache-2.0 — libs/render/src/camera.cpp: camera frames and rays.
#include <cmath>
#include <numbers>
#include <string>

#include <planecast/core/error.hpp>
#include <planecast/render/camera.hpp>

namespace planecast::render {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

bool finite(core::Vec3 v) noexcept {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// View axis (from the focal point toward the eye) and screen up, LPS.
struct Axes {
    core::Vec3 view, up;
};
Axes view_axes(PatientView v) noexcept {
    switch (v) {
        case PatientView::Anterior:
            return {{0, -1, 0}, {0, 0, 1}};
        case PatientView::Posterior:
            return {{0, 1, 0}, {0, 0, 1}};
        case PatientView::Left:
            return {{1, 0, 0}, {0, 0, 1}};
        case PatientView::Right:
            return {{-1, 0, 0}, {0, 0, 1}};
        case PatientView::Superior:
            return {{0, 0, 1}, {0, -1, 0}};
        case PatientView::Inferior:
            return {{0, 0, -1}, {0, -1, 0}};
    }
    return {{0, -1, 0}, {0, 0, 1}};
}

}  // namespace

std::optional<PatientView> parse_patient_view(std::string_view n) noexcept {
    if (n == "anterior") return PatientView::Anterior;
    if (n == "posterior") return PatientView::Posterior;
    if (n == "left") return PatientView::Left;
    if (n == "right") return PatientView::Right;
    if (n == "superior") return PatientView::Superior;
    if (n == "inferior") return PatientView::Inferior;
    return std::nullopt;
}

const char* to_string(PatientView v) noexcept {
    constexpr const char* names[] = {"anterior", "posterior", "left",
                                     "right",    "superior",  "inferior"};
    return names[static_cast<int>(v)];
}

Camera patient_view_camera(const core::Geometry& g, PatientView view, double azimuth_deg,
                           double elevation_deg, Projection projection, double fov_y_deg,
                           double distance_mm, double zoom) {
    // Focal point: centre of the bounds; R: half the bounds diagonal (VTK peer, common.h)
    const core::Affine i2p = g.index_to_patient();
    core::Vec3 hi_idx{static_cast<double>(g.extent[0] - 1), static_cast<double>(g.extent[1] - 1),
                      static_cast<double>(g.extent[2] - 1)};
    const core::Vec3 focal = i2p.apply(0.5 * hi_idx);
    const double radius = 0.5 * core::norm(i2p.apply_vector(hi_idx));
    const Axes ax = view_axes(view);
    const core::Vec3 right = core::cross(ax.up, ax.view);
    const double az = azimuth_deg * kDeg, el = elevation_deg * kDeg;
    const core::Vec3 dir =
        std::cos(el) * (std::cos(az) * ax.view + std::sin(az) * right) + std::sin(el) * ax.up;
    const double half_fov = 0.5 * fov_y_deg * kDeg;
    const double dist =
        distance_mm > 0.0 ? distance_mm : std::max(radius, 1.0) / std::sin(half_fov) / 1.4;
    Camera c;
    c.target = focal;
    c.eye = focal + dist * dir;
    c.up = ax.up - core::dot(ax.up, dir) * dir;  // orthogonalised against the view direction
    c.projection = projection;
    c.fov_y_deg = 2.0 * std::atan(std::tan(half_fov) / zoom) / kDeg;
    c.half_height_mm = dist * std::tan(half_fov) / zoom;
    return c;
}

RayGenerator::RayGenerator(const Camera& camera, int width, int height)
    : m_camera(camera), m_width(width), m_height(height) {
    if (!finite(camera.eye) || !finite(camera.target) || !finite(camera.up))
        throw Error(Errc::Usage, "camera: eye, target and up must be finite");
    const core::Vec3 f = camera.target - camera.eye;
    if (!(core::norm(f) > 0.0)) throw Error(Errc::Usage, "camera: eye and target coincide");
    m_forward = core::normalized(f);
    m_right = core::cross(m_forward, camera.up);
    if (!(core::norm(m_right) > 1e-9 * core::norm(camera.up)))
        throw Error(Errc::Usage, "camera: up is parallel to the view direction");
    m_right = core::normalized(m_right);
    m_up = core::cross(m_right, m_forward);
    if (width < 1 || height < 1) throw Error(Errc::Usage, "camera: image size must be positive");
    const double aspect = static_cast<double>(width) / height;
    if (camera.projection == Projection::Perspective) {
        if (!(camera.fov_y_deg > 0.0 && camera.fov_y_deg < 180.0))
            throw Error(Errc::Usage, "camera: fov must be in (0, 180) degrees");
        m_scale_y = std::tan(0.5 * camera.fov_y_deg * kDeg);
    } else {
        if (!(camera.half_height_mm > 0.0) || !std::isfinite(camera.half_height_mm))
            throw Error(Errc::Usage, "camera: orthographic half height must be positive");
        m_scale_y = camera.half_height_mm;
    }
    m_scale_x = m_scale_y * aspect;
}

core::Ray RayGenerator::ray(int x, int y) const noexcept {
    const double sx = (2.0 * (x + 0.5) / m_width - 1.0) * m_scale_x;
    const double sy = (1.0 - 2.0 * (y + 0.5) / m_height) * m_scale_y;
    if (m_camera.projection == Projection::Perspective)
        return {m_camera.eye, core::normalized(m_forward + sx * m_right + sy * m_up)};
    return {m_camera.eye + sx * m_right + sy * m_up, m_forward};
}

}  // namespace planecast::render
