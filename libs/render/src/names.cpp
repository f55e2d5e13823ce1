// SPDX-License-Identifier: Apache-2.0 — libs/render/src/names.cpp: the names of the render
// settings' enums (parse_*/to_string) and validate().
#include <cmath>
#include <string>

#include <planecast/core/error.hpp>
#include <planecast/render/render.hpp>

namespace planecast::render {

// ---- names --------------------------------------------------------------------------------

std::optional<SamplerKind> parse_sampler(std::string_view s) noexcept {
    if (s == "trilinear") return SamplerKind::Trilinear;
    if (s == "plane") return SamplerKind::Plane;
    if (s == "tricubic") return SamplerKind::Tricubic;
    return std::nullopt;
}
std::optional<PlaneInterp> parse_plane_interp(std::string_view s) noexcept {
    if (s == "bilinear") return PlaneInterp::Bilinear;
    if (s == "paper") return PlaneInterp::Paper;
    return std::nullopt;
}
std::optional<PlaneFamily> parse_plane_family(std::string_view s) noexcept {
    if (s == "most") return PlaneFamily::Most;
    if (s == "fewest") return PlaneFamily::Fewest;
    if (s == "x") return PlaneFamily::X;
    if (s == "y") return PlaneFamily::Y;
    if (s == "z") return PlaneFamily::Z;
    return std::nullopt;
}
std::optional<Classification> parse_classification(std::string_view s) noexcept {
    if (s == "post") return Classification::Post;
    if (s == "pre") return Classification::Pre;
    if (s == "preintegrated") return Classification::Preintegrated;
    return std::nullopt;
}
std::optional<Mode> parse_mode(std::string_view s) noexcept {
    if (s == "composite") return Mode::Composite;
    if (s == "mip") return Mode::Mip;
    if (s == "minip") return Mode::Minip;
    if (s == "average") return Mode::Average;
    return std::nullopt;
}
std::optional<StepMode> parse_step_mode(std::string_view s) noexcept {
    if (s == "mm") return StepMode::Millimetres;
    if (s == "crossings") return StepMode::Crossings;
    if (s == "knots") return StepMode::Knots;
    return std::nullopt;
}
const char* to_string(SamplerKind v) noexcept {
    constexpr const char* n[] = {"trilinear", "plane", "tricubic"};
    return n[static_cast<int>(v)];
}
const char* to_string(PlaneInterp v) noexcept {
    return v == PlaneInterp::Bilinear ? "bilinear" : "paper";
}
const char* to_string(PlaneFamily v) noexcept {
    constexpr const char* n[] = {"most", "fewest", "x", "y", "z"};
    return n[static_cast<int>(v)];
}
const char* to_string(Classification v) noexcept {
    constexpr const char* n[] = {"post", "pre", "preintegrated"};
    return n[static_cast<int>(v)];
}
const char* to_string(Mode v) noexcept {
    constexpr const char* n[] = {"composite", "mip", "minip", "average"};
    return n[static_cast<int>(v)];
}

const char* to_string(StepMode v) noexcept {
    constexpr const char* n[] = {"mm", "crossings", "knots"};
    return n[static_cast<int>(v)];
}
std::string step_label(const RenderSettings& s) {
    return s.step_mode == StepMode::Millimetres ? std::to_string(s.step_mm)
                                                : to_string(s.step_mode);
}

void validate(const RenderSettings& s) {
    if (s.width < 1 || s.height < 1) throw Error(Errc::Usage, "image size must be at least 1x1");
    if (s.width > kMaxImageSide || s.height > kMaxImageSide ||
        static_cast<std::int64_t>(s.width) * s.height > kMaxImagePixels)
        throw Error(Errc::LimitExceeded, "image " + std::to_string(s.width) + "x" +
                                             std::to_string(s.height) +
                                             " exceeds the limit (16384 per side, 2^28 pixels)");
    const bool step_knots = s.step_mode == StepMode::Knots;
    const bool step_crossings = s.step_mode == StepMode::Crossings;
    if (step_knots && s.sampler != SamplerKind::Plane)
        throw Error(Errc::Usage, "step \"knots\" needs the plane sampler");
    // Composite over knots is the exact integral of the piecewise-linear reconstruction: only
    // pre-integrated segments give it (a post-classified point per knot would not)
    if (step_knots && s.mode == Mode::Composite &&
        s.classification != Classification::Preintegrated)
        throw Error(Errc::Usage,
                    "step \"knots\" composites pre-integrated segments: it needs classification "
                    "\"preintegrated\" (or mode mip, minip, average)");
    if (step_crossings && s.mode == Mode::Composite &&
        s.classification == Classification::Preintegrated)
        throw Error(Errc::Usage,
                    "classification \"preintegrated\" with the plane sampler takes step \"knots\" "
                    "(segments knot to knot) or a step in mm, not \"crossings\"");
    if (!step_crossings && !step_knots && !(s.step_mm >= 1e-4 && std::isfinite(s.step_mm)))
        throw Error(Errc::Usage,
                    "step must be a finite number >= 0.0001 mm, got " + std::to_string(s.step_mm));
    if (!(s.plane_stride >= 1 && s.plane_stride <= kMaxPlaneStride))
        throw Error(Errc::Usage, "plane_stride must be in 1 .. " + std::to_string(kMaxPlaneStride) +
                                     ", got " + std::to_string(s.plane_stride));
    if (step_crossings && s.sampler != SamplerKind::Plane)
        throw Error(Errc::Usage, "step \"crossings\" needs the plane sampler");
    if (s.effects.early_termination &&
        !(*s.effects.early_termination > 0.0 && *s.effects.early_termination <= 1.0))
        throw Error(Errc::Usage, "early_termination threshold must be in (0, 1]");
    if (s.threads < 0) throw Error(Errc::Usage, "threads must be >= 0");
    for (double b : s.background)
        if (!(b >= 0.0 && b <= 1.0)) throw Error(Errc::Usage, "background must be in [0, 1]");
    for (const ClipPlane& p : s.effects.clip_planes)
        if (!(core::norm(p.normal) > 0.0))
            throw Error(Errc::Usage, "clip plane normal must be non-zero");
}

}  // namespace planecast::render
