// SPDX-License-Identifier: Apache-2.0 — terminal-only progress line.
#include <cstdio>
#include <cstdlib>

#include <unistd.h>

#include <planecast/core/progress.hpp>

namespace planecast::core {

bool Progress::enabled() noexcept {
    return ::isatty(STDERR_FILENO) == 1 && std::getenv("PLANECAST_QUIET") == nullptr;
}

Progress::Progress(std::string label, std::int64_t total)
    : m_label(std::move(label)), m_total(total), m_enabled(enabled()) {}

Progress::~Progress() {
    if (m_enabled) {
        draw(m_done.load());
        std::fputc('\n', stderr);
    }
}

void Progress::advance(std::int64_t n) noexcept {
    const std::int64_t done = m_done.fetch_add(n) + n;
    if (!m_enabled) return;
    const auto now = std::chrono::steady_clock::now();
    std::unique_lock lock(m_draw_mutex, std::try_to_lock);
    if (!lock.owns_lock() || now - m_last_draw < std::chrono::milliseconds(100)) return;
    m_last_draw = now;
    draw(done);
}

void Progress::draw(std::int64_t done) noexcept {
    const double pct =
        m_total > 0 ? 100.0 * static_cast<double>(done) / static_cast<double>(m_total) : 100.0;
    std::fprintf(stderr, "\r%s: %lld/%lld (%.0f%%)", m_label.c_str(), static_cast<long long>(done),
                 static_cast<long long>(m_total), pct);
    std::fflush(stderr);
}

}  // namespace planecast::core
