// SPDX-License-Identifier: Apache-2.0 — libs/dicom/src/text_utf8.cpp: DICOM text to UTF-8 through
// DCMTK's DcmSpecificCharacterSet (iconv in Debian's build), with a visible fallback.
#include "text_utf8.hpp"

#include <algorithm>

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcspchrs.h>

namespace planecast::dicom::detail {
namespace {

// Length of the valid UTF-8 sequence at s[i] (RFC 3629: no overlongs, no surrogates), or 0.
std::size_t utf8_length(std::string_view s, std::size_t i) {
    const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
    const unsigned char c = b(i);
    if (c < 0x80) return 1;
    std::size_t n = 0;
    unsigned char lo = 0x80, hi = 0xBF;
    if (c >= 0xC2 && c <= 0xDF)
        n = 2;
    else if (c >= 0xE0 && c <= 0xEF) {
        n = 3;
        if (c == 0xE0) lo = 0xA0;
        if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
        n = 4;
        if (c == 0xF0) lo = 0x90;
        if (c == 0xF4) hi = 0x8F;
    } else
        return 0;
    if (i + n > s.size()) return 0;
    if (b(i + 1) < lo || b(i + 1) > hi) return 0;
    for (std::size_t k = 2; k < n; ++k)
        if (b(i + k) < 0x80 || b(i + k) > 0xBF) return 0;
    return n;
}

// Printable ASCII kept, ISO 2022 escape sequences dropped, everything else (bytes ≥ 0x80,
// controls, text after a multi-byte designation such as ESC $ B) one U+FFFD per run.
std::string visible_fallback(std::string_view s) {
    std::string out;
    bool multibyte = false, in_run = false;
    for (std::size_t i = 0; i < s.size(); ++i) {
        const auto c = static_cast<unsigned char>(s[i]);
        if (c == 0x1B) {  // ESC, intermediates 0x20–0x2F, final 0x30–0x7E
            std::size_t j = i + 1;
            while (j < s.size() && s[j] >= 0x20 && s[j] <= 0x2F) ++j;
            if (i + 1 < s.size()) multibyte = s[i + 1] == '$';
            i = std::min(j, s.size() - 1);
            continue;
        }
        const bool plain = !multibyte && c >= 0x20 && c < 0x7F;
        if (plain) {
            out += static_cast<char>(c);
            in_run = false;
        } else if (!in_run) {
            out += kReplacement;
            in_run = true;
        }
    }
    return out;
}

bool ascii(std::string_view s) {
    return std::all_of(s.begin(), s.end(),
                       [](char c) { return static_cast<unsigned char>(c) < 0x80; });
}

}  // namespace

std::string valid_utf8(std::string_view s, bool* changed) {
    std::string out;
    out.reserve(s.size());
    bool any = false;
    for (std::size_t i = 0; i < s.size();) {
        const auto c = static_cast<unsigned char>(s[i]);
        const std::size_t n = utf8_length(s, i);
        if (n == 0 || (c < 0x20 && c != '\t') || c == 0x7F) {
            out += kReplacement;
            any = true;
            ++i;
            continue;
        }
        out.append(s.substr(i, n));
        i += n;
    }
    if (changed) *changed = any;
    return out;
}

struct TextToUtf8::Impl {
    DcmSpecificCharacterSet converter;
    bool ready = false;
    std::string why;
};

TextToUtf8::TextToUtf8(std::string specific_character_set)
    : m_impl(std::make_unique<Impl>()), m_charset(std::move(specific_character_set)) {
    while (!m_charset.empty() && (m_charset.back() == ' ' || m_charset.back() == '\0'))
        m_charset.pop_back();
    if (m_charset.empty() || m_charset == "ISO_IR 192") return;  // checked, not converted
    const OFCondition c = m_impl->converter.selectCharacterSet(m_charset.c_str(), "ISO_IR 192");
    m_impl->ready = c.good();
    if (!m_impl->ready) m_impl->why = c.text();
}

TextToUtf8::~TextToUtf8() = default;

std::string TextToUtf8::operator()(const std::string& raw) {
    if (ascii(raw) && raw.find('\x1B') == std::string::npos) return raw;
    std::string out;
    if (m_charset.empty() || m_charset == "ISO_IR 192") {
        bool changed = false;
        out = valid_utf8(raw, &changed);
        if (changed && m_problem.empty())
            m_problem = m_charset.empty()
                            ? "text with non-ASCII bytes but no SpecificCharacterSet: those bytes "
                              "are shown as U+FFFD"
                            : "text declared ISO_IR 192 (UTF-8) is not valid UTF-8: invalid bytes "
                              "are shown as U+FFFD";
    } else if (m_impl->ready) {
        OFString converted;
        const OFCondition c =
            m_impl->converter.convertString(OFString(raw.data(), raw.size()), converted);
        if (c.good()) {
            out = valid_utf8(std::string(converted.c_str(), converted.length()));
        } else {
            out = visible_fallback(raw);
            if (m_problem.empty())
                m_problem = "text in SpecificCharacterSet '" + m_charset +
                            "' could not be converted to UTF-8 (" + valid_utf8(c.text()) +
                            "): shown with U+FFFD";
        }
    } else {
        out = visible_fallback(raw);
        if (m_problem.empty())
            m_problem = "SpecificCharacterSet '" + valid_utf8(m_charset) +
                        "' is not supported by the character set conversion (" +
                        valid_utf8(m_impl->why) + "): its text is shown with U+FFFD";
    }
    if (!ascii(out)) m_non_ascii = true;
    return out;
}

}  // namespace planecast::dicom::detail
