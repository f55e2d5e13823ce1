// SPDX-License-Identifier: Apache-2.0 — libs/window/src/presets.cpp: the built-in window table
// (presets.md §1) and the user-preset JSON reader.
#include <algorithm>
#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include <planecast/core/error.hpp>
#include <planecast/window/presets.hpp>

namespace planecast::window {

const std::vector<WindowPreset>& builtin_window_presets() {
    // Values and sources: shared/presets.md §1; restated with citations in docs/window.md
    static const std::vector<WindowPreset> kTable = {
        {"brain", "head", 80, 40, "Radiopaedia \"Windowing (CT)\"; OHIF and dwv defaults"},
        {"subdural", "head", 200, 75, "Radiopaedia (range W 130-300, L 50-100)"},
        {"stroke", "head", 8, 32, "Lev et al., Radiology 1999;213(1):150-5"},
        {"stroke-wide", "head", 40, 40, "Turner & Holdsworth, BJR 2011;84:1061"},
        {"temporal-bone", "head", 2800, 600, "Radiopaedia (alternative W 4000, L 700)"},
        {"head-soft-tissue", "head", 380, 40, "Radiopaedia (range W 350-400, L 20-60)"},
        {"bone", "any", 1800, 400, "Radiopaedia (spine bone)"},
        {"lung", "chest", 1500, -600, "Radiopaedia; OHIF"},
        {"mediastinum", "chest", 350, 50, "Radiopaedia"},
        {"cardiac", "heart", 600, 170, "CTA window as commonly quoted (W 600, L 170)"},
        {"coronary-cta", "heart", 700, 200,
         "common OHIF deployment value; no formal standard exists"},
        {"soft-tissue", "abdomen", 400, 50, "Radiopaedia"},
        {"liver", "abdomen", 150, 30, "Radiopaedia"},
    };
    return kTable;
}

WindowPresets::WindowPresets() : m_presets(builtin_window_presets()) {}

void WindowPresets::add_json(std::string_view text, std::string_view source) {
    using Json = nlohmann::json;
    const std::string src(source);
    Json j;
    try {
        j = Json::parse(text);
    } catch (const Json::exception& e) {  // parse_error, or out_of_range for 1e400
        throw Error(Errc::BadInput, src + ": not valid JSON: " + e.what());
    }
    if (!j.is_object() || !j.contains("presets"))
        throw Error(Errc::BadInput, src + ": missing key \"presets\"");
    const Json& list = j["presets"];
    if (!list.is_array())
        throw Error(Errc::BadInput, src + ": \"presets\" must be an array of objects");

    // Validate every entry before changing anything
    std::vector<WindowPreset> incoming;
    for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string where = src + ": presets[" + std::to_string(i) + "]";
        const Json& e = list[i];
        if (!e.is_object()) throw Error(Errc::BadInput, where + ": must be an object");
        for (const char* key : {"name", "width", "level"})
            if (!e.contains(key))
                throw Error(Errc::BadInput, where + ": missing key \"" + key + "\"");
        for (const auto& [key, value] : e.items())
            if (key != "name" && key != "width" && key != "level" && key != "group" &&
                key != "source")
                throw Error(Errc::BadInput, where + ": unknown key \"" + key + "\"");
        WindowPreset p;
        if (!e["name"].is_string() || e["name"].get<std::string>().empty())
            throw Error(Errc::BadInput, where + ": \"name\" must be a non-empty string");
        p.name = e["name"].get<std::string>();
        if (!e["width"].is_number() || !e["level"].is_number())
            throw Error(Errc::BadInput,
                        where + " (" + p.name + "): \"width\" and \"level\" " + "must be numbers");
        p.width = e["width"].get<double>();
        p.level = e["level"].get<double>();
        if (!(p.width > 0.0) || !std::isfinite(p.width) || !std::isfinite(p.level))
            throw Error(Errc::BadInput, where + " (" + p.name + "): \"width\" must be > 0 and " +
                                            "both values finite");
        for (const char* key : {"group", "source"})
            if (e.contains(key) && !e[key].is_string())
                throw Error(Errc::BadInput, where + ": \"" + key + "\" must be a string");
        p.group = e.contains("group") ? e["group"].get<std::string>() : "user";
        p.source = e.contains("source") ? e["source"].get<std::string>() : src;
        incoming.push_back(std::move(p));
    }
    for (auto& p : incoming) {
        const auto it = std::find_if(m_presets.begin(), m_presets.end(),
                                     [&](const WindowPreset& q) { return q.name == p.name; });
        if (it != m_presets.end())
            *it = std::move(p);
        else
            m_presets.push_back(std::move(p));
    }
}

std::optional<WindowPreset> WindowPresets::find(std::string_view name) const {
    for (const auto& p : m_presets)
        if (p.name == name) return p;
    return std::nullopt;
}

const WindowPreset& WindowPresets::get(std::string_view name) const {
    for (const auto& p : m_presets)
        if (p.name == name) return p;
    throw Error(Errc::Usage,
                "unknown window preset \"" + std::string(name) + "\" (valid: " + names() + ")");
}

std::string WindowPresets::names() const {
    std::string out;
    for (const auto& p : m_presets) {
        if (!out.empty()) out += ", ";
        out += p.name;
    }
    return out;
}

}  // namespace planecast::window
