// SPDX-License-Identifier: Apache-2.0 — planecast/core/printf.hpp: printf onto the end of a
// std::string (an app's text output built by its library, byte for byte as printf would print it).
#pragma once

#include <cstdarg>
#include <cstdio>
#include <string>

namespace planecast::core {

/// Appends the printf-formatted text to `s`.
[[gnu::format(printf, 2, 3)]] inline void appendf(std::string& s, const char* format, ...) {
    std::va_list a, b;
    va_start(a, format);
    va_copy(b, a);
    const int n = std::vsnprintf(nullptr, 0, format, a);
    va_end(a);
    if (n > 0) {
        const std::size_t at = s.size();
        s.resize(at + static_cast<std::size_t>(n) + 1);
        std::vsnprintf(s.data() + at, static_cast<std::size_t>(n) + 1, format, b);
        s.pop_back();
    }
    va_end(b);
}

}  // namespace planecast::core
