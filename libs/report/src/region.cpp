// SPDX-License-Identifier: Apache-2.0 — libs/report/src/region.cpp: head or heart from the
// series' own tags, and which tag decided.
#include <algorithm>
#include <array>
#include <cctype>

#include <planecast/report/report.hpp>

namespace planecast::report {
namespace {

std::string upper(std::string_view s) {
    std::string out(s);
    for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    return out;
}

// Keywords as scanners and PS3.16 CID 4031 spell them (BodyPartExamined: HEAD, BRAIN, HEART,
// CHEST, ...); descriptions and protocols use the same words or common abbreviations.
constexpr std::array<std::string_view, 12> kHead{"HEAD",  "BRAIN", "SKULL",   "CRANI",
                                                 "NEURO", "CEREB", "CT KOPF", "KOPF",
                                                 "SINUS", "ORBIT", "STROKE",  "TEMPORAL"};
constexpr std::array<std::string_view, 11> kHeart{"HEART",  "CARD",   "CORON", "CHEST",
                                                  "THORAX", "THORAC", "LUNG",  "CALCIUM",
                                                  "AORT",   "PULMON", "CTA"};

bool has_any(const std::string& text, auto words) {
    return std::any_of(words.begin(), words.end(),
                       [&](std::string_view w) { return text.find(w) != std::string::npos; });
}

}  // namespace

std::optional<Region> parse_region(std::string_view name) noexcept {
    if (name == "auto") return Region::Auto;
    if (name == "head") return Region::Head;
    if (name == "heart") return Region::Heart;
    return std::nullopt;
}

const char* to_string(Region r) noexcept {
    switch (r) {
        case Region::Auto:
            return "auto";
        case Region::Head:
            return "head";
        case Region::Heart:
            return "heart";
    }
    return "?";
}

RegionDecision decide_region(const RegionTags& tags) {
    const std::array<std::pair<const char*, const std::string*>, 4> order{{
        {"BodyPartExamined", &tags.body_part},
        {"SeriesDescription", &tags.series_description},
        {"StudyDescription", &tags.study_description},
        {"ProtocolName", &tags.protocol_name},
    }};
    // The first tag that names head or heart/chest anatomy decides
    bool any_value = false;
    for (const auto& [tag, value] : order) {
        if (value->empty()) continue;
        any_value = true;
        const std::string u = upper(*value);
        const bool head = has_any(u, kHead), heart = has_any(u, kHeart);
        if (head == heart) continue;  // neither, or both (e.g. "HEAD AND CHEST"): next tag
        RegionDecision d;
        d.region = head ? Region::Head : Region::Heart;
        d.tag = tag;
        d.value = *value;
        d.explanation = std::string(tag) + " \"" + *value + "\" names " +
                        (head ? "head" : "heart/chest") + " anatomy, so the " +
                        (head ? "head" : "heart") + " presets are used.";
        return d;
    }
    RegionDecision d;
    if (any_value) {
        d.region = Region::Heart;
        d.explanation =
            "No tag names head or heart/chest anatomy (BodyPartExamined \"" + tags.body_part +
            "\"); a body CT is shown with the heart/chest presets. Use --region head to override.";
    } else {
        d.region = Region::Head;
        d.explanation =
            "BodyPartExamined, SeriesDescription, StudyDescription and ProtocolName are all "
            "empty; the head presets are used. Use --region heart to override.";
    }
    return d;
}

}  // namespace planecast::report
