// SPDX-License-Identifier: Apache-2.0 — planecast/bench/speedup.hpp: equal-error speed-up, the
// honest form of the paper's claim: time each sampler needs to reach the same error.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace planecast::bench {

/// One measured point of an error-against-time curve.
struct CurvePoint {
    CurvePoint() = default;
    CurvePoint(double s, double e, std::string at = {})
        : seconds(s), error(e), step(std::move(at)) {}
    double seconds = 0.0;  ///< render time (median), > 0
    double error = 0.0;    ///< an error metric (RMSE or max), >= 0
    std::string step;      ///< what the point is ("0.3", "knots"), for the tables; may be empty
};

/// The points of one configuration (e.g. "plane/most/post") in sweep order, coarse step first;
/// a single point (the crossings mode) is a curve of one point.
struct Curve {
    std::string label;
    std::vector<CurvePoint> points;
};

/// The fastest way a group of curves reaches an error level.
struct TimeAtError {
    double seconds = 0.0;
    std::string label;  ///< the curve that gets there first
    /// Where on that curve: the point's step ("0.15") when a measured point is fastest, or
    /// "0.3-0.15" when the time is interpolated between two consecutive points
    std::string at;
};

/// Fastest time at which any curve reaches error <= `error`: a measured point at or below it,
/// or a crossing between consecutive points of one curve, interpolated linearly in
/// (log error, log time). nullopt when no curve reaches the level. Errors are clamped to 1e-12.
std::optional<TimeAtError> time_at_error(std::span<const Curve> group, double error);

/// One row of the equal-error table.
struct SpeedupRow {
    double error = 0.0;
    TimeAtError trilinear;
    TimeAtError plane;
    double speedup = 0.0;  ///< trilinear.seconds / plane.seconds (> 1: plane is faster)
};

/// Error levels both groups reach: `levels` values log-spaced over [max of the two minimum
/// errors, min of the two maximum errors]; empty when the ranges do not overlap.
std::vector<double> common_error_levels(std::span<const Curve> a, std::span<const Curve> b,
                                        int levels);

/// The equal-error table at the given levels (levels a group cannot reach are skipped).
std::vector<SpeedupRow> equal_error_speedup(std::span<const Curve> trilinear,
                                            std::span<const Curve> plane,
                                            std::span<const double> levels);

}  // namespace planecast::bench
