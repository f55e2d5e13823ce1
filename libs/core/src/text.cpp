// SPDX-License-Identifier: Apache-2.0 — libs/core/src/text.cpp
#include <cstdio>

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

}  // namespace planecast::core
