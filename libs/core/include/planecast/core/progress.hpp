// SPDX-License-Identifier: Apache-2.0 — planecast/core/progress.hpp: progress on long work, on
// stderr, only when stderr is a terminal (quiet in pipes, logs and CI).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace planecast::core {

/// Thread-safe counter that redraws one stderr line at most ten times a second.
class Progress {
public:
    Progress(std::string label, std::int64_t total);
    ~Progress();
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;

    void advance(std::int64_t n = 1) noexcept;
    /// Whether progress is drawn at all (stderr is a TTY and PLANECAST_QUIET is unset).
    static bool enabled() noexcept;

private:
    void draw(std::int64_t done) noexcept;

    std::string m_label;
    std::int64_t m_total;
    std::atomic<std::int64_t> m_done{0};
    bool m_enabled;
    std::mutex m_draw_mutex;
    std::chrono::steady_clock::time_point m_last_draw;
};

}  // namespace planecast::core
