// SPDX-License-Identifier: Apache-2.0 — net/src/uid.cpp: the UID grammar, peers and the only
// function that turns UIDs into paths.
#include <cctype>
#include <charconv>

#include <planecast/core/error.hpp>
#include <planecast/net/net.hpp>

namespace planecast::net {

bool valid_uid(std::string_view uid) noexcept {
    if (uid.empty() || uid.size() > 64) return false;
    std::size_t start = 0;
    while (true) {
        const std::size_t dot = uid.find('.', start);
        const std::string_view part =
            uid.substr(start, dot == std::string_view::npos ? std::string_view::npos : dot - start);
        if (part.empty()) return false;
        if (part.size() > 1 && part[0] == '0') return false;
        for (const char c : part)
            if (c < '0' || c > '9') return false;
        if (dot == std::string_view::npos) return true;
        start = dot + 1;
    }
}

Peer parse_peer(const std::string& text) {
    const auto at = text.find('@');
    const auto colon = text.rfind(':');
    const auto bad = [&](const char* why) {
        return Error(Errc::Usage, "\"" + text + "\": " + why + " (expected AET@HOST:PORT)");
    };
    if (at == std::string::npos || colon == std::string::npos || colon < at) throw bad("malformed");
    Peer p;
    p.aet = text.substr(0, at);
    p.host = text.substr(at + 1, colon - at - 1);
    const std::string port = text.substr(colon + 1);
    if (p.aet.empty() || p.aet.size() > 16) throw bad("AE title must have 1 to 16 characters");
    for (const char c : p.aet)
        if (c == '\\' || std::iscntrl(static_cast<unsigned char>(c)))
            throw bad("AE title has a forbidden character");
    if (p.host.empty()) throw bad("no host");
    const auto [ptr, ec] = std::from_chars(port.data(), port.data() + port.size(), p.port);
    if (ec != std::errc{} || ptr != port.data() + port.size() || p.port < 1 || p.port > 65535)
        throw bad("port must be 1 to 65535");
    return p;
}

std::filesystem::path instance_path(const std::filesystem::path& root, const std::string& study,
                                    const std::string& series, const std::string& sop) {
    for (const auto* uid : {&study, &series, &sop})
        if (!valid_uid(*uid))
            throw Error(Errc::BadDicom, "UID \"" + uid->substr(0, 80) +
                                            "\" fails the UID grammar; not used as a path");
    return root / study / series / (sop + ".dcm");
}

}  // namespace planecast::net
