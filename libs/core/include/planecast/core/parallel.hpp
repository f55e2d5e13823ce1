// SPDX-License-Identifier: Apache-2.0 — planecast/core/parallel.hpp: a minimal deterministic
// parallel-for over an index range on std::thread (no third-party scheduler).
#pragma once

#include <cstdint>
#include <functional>

namespace planecast::core {

/// Number of hardware threads (at least 1); overridden by the PLANECAST_THREADS variable.
int default_thread_count() noexcept;

/// Calls body(i) for i in [0, count) on `threads` threads (0 = default), items handed out
/// dynamically. Results must not depend on which thread runs which item. The first exception
/// thrown by any body is rethrown after all threads join.
void parallel_for(std::int64_t count, int threads, const std::function<void(std::int64_t)>& body);

}  // namespace planecast::core
