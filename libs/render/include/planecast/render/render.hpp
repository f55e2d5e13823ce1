// SPDX-License-Identifier: Apache-2.0 — planecast/render/render.hpp: ray casting a gridded volume
// with the trilinear, the plane-based (SPEC §6) or the tricubic sampler. No I/O: images are float
// buffers.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <planecast/core/geometry.hpp>
#include <planecast/core/volume.hpp>
#include <planecast/render/camera.hpp>
#include <planecast/window/transfer.hpp>

namespace planecast::render {

/// trilinear (8 taps), plane (SPEC §6: knots on index planes), tricubic (Catmull–Rom, 64 taps:
/// the higher-order reference; regular steps, no empty-space or MIP skipping).
enum class SamplerKind { Trilinear, Plane, Tricubic };
enum class PlaneInterp { Bilinear, Paper };  ///< 4-vertex bilinear or eq. 10's 3-vertex formula
enum class PlaneFamily { Most, Fewest, X, Y, Z };
/// post: interpolate HU, then classify; pre: interpolate per-voxel classified RGBA;
/// preintegrated: composite each segment between consecutive samples (or knots) whole, its HU
/// taken as linear, from a pre-integration table (composite only; SPEC §6).
enum class Classification { Post, Pre, Preintegrated };
enum class Mode { Composite, Mip, Minip, Average };
/// How a ray is sampled: every `step_mm` (millimetres), once per plane crossing (crossings), or
/// at the plane reconstruction's knots themselves, no step (knots). The plane sampler takes all
/// three, the others millimetres only. Names: "mm", "crossings", "knots" (the one table the
/// scene, the stats, the bench and Python use).
enum class StepMode { Millimetres, Crossings, Knots };

std::optional<SamplerKind> parse_sampler(std::string_view s) noexcept;
std::optional<PlaneInterp> parse_plane_interp(std::string_view s) noexcept;
std::optional<PlaneFamily> parse_plane_family(std::string_view s) noexcept;
std::optional<Classification> parse_classification(std::string_view s) noexcept;
std::optional<Mode> parse_mode(std::string_view s) noexcept;
std::optional<StepMode> parse_step_mode(std::string_view s) noexcept;
const char* to_string(SamplerKind v) noexcept;
const char* to_string(PlaneInterp v) noexcept;
const char* to_string(PlaneFamily v) noexcept;
const char* to_string(Classification v) noexcept;
const char* to_string(Mode v) noexcept;
const char* to_string(StepMode v) noexcept;

/// Half-space kept by a clip plane: dot(p - point, normal) >= 0 (LPS mm).
struct ClipPlane {
    core::Vec3 point;
    core::Vec3 normal;
};
/// Axis-aligned LPS box kept by clipping (mm).
struct ClipBox {
    core::Vec3 min;
    core::Vec3 max;
};

/// Effects a scene declares; what is not declared is not compiled into the ray loop.
struct Effects {
    bool shading = false;                      ///< gradient Blinn-Phong, headlight, TF coefficients
    bool gradient_opacity = false;             ///< ignored when the TF's is constant 1
    std::optional<double> early_termination;   ///< stop a ray once opacity >= threshold
    bool empty_space_skipping = false;         ///< min/max macro cells classified per TF
    std::optional<std::uint64_t> jitter_seed;  ///< per-pixel start offset in [0, step)
    std::optional<ClipBox> clip_box;
    std::vector<ClipPlane> clip_planes;
};

/// Largest image accepted: each side and the pixel count (Errc::LimitExceeded beyond).
inline constexpr int kMaxImageSide = 16384;
inline constexpr std::int64_t kMaxImagePixels = std::int64_t{1} << 28;
inline constexpr int kMaxPlaneStride = 64;

struct RenderSettings {
    int width = 512, height = 512;
    SamplerKind sampler = SamplerKind::Trilinear;
    PlaneInterp plane_interp = PlaneInterp::Bilinear;
    PlaneFamily plane_family = PlaneFamily::Most;
    StepMode step_mode = StepMode::Millimetres;
    double step_mm =
        0.5;  ///< regular sample spacing along the ray (mm), > 0 (StepMode::Millimetres)
    /// Plane sampler: knots on every N-th plane of the family (1 .. kMaxPlaneStride); each knot
    /// is still an exact bilinear value, the reconstruction between knots is linear.
    int plane_stride = 1;
    Classification classification = Classification::Post;
    Mode mode = Mode::Composite;
    Effects effects;
    std::array<double, 4> background{0, 0, 0, 1};  ///< linear RGBA, composited last
    int threads = 0;                               ///< 0 = core::default_thread_count()
    /// Use the SIMD (AVX2) kernels when the CPU has them; false forces the scalar code. The
    /// image is the same either way (tested); this is a test and benchmark switch.
    bool simd = true;
};

/// Throws Error{Usage} (step, sizes, thresholds) or Error{LimitExceeded} (image size).
void validate(const RenderSettings& s);
/// The step as text: the millimetres (std::to_string) or the step mode's name.
std::string step_label(const RenderSettings& s);

/// Linear, premultiplied RGBA float, row-major, top row first: pixel (x, y) at 4·(y·width + x).
struct RenderResult {
    int width = 0, height = 0;
    std::vector<float> rgba;
    std::int64_t samples = 0;      ///< samples reconstructed (all rays)
    std::int64_t rays_hit = 0;     ///< rays whose clipped segment is non-empty
    double seconds = 0.0;          ///< wall time of the ray casting alone
    double prepare_seconds = 0.0;  ///< macro cells / pre-classification built for this call
    /// Pre-integrated classification: the table's size (0 otherwise) and the time spent building
    /// it for this call (0 when it was cached from an earlier call with the same TF).
    std::size_t preint_table_bytes = 0;
    double preint_build_seconds = 0.0;
    int threads = 1;
    /// Whether the AVX2 kernels (8-lane packets and vector steps) were enabled for this render:
    /// the CPU has AVX2, RenderSettings::simd asks for them and the volume allows them. Lets a
    /// SIMD-versus-scalar test say which path ran instead of comparing scalar with scalar.
    bool simd = false;
    /// Whether rays went in 8-lane packets (the int16 packet kernels); false when each ray was
    /// its own (vector steps along one ray, or scalar).
    bool packets = false;
    /// Things the caller should tell the user (e.g. a TF too wide for a fine lookup table).
    std::vector<std::string> warnings;
};

/// One reconstructed sample along a ray (test and tool hook, not a hot path).
struct TracedSample {
    double t;                     ///< LPS mm from the ray origin
    std::array<double, 3> index;  ///< continuous index position
    double value;                 ///< reconstructed HU (post-classification field)
    double dt;                    ///< segment length the sample stands for (mm)
};

/// A volume prepared for rendering: non-finite float voxels replaced (NaN and -Inf by the
/// lowest finite value, +Inf by the highest), macro-cell min/max built on first use, the
/// pre-classified RGBA8 copy cached per transfer function. Not thread-safe across calls;
/// each render() is internally parallel. Keeps a reference to `volume` unless it had to copy.
class Renderer {
public:
    explicit Renderer(const core::Volume& volume);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    RenderResult render(const Camera& camera, const window::TransferFunction& tf,
                        const RenderSettings& settings);
    /// The samples the chosen sampler reconstructs along one LPS ray (unit direction); effects
    /// other than clip and jitter are ignored.
    std::vector<TracedSample> trace(const core::Ray& ray, const RenderSettings& settings) const;

    std::int64_t nonfinite_replaced() const noexcept;
    /// Bytes held besides the caller's volume (sanitised copy, macro cells, RGBA8 copy).
    std::size_t extra_bytes() const noexcept;

    struct State;

private:
    std::unique_ptr<State> m_state;
};

}  // namespace planecast::render
