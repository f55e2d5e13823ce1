// SPDX-License-Identifier: Apache-2.0 — planecast/volume/resample.hpp: resample an acquired stack
// (tilted, irregular, oblique) onto a regular orthogonal grid (SPEC §4). Details: docs/volume.md.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <planecast/core/geometry.hpp>
#include <planecast/core/volume.hpp>

namespace planecast::volume {

/// nearest and linear run planecast's own exact path (per-slice positions, padding mask);
/// bspline (cubic, order 3) and sinc (Hamming-windowed, radius 3) run ITK's interpolators.
enum class Interpolator { Nearest, Linear, BSpline, Sinc };
std::optional<Interpolator> parse_interpolator(std::string_view name) noexcept;
const char* to_string(Interpolator i) noexcept;

/// Output axes: keep = the input's in-plane axes and the slice normal (de-sheared);
/// lps = identity; ras = (-x, -y, +z) in LPS.
enum class Orientation { Keep, Lps, Ras };
std::optional<Orientation> parse_orientation(std::string_view name) noexcept;
const char* to_string(Orientation o) noexcept;

/// Output spacing: keep = in-plane spacing and the slice spacing on the normal (median; the
/// smallest gap when irregular, so every acquired slice reaches the grid); iso = the smallest of
/// those on all axes; given = `mm` (each > 0).
struct Spacing {
    enum class Mode { Keep, Iso, Given } mode = Mode::Keep;
    core::Vec3 mm;
};
/// "keep", "iso" or "SX,SY,SZ" (mm, each finite and > 0); nullopt otherwise.
std::optional<Spacing> parse_spacing(std::string_view text) noexcept;

/// An acquired stack: the volume (its direction may be sheared) plus, for irregular stacks, the
/// position of every slice k as mm along direction column 2 from `origin`. Slice k's voxel (i,j)
/// is at origin + D·(i·Δx, j·Δy, 0) + slice_offsets_mm[k]·D.column(2). Empty = k·spacing[2].
struct Stack {
    core::Volume volume;
    std::vector<double> slice_offsets_mm;
};

/// Builds a Stack from the LPS position of every slice's voxel (0,0) (DICOM
/// ImagePositionPatient, in k order): offsets are the positions projected on direction column 2.
/// Throws Error{BadInput} when a position is off that line by more than half the smallest pixel
/// spacing (rounding of stored positions stays below that; docs/dicom.md).
Stack stack_from_positions(core::Volume volume, const std::vector<core::Vec3>& positions);
/// The offsets alone (same rule and errors), e.g. for write_volume() to keep in the file.
std::vector<double> slice_offsets_from_positions(const core::Geometry& geometry,
                                                 const std::vector<core::Vec3>& positions);

struct ResampleOptions {
    Spacing spacing;
    Interpolator interpolator = Interpolator::Linear;
    Orientation orientation = Orientation::Keep;
    double pad_hu = -1024.0;              ///< output value outside the acquired field of view
    std::optional<double> padding_value;  ///< input voxels equal to it are excluded (not blended)
    int threads = 0;                      ///< 0 = core::default_thread_count()
};

/// A gap between consecutive acquired slices of 1.5× the median slice spacing or more (at least
/// one slice missing; this includes every gap wider than 2×).
struct SliceGap {
    std::int64_t after_slice;  ///< k of the slice before the gap (input order)
    std::int64_t next_slice;   ///< k of the slice after it
    double from_mm, to_mm;     ///< positions of the two slices on the slice normal
    double gap_mm, median_mm;
};

/// What resample() did, for the sidecar: enough to map every output voxel back to the input.
struct ResampleTransform {
    core::Geometry input;   ///< as given (sheared direction kept)
    core::Geometry output;  ///< orthogonal
    Interpolator interpolator = Interpolator::Linear;
    Orientation orientation = Orientation::Keep;
    Spacing spacing;
    double pad_hu = -1024.0;
    std::optional<double> padding_value;
    std::string engine;                      ///< "copy", "planecast-linear", "planecast-nearest",
                                             ///< "itk-bspline3", "itk-windowed-sinc"
    core::Vec3 slice_normal;                 ///< LPS unit normal of the input slices
    double tilt_deg = 0.0;                   ///< angle between input k axis and the slice normal
    bool irregular = false;                  ///< some gap deviates > 1 % from the median
    bool regularised_before_itk = false;     ///< irregular stack first made regular (linear)
    double median_slice_spacing_mm = 0.0;    ///< on the normal
    std::vector<double> slice_positions_mm;  ///< each input slice on the normal (input order)
    std::vector<SliceGap> gaps;
    /// Output continuous index → input continuous index through the input's nominal grid
    /// (k · spacing[2]); an irregular stack's true slice positions are slice_positions_mm.
    core::Affine output_index_to_input_index;
    bool float_output = false;  ///< int16 input promoted (bspline/sinc overshoot)
};

struct ResampleResult {
    core::Volume volume;
    ResampleTransform transform;
    std::vector<std::string> warnings;  ///< one line each, e.g. a named gap
};

/// The warnings for a person (issue 13): `warnings` (ResampleResult::warnings) with the gap
/// lines, when `gaps` holds more than one, replaced by one line with the count and the range of
/// gap sizes and slices (the JSON keeps every gap).
std::vector<std::string> warning_lines(const std::vector<std::string>& warnings,
                                       const std::vector<SliceGap>& gaps);

/// The output grid resample() would allocate, without allocating. Throws Error{BadInput} for a
/// bad stack (duplicate slice positions, offsets count ≠ extent), Error{Usage} for bad options,
/// Error{LimitExceeded} beyond core::kMaxVoxels (2^31).
core::Geometry plan_output_geometry(const Stack& in, const ResampleOptions& options);

/// Resamples onto plan_output_geometry(). int16 in → int16 out for nearest/linear, float32 for
/// bspline/sinc (their overshoot does not fit the input range). The identity case (regular,
/// orthonormal, same grid) returns the input voxels unchanged.
/// planecast-resample's options from their text as typed (--spacing, --interp, --orient, --pad,
/// --padding-value, --threads); throws Error{Usage} naming the flag. The app and the Python
/// module both build their options here.
ResampleOptions resample_options(const std::string& spacing, const std::string& interp,
                                 const std::string& orient, double pad,
                                 std::optional<double> padding_value, int threads);

ResampleResult resample(const Stack& in, const ResampleOptions& options);
/// As above; moves the voxels instead of copying them in the identity case.
ResampleResult resample(Stack&& in, const ResampleOptions& options);
/// A regular stack (no per-slice offsets).
ResampleResult resample(const core::Volume& in, const ResampleOptions& options);

/// The transform and warnings as a JSON object (UTF-8, no PHI: geometry and parameters only).
std::string to_json(const ResampleResult& result);

}  // namespace planecast::volume
