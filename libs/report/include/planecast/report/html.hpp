// SPDX-License-Identifier: Apache-2.0 — planecast/report/html.hpp: the small, dependency-free
// pieces the HTML report is built from (escaping, base64 data URIs, the pseudonymous key).
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace planecast::report {

/// Escapes & < > " ' for text and attribute values.
std::string escape_html(std::string_view text);
/// Standard base64 (RFC 4648 §4) with '=' padding, no line breaks.
std::string base64_encode(std::span<const std::uint8_t> bytes);
/// "data:MIME;base64,..." of `bytes`.
std::string data_uri(std::string_view mime, std::span<const std::uint8_t> bytes);
/// "PC-" + 12 hex digits of a 64-bit FNV-1a hash of the StudyInstanceUID: stable per study,
/// reveals neither the UID nor any patient attribute.
std::string pseudonym_key(std::string_view study_uid);
/// The whole file; Error{InputMissing} naming it when it cannot be read.
std::vector<std::uint8_t> read_bytes(const std::filesystem::path& file);

}  // namespace planecast::report
