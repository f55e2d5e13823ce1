// SPDX-License-Identifier: Apache-2.0 — planecast/core/check.hpp: invariant checks (STYLE §3.5).
// PLANECAST_CHECK is always on (setup, argument validation); PLANECAST_DCHECK is debug-only and
// the only check allowed in a per-sample loop.
#pragma once

namespace planecast::detail {
[[noreturn]] void check_failed(const char* condition, const char* file, int line);
}  // namespace planecast::detail

#define PLANECAST_CHECK(cond) \
    ((cond) ? static_cast<void>(0) : ::planecast::detail::check_failed(#cond, __FILE__, __LINE__))

#ifdef NDEBUG
#define PLANECAST_DCHECK(cond) static_cast<void>(0)
#else
#define PLANECAST_DCHECK(cond) PLANECAST_CHECK(cond)
#endif
