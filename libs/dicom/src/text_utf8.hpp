// SPDX-License-Identifier: Apache-2.0 — libs/dicom/src/text_utf8.hpp: DICOM text values to UTF-8
// per SpecificCharacterSet (DCMTK's DcmSpecificCharacterSet), visible replacement otherwise.
#pragma once

#include <memory>
#include <string>
#include <string_view>

namespace planecast::dicom::detail {

/// U+FFFD REPLACEMENT CHARACTER, what an unconvertible run of text becomes.
inline constexpr const char* kReplacement = "\xEF\xBF\xBD";

/// `s` with every byte sequence that is not valid UTF-8 (and every C0 control but tab) replaced
/// by one U+FFFD; `changed` (if given) says whether anything was replaced.
std::string valid_utf8(std::string_view s, bool* changed = nullptr);

/// Converts the text values of one dataset from its SpecificCharacterSet (0008,0005; empty =
/// the default repertoire) to UTF-8. A value that cannot be converted (character set unknown to
/// the conversion library, e.g. ISO 2022 IR 87 here, or bytes invalid in it) comes back with its
/// printable ASCII kept and every other run replaced by U+FFFD; problem() then says why.
class TextToUtf8 {
public:
    explicit TextToUtf8(std::string specific_character_set);
    ~TextToUtf8();
    TextToUtf8(const TextToUtf8&) = delete;
    TextToUtf8& operator=(const TextToUtf8&) = delete;

    std::string operator()(const std::string& raw);
    /// Empty, or one line: which character set and what could not be converted.
    const std::string& problem() const noexcept { return m_problem; }
    /// True when some converted value is not plain ASCII.
    bool non_ascii() const noexcept { return m_non_ascii; }

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
    std::string m_charset, m_problem;
    bool m_non_ascii = false;
};

}  // namespace planecast::dicom::detail
