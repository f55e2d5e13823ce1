// SPDX-License-Identifier: Apache-2.0 — planecast/window/mpr.hpp: multi-planar reformatting
// (axial, coronal, sagittal, oblique) through a gridded volume, with square pixels and the
// radiological display convention (docs/window.md).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <planecast/core/geometry.hpp>
#include <planecast/core/volume.hpp>
#include <planecast/window/voi.hpp>

namespace planecast::window {

/// Acquired: the stored slices themselves (index axis 2), as stored (no view convention).
enum class ViewKind { Axial, Coronal, Sagittal, Oblique, Acquired };

/// A view direction. For Oblique, `normal` is the plane normal in LPS (any length > 0).
struct View {
    ViewKind kind = ViewKind::Axial;
    core::Vec3 normal{0.0, 0.0, 1.0};
};
/// "axial", "coronal", "sagittal", "oblique:NX,NY,NZ" (LPS) or "acquired"; Error{Usage}
/// otherwise.
View parse_view(std::string_view text);
std::string to_string(const View& v);

/// Which plane of the view: the middle one, an index, or a patient coordinate (mm).
struct SliceSelect {
    enum class Mode { Mid, Index, Mm };
    Mode mode = Mode::Mid;
    double value = 0.0;  ///< index (integer) or mm
};
/// "mid", an integer ("12") or millimetres ("-35.5mm" or "-35.5 mm"); Error{Usage} otherwise.
SliceSelect parse_slice(std::string_view text);

/// The planes a view has through a volume, and how they are laid out.
///
/// Display convention (radiological): axial — image right = patient left (+x LPS), image down
/// = posterior (+y), seen from the feet; coronal — right = patient left (+x), down = inferior
/// (−z), seen from the front; sagittal — right = posterior (+y), down = inferior (−z), seen
/// from the patient's left. Oblique views take the in-plane axes of the closest of these three
/// (largest |normal · axis|), projected onto the plane.
///
/// Axial/coronal/sagittal on a volume whose direction is a signed permutation are cut on the
/// grid: INDEX is the volume's own index along the view normal (0 … count-1), no interpolation
/// across planes, and along an in-plane axis coarser than the finer in-plane spacing values are
/// linearly interpolated onto square pixels of the finer spacing. Every other case (oblique, or
/// a rotated orthogonal volume) samples trilinearly on planes spaced by the finest volume
/// spacing, INDEX counting from the plane through the corner lowest along the normal.
///
/// A sheared volume (non-orthogonal direction, e.g. a gantry-tilted DICOM stack) is cut in
/// physical space by every patient-axis view, like an oblique plane: they are true LPS planes.
///
/// Acquired (issue 25 point 2): plane INDEX is index plane k = INDEX of the volume exactly as
/// stored — image column = index i (along a DICOM row), image row = index j, no flip, no
/// interpolation, no square-pixel resampling (width × height = extent[0] × extent[1]), whatever
/// the direction (sheared or not); the plane normal (for MMmm and plane_mm) is the slice normal
/// column(0) × column(1). pixel_mm() is the spacing along a row (spacing[0]).
class Mpr {
public:
    /// Throws Error{BadInput} for an invalid geometry (core::validate) and Error{LimitExceeded}
    /// for a plane over 2^26 pixels, naming `what`.
    /// `positions` (the acquired view only; one per slice, k order, e.g. a DICOM series' true
    /// IPPs): where each stored slice lies, for plane_mm() and MMmm of a gapped stack; otherwise
    /// the grid's positions are used.
    Mpr(const core::Volume& volume, const View& view, const std::string& what,
        const std::vector<core::Vec3>& positions = {});

    std::int64_t plane_count() const noexcept { return m_count; }
    int width() const noexcept { return m_width; }
    int height() const noexcept { return m_height; }
    double pixel_mm() const noexcept { return m_pixel_mm; }
    bool on_grid() const noexcept { return m_on_grid; }
    /// Unit LPS normal of the planes (plane_mm() is measured along it).
    const core::Vec3& normal() const noexcept { return m_normal; }

    /// The plane index for a selection; Error{Usage} naming `what` when outside the volume (the
    /// acquired view: MMmm must be within a quarter slice spacing of a stored slice, no blend).
    double resolve(const SliceSelect& s) const;
    /// Position (mm along the unit normal, n·p) of plane `index` (fractional allowed).
    double plane_mm(double index) const noexcept;

    /// Samples plane `index` (resolve()d) into width()×height() HU values, row-major, top row
    /// first. Pixels outside the volume are NaN (windowed to black).
    std::vector<float> sample(double index) const;

private:
    const core::Volume* m_volume;
    std::string m_what, m_view_name;
    core::Vec3 m_normal, m_u, m_v;  // unit LPS axes: normal, image right, image down
    bool m_on_grid = false;
    bool m_stored = false;  // the acquired view: stored pixels, not squared
    // On-grid: index axes of image u, v and the normal, and whether each runs reversed
    int m_axis_u = 0, m_axis_v = 1, m_axis_n = 2;
    bool m_flip_u = false, m_flip_v = false;
    // Oblique: plane origin offset (mm along n of plane 0) and in-plane start (mm along u, v)
    double m_n0 = 0.0, m_u0 = 0.0, m_v0 = 0.0;
    std::int64_t m_count = 1;
    int m_width = 1, m_height = 1;
    double m_width_d = 1.0, m_height_d = 1.0;  // before the size check
    double m_pixel_mm = 1.0;
    double m_step_n = 1.0;           // mm between planes
    std::vector<double> m_slice_mm;  // acquired view: n·position of each stored slice, or empty
};

/// A windowed grey image, row-major, top row first, values in [0, out_max].
struct GreyImage {
    int width = 0;
    int height = 0;
    std::vector<std::uint16_t> pixels;
};

/// Windows HU values (NaN → 0) with voi_quantized(); Error{Usage} for an invalid window.
GreyImage window_plane(const std::vector<float>& hu, int width, int height, const VoiWindow& w,
                       std::uint32_t out_max);
/// One plane of the view, windowed.
GreyImage render_view(const Mpr& mpr, double index, const VoiWindow& w, std::uint32_t out_max);
/// The plane indices of an N-plane montage: centres of N equal bins over the planes (rounded
/// to whole planes on the grid), in order.
std::vector<double> montage_indices(const Mpr& mpr, int n);
/// N evenly spaced planes tiled row-major in a grid of ceil(sqrt(N)) columns, no gaps; tiles
/// beyond N are black.
GreyImage render_montage(const Mpr& mpr, int n, const VoiWindow& w, std::uint32_t out_max);

}  // namespace planecast::window
