// SPDX-License-Identifier: Apache-2.0 — libs/core/src/text.cpp
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <planecast/core/error.hpp>
#include <planecast/core/text.hpp>

namespace planecast::core {

std::string short_number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

// Built by append: GCC 12 warns falsely (-Wrestrict) on chains of std::string operator+
std::string value_range(double lo, double hi) {
    std::string s = short_number(lo);
    if (hi != lo) s.append(" to ").append(short_number(hi));
    return s;
}

std::optional<double> parse_positive(const std::string& text) {
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || end == text.c_str() || *end != '\0' || !std::isfinite(v) || !(v > 0.0))
        return std::nullopt;
    return v;
}

std::vector<double> check_positive(const std::string& flag, const std::vector<double>& values,
                                   const std::string& what) {
    for (double v : values)
        if (!std::isfinite(v) || !(v > 0.0))
            throw Error(Errc::Usage, flag + ": \"" + std::to_string(v) + "\" is not " + what);
    return values;
}

}  // namespace planecast::core
