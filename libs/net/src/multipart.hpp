// SPDX-License-Identifier: Apache-2.0 — net/src/multipart.hpp: the streaming multipart/related
// parser of WADO-RS answers (RFC 2046 section 5.1), internal to libs/net (dicomweb.cpp) and its
// tests: feed() the bytes as they arrive in chunks of any size; on_part() gets each body part as
// soon as the delimiter after it (and that delimiter line's transport padding) has arrived.
#pragma once

#include <algorithm>
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <utility>

namespace planecast::net::detail {

/// Streaming multipart/related parser: feed() bytes, on_part() per body part; complete() once
/// the closing delimiter (--boundary--) has arrived.
class Multipart {
public:
    std::function<void(std::string_view)> on_part;
    void set_boundary(std::string b) { m_delim = "--" + std::move(b); }
    bool has_boundary() const { return !m_delim.empty(); }
    void feed(const char* data, std::size_t n) {
        m_buf.append(data, n);
        for (;;) {
            if (m_done) {
                m_buf.clear();
                return;
            }
            if (!m_started) {  // preamble, then the first delimiter line
                const auto p = m_buf.find(m_delim);
                if (p == std::string::npos) return;
                const auto eol = m_buf.find("\r\n", p);
                if (eol == std::string::npos) return;
                m_buf.erase(0, eol + 2);
                m_started = true;
            }
            if (m_buf.size() < 2) return;
            // A part without headers starts with its blank line.
            std::size_t start = 2;
            if (m_buf.compare(0, 2, "\r\n") != 0) {
                const std::size_t blank = m_buf.find("\r\n\r\n");
                if (blank == std::string::npos) return;
                start = blank + 4;
            }
            // Only the bytes not searched before (less a delimiter's length, which may straddle
            // two chunks): linear in the part's size, whatever the chunk size
            const std::string crlf_delim = "\r\n" + m_delim;
            const auto next = m_buf.find(crlf_delim, std::max(start - 2, m_from));
            if (next == std::string::npos) {
                if (m_buf.size() >= crlf_delim.size())
                    m_from = std::max(m_from, m_buf.size() - crlf_delim.size() + 1);
                return;
            }
            const auto after = next + 2 + m_delim.size();
            if (m_buf.size() < after + 2) return;  // need "--" or CRLF after the delimiter
            const bool last = m_buf.compare(after, 2, "--") == 0;
            const auto eol = last ? after : m_buf.find("\r\n", after);
            if (eol == std::string::npos) return;  // transport padding not complete yet
            on_part(std::string_view(m_buf).substr(start, next > start ? next - start : 0));
            ++m_parts;
            if (last) {
                m_done = true;
                continue;
            }
            m_buf.erase(0, eol + 2);
            m_from = 0;
        }
    }
    bool complete() const { return m_done; }
    int parts() const { return m_parts; }

private:
    std::string m_delim, m_buf;
    std::size_t m_from = 0;  // the next delimiter search starts here (bytes before: searched)
    bool m_started = false, m_done = false;
    int m_parts = 0;
};

/// boundary= of a Content-Type value, unquoted; empty when absent.
inline std::string boundary_of(const std::string& content_type) {
    const auto p = content_type.find("boundary=");
    if (p == std::string::npos) return {};
    std::string b = content_type.substr(p + 9);
    if (!b.empty() && b[0] == '"') {
        const auto q = b.find('"', 1);
        return b.substr(1, q == std::string::npos ? std::string::npos : q - 1);
    }
    const auto end = b.find_first_of("; \r\n");
    return b.substr(0, end);
}

}  // namespace planecast::net::detail
