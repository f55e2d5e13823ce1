// SPDX-License-Identifier: Apache-2.0 — libs/phantom/src/time_curves.cpp: the gamma-variate bolus
// curve of 4-D perfusion phantoms (issue 31).
#include <cmath>

#include <planecast/phantom/time_curves.hpp>

namespace planecast::phantom {

double GammaVariate::operator()(double t_s) const noexcept {
    const double u = t_s - arrival_s;
    if (!(u > 0.0) || !(alpha > 0.0) || !(beta > 0.0)) return 0.0;
    const double x = u / (alpha * beta);
    return peak_hu * std::pow(x, alpha) * std::exp(alpha * (1.0 - x));
}

}  // namespace planecast::phantom
