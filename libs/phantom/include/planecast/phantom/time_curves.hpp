// SPDX-License-Identifier: Apache-2.0 — planecast/phantom/time_curves.hpp: contrast arrival in
// time for 4-D phantoms (issue 31): the gamma-variate bolus curve of CT perfusion.
#pragma once

namespace planecast::phantom {

/// A gamma-variate enhancement curve (Thompson 1964; the standard bolus model of CT perfusion):
/// 0 before `arrival_s`, then peak_hu · (u/(α·β))^α · e^(α − u/β) with u = t − arrival_s, whose
/// maximum `peak_hu` is reached at u = α·β.
struct GammaVariate {
    double arrival_s = 0.0;
    double alpha = 3.0;
    double beta = 1.5;  ///< s
    double peak_hu = 300.0;

    /// Enhancement (HU above baseline) at time `t_s`.
    double operator()(double t_s) const noexcept;
    /// Time of the peak, s.
    double peak_time_s() const noexcept { return arrival_s + alpha * beta; }
};

}  // namespace planecast::phantom
