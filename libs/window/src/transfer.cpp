// SPDX-License-Identifier: Apache-2.0 — libs/window/src/transfer.cpp: transfer-function
// evaluation, its lookup table, and the JSON and Slicer presets.xml parsers.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include <planecast/core/error.hpp>
#include <planecast/window/transfer.hpp>

namespace planecast::window {
namespace {

using Json = nlohmann::json;

// Index of the first node whose hu is > x; nodes are sorted by hu.
template <class Node>
std::size_t upper_node(const std::vector<Node>& nodes, double x) noexcept {
    return static_cast<std::size_t>(
        std::upper_bound(nodes.begin(), nodes.end(), x,
                         [](double v, const Node& n) { return v < n.hu; }) -
        nodes.begin());
}

// Piecewise-linear evaluation of one channel; end values hold outside the node range.
template <class Node, class Get>
double piecewise(const std::vector<Node>& nodes, double x, double empty, Get get) noexcept {
    if (nodes.empty()) return empty;
    if (!(x > nodes.front().hu)) return get(nodes.front());  // also NaN
    if (x >= nodes.back().hu) return get(nodes.back());
    const std::size_t j = upper_node(nodes, x);  // 1 <= j < size
    const Node& a = nodes[j - 1];
    const Node& b = nodes[j];
    const double span = b.hu - a.hu;
    if (span <= 0.0) return get(b);
    const double f = (x - a.hu) / span;
    return get(a) + f * (get(b) - get(a));
}

[[noreturn]] void bad(std::string_view source, const std::string& what) {
    throw Error(Errc::BadInput, std::string(source) + ": " + what);
}

// Sorts nodes by hu (stable, so equal-hu steps keep their order) and checks their values.
template <class Node>
void sort_and_check(std::vector<Node>& nodes, std::string_view source, const char* key) {
    std::stable_sort(nodes.begin(), nodes.end(),
                     [](const Node& a, const Node& b) { return a.hu < b.hu; });
    for (const Node& n : nodes)
        if (!std::isfinite(n.hu)) bad(source, std::string(key) + ": non-finite node position");
}

void check_unit(double v, std::string_view source, const std::string& key) {
    if (!(v >= 0.0 && v <= 1.0))
        bad(source, key + ": value " + std::to_string(v) + " not in [0, 1]");
}

// ---- JSON -------------------------------------------------------------------------------

const Json& require(const Json& obj, const char* key, std::string_view source) {
    const auto it = obj.find(key);
    if (it == obj.end()) bad(source, std::string("missing key \"") + key + "\"");
    return *it;
}

double number(const Json& v, std::string_view source, const std::string& key) {
    if (!v.is_number()) bad(source, "\"" + key + "\" must be a number");
    return v.get<double>();
}

std::vector<OpacityNode> json_opacity(const Json& arr, std::string_view source,
                                      const std::string& key) {
    if (!arr.is_array()) bad(source, "\"" + key + "\" must be an array of [x, opacity]");
    std::vector<OpacityNode> out;
    for (std::size_t i = 0; i < arr.size(); ++i) {
        const Json& n = arr[i];
        const std::string where = key + "[" + std::to_string(i) + "]";
        if (!n.is_array() || n.size() != 2) bad(source, "\"" + where + "\" must be [x, opacity]");
        out.push_back({number(n[0], source, where), number(n[1], source, where)});
        check_unit(out.back().opacity, source, where);
    }
    sort_and_check(out, source, key.c_str());
    return out;
}

std::vector<ColorNode> json_color(const Json& arr, std::string_view source) {
    if (!arr.is_array()) bad(source, "\"color\" must be an array of [hu, r, g, b]");
    std::vector<ColorNode> out;
    for (std::size_t i = 0; i < arr.size(); ++i) {
        const Json& n = arr[i];
        const std::string where = "color[" + std::to_string(i) + "]";
        if (!n.is_array() || n.size() != 4) bad(source, "\"" + where + "\" must be [hu, r, g, b]");
        ColorNode c{number(n[0], source, where), number(n[1], source, where),
                    number(n[2], source, where), number(n[3], source, where)};
        check_unit(c.r, source, where);
        check_unit(c.g, source, where);
        check_unit(c.b, source, where);
        out.push_back(c);
    }
    sort_and_check(out, source, "color");
    return out;
}

// ---- Slicer presets.xml -------------------------------------------------------------------

// Attributes of one XML start tag, `name="value"` pairs, with the five predefined entities.
std::string xml_unescape(std::string_view s) {
    std::string out;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '&') {
            static constexpr std::pair<std::string_view, char> kEnt[] = {
                {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
            bool done = false;
            for (const auto& [ent, ch] : kEnt)
                if (s.substr(i, ent.size()) == ent) {
                    out.push_back(ch);
                    i += ent.size() - 1;
                    done = true;
                    break;
                }
            if (done) continue;
        }
        out.push_back(s[i]);
    }
    return out;
}

std::vector<std::pair<std::string, std::string>> xml_attributes(std::string_view tag,
                                                                std::string_view source) {
    std::vector<std::pair<std::string, std::string>> out;
    std::size_t i = 0;
    const auto skip_space = [&] {
        while (i < tag.size() && std::isspace(static_cast<unsigned char>(tag[i]))) ++i;
    };
    while (true) {
        skip_space();
        if (i >= tag.size()) break;
        const std::size_t name_start = i;
        while (i < tag.size() && tag[i] != '=' && !std::isspace(static_cast<unsigned char>(tag[i])))
            ++i;
        std::string name(tag.substr(name_start, i - name_start));
        skip_space();
        if (i >= tag.size() || tag[i] != '=') bad(source, "attribute " + name + " has no value");
        ++i;
        skip_space();
        if (i >= tag.size() || (tag[i] != '"' && tag[i] != '\''))
            bad(source, "attribute " + name + " is not quoted");
        const char quote = tag[i++];
        const std::size_t end = tag.find(quote, i);
        if (end == std::string_view::npos) bad(source, "attribute " + name + " is not closed");
        out.emplace_back(std::move(name), xml_unescape(tag.substr(i, end - i)));
        i = end + 1;
    }
    return out;
}

// "N v0 v1 ..." → the N numbers, checking N against the count and the group size.
std::vector<double> vtk_list(const std::string& text, std::size_t group, std::string_view source,
                             const std::string& what) {
    std::istringstream in(text);
    in.imbue(std::locale::classic());
    double n_double = 0;
    if (!(in >> n_double) || n_double < 0 || n_double != std::floor(n_double))
        bad(source, what + ": expected a value count first");
    // Each value takes at least two characters: a larger count cannot be right, and one beyond
    // size_t would make the conversion below undefined (found by planecast_fuzz_presets)
    if (n_double > static_cast<double>(text.size()))
        bad(source,
            what + ": value count " + text.substr(0, text.find(' ')) + " is larger than the list");
    const auto n = static_cast<std::size_t>(n_double);
    std::vector<double> v;
    double x = 0;
    while (in >> x) v.push_back(x);
    if (!in.eof()) bad(source, what + ": not a number list");
    if (v.size() != n)
        bad(source,
            what + ": count " + std::to_string(n) + " but " + std::to_string(v.size()) + " values");
    if (n % group != 0)
        bad(source, what + ": " + std::to_string(n) + " values is not a multiple of " +
                        std::to_string(group));
    return v;
}

double xml_number(const std::string& text, std::string_view source, const std::string& what) {
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (end == text.c_str() || *end != '\0' || !std::isfinite(v))
        bad(source, what + ": \"" + text + "\" is not a number");
    return v;
}

TransferFunction parse_volume_property(std::string_view tag, std::string_view source) {
    TransferFunction tf;
    bool have_opacity = false, have_color = false;
    std::string where(source);
    for (const auto& [key, value] : xml_attributes(tag, source)) {
        if (key == "name") {
            tf.name = value;
            where = std::string(source) + ": VolumeProperty \"" + value + "\"";
        }
    }
    for (const auto& [key, value] : xml_attributes(tag, source)) {
        if (key == "scalarOpacity") {
            const auto v = vtk_list(value, 2, where, "scalarOpacity");
            for (std::size_t i = 0; i < v.size(); i += 2) tf.opacity.push_back({v[i], v[i + 1]});
            have_opacity = true;
        } else if (key == "colorTransfer") {
            const auto v = vtk_list(value, 4, where, "colorTransfer");
            for (std::size_t i = 0; i < v.size(); i += 4)
                tf.color.push_back({v[i], v[i + 1], v[i + 2], v[i + 3]});
            have_color = true;
        } else if (key == "gradientOpacity") {
            const auto v = vtk_list(value, 2, where, "gradientOpacity");
            for (std::size_t i = 0; i < v.size(); i += 2)
                tf.gradient_opacity.push_back({v[i], v[i + 1]});
        } else if (key == "shade") {
            tf.shading.enabled = xml_number(value, where, key) != 0.0;
        } else if (key == "ambient") {
            tf.shading.ambient = xml_number(value, where, key);
        } else if (key == "diffuse") {
            tf.shading.diffuse = xml_number(value, where, key);
        } else if (key == "specular") {
            tf.shading.specular = xml_number(value, where, key);
        } else if (key == "specularPower") {
            tf.shading.power = xml_number(value, where, key);
        }
        // Other attributes (id, selected, interpolation, userTags, ...) carry no optics.
    }
    if (!have_opacity || tf.opacity.empty()) bad(where, "missing attribute scalarOpacity");
    if (!have_color || tf.color.empty()) bad(where, "missing attribute colorTransfer");
    sort_and_check(tf.opacity, where, "scalarOpacity");
    sort_and_check(tf.color, where, "colorTransfer");
    sort_and_check(tf.gradient_opacity, where, "gradientOpacity");
    for (const auto& n : tf.opacity) check_unit(n.opacity, where, "scalarOpacity");
    for (const auto& n : tf.gradient_opacity) check_unit(n.opacity, where, "gradientOpacity");
    for (const auto& c : tf.color) {
        check_unit(c.r, where, "colorTransfer");
        check_unit(c.g, where, "colorTransfer");
        check_unit(c.b, where, "colorTransfer");
    }
    return tf;
}

}  // namespace

// ---- TransferFunction ------------------------------------------------------------------------

double TransferFunction::opacity_at(double hu) const noexcept {
    return piecewise(opacity, hu, 0.0, [](const OpacityNode& n) { return n.opacity; });
}

std::array<double, 3> TransferFunction::color_at(double hu) const noexcept {
    return {piecewise(color, hu, 0.0, [](const ColorNode& n) { return n.r; }),
            piecewise(color, hu, 0.0, [](const ColorNode& n) { return n.g; }),
            piecewise(color, hu, 0.0, [](const ColorNode& n) { return n.b; })};
}

double TransferFunction::gradient_opacity_at(double gradient) const noexcept {
    return piecewise(gradient_opacity, gradient, 1.0,
                     [](const OpacityNode& n) { return n.opacity; });
}

bool TransferFunction::gradient_opacity_is_constant() const noexcept {
    return std::all_of(gradient_opacity.begin(), gradient_opacity.end(),
                       [](const OpacityNode& n) { return n.opacity == 1.0; });
}

// ---- Lookup table ----------------------------------------------------------------------------

namespace {

// The HU interval outside which a node list is constant (its end values hold beyond its end
// nodes): [first node whose value differs from the first, last node differing from the last].
// Empty (lo > hi) when the whole list is constant.
template <class Node, class Same>
void varying_range(const std::vector<Node>& nodes, Same same, double& lo, double& hi) {
    if (nodes.empty()) return;
    std::size_t a = 0, b = nodes.size() - 1;
    while (a + 1 < nodes.size() && same(nodes[a + 1], nodes.front())) ++a;
    while (b > 0 && same(nodes[b - 1], nodes.back())) --b;
    if (a >= nodes.size() - 1) return;  // constant
    lo = std::min(lo, nodes[a].hu);
    hi = std::max(hi, nodes[b].hu);
}

}  // namespace

TransferLut build_lut(const TransferFunction& tf) {
    // Range and narrowest positive interval over both node lists
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    double narrowest = std::numeric_limits<double>::infinity();
    const auto scan = [&](const auto& nodes, double from, double to) {
        for (std::size_t i = 0; i < nodes.size(); ++i) {
            if (nodes[i].hu < from || nodes[i].hu > to) continue;
            lo = std::min(lo, nodes[i].hu);
            hi = std::max(hi, nodes[i].hu);
            if (i > 0 && nodes[i].hu > nodes[i - 1].hu && nodes[i - 1].hu >= from)
                narrowest = std::min(narrowest, nodes[i].hu - nodes[i - 1].hu);
        }
    };
    const double inf = std::numeric_limits<double>::infinity();
    scan(tf.opacity, -inf, inf);
    scan(tf.color, -inf, inf);
    TransferLut lut;
    if (!(lo <= hi)) {  // no nodes at all: one transparent black entry
        lut.rgba.push_back({0.0f, 0.0f, 0.0f, 0.0f});
        return lut;
    }

    // Step: a tenth of the narrowest interval, within [1/16, 1] HU, and at most 2^20 entries
    // (CT-Coronary-Arteries-3 rises over 1.339 HU → 0.134 HU; CT-Bone → 1 HU)
    constexpr double kMinStep = 1.0 / 16.0;
    constexpr double kMaxEntries = 1 << 20;
    const auto fine_step = [&] { return std::clamp(narrowest / 10.0, kMinStep, 1.0); };
    double step = fine_step();
    if (hi > lo && (hi - lo) / step > kMaxEntries - 1) {
        // Too wide for the fine step (e.g. end nodes at ±1e9 HU): cover only the interval where
        // the TF varies; outside it the end values hold, which is what the clamped lookup gives
        double vlo = inf, vhi = -inf;
        varying_range(
            tf.opacity,
            [](const OpacityNode& x, const OpacityNode& y) { return x.opacity == y.opacity; }, vlo,
            vhi);
        varying_range(
            tf.color,
            [](const ColorNode& x, const ColorNode& y) {
                return x.r == y.r && x.g == y.g && x.b == y.b;
            },
            vlo, vhi);
        if (!(vlo <= vhi)) {  // constant TF: one entry holds it
            const auto c = tf.color_at(0.0);
            lut.rgba.push_back({static_cast<float>(c[0]), static_cast<float>(c[1]),
                                static_cast<float>(c[2]), static_cast<float>(tf.opacity_at(0.0))});
            return lut;
        }
        lo = inf, hi = -inf, narrowest = inf;
        scan(tf.opacity, vlo, vhi);
        scan(tf.color, vlo, vhi);
        step = fine_step();
        lo -= step, hi += step;  // a step change at vlo or vhi keeps both of its sides
    }
    if (hi > lo) step = std::max(step, (hi - lo) / (kMaxEntries - 1));
    lut.coarse = step > fine_step() * (1.0 + 1e-12);
    const auto count = static_cast<std::size_t>(std::ceil((hi - lo) / step)) + 1;

    lut.hu_min = lo;
    lut.inv_step = 1.0 / step;
    lut.rgba.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
        const double hu = lo + static_cast<double>(i) * step;
        const auto c = tf.color_at(hu);
        lut.rgba[i] = {static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2]),
                       static_cast<float>(tf.opacity_at(hu))};
    }
    return lut;
}

// ---- Parsers ---------------------------------------------------------------------------------

TransferFunction parse_tf_json(std::string_view text, std::string_view source) {
    Json j;
    try {
        j = Json::parse(text);
    } catch (const Json::exception& e) {  // parse_error, or out_of_range.406 for 1e400
        bad(source, std::string("not valid JSON: ") + e.what());
    }
    if (!j.is_object()) bad(source, "a transfer function must be a JSON object");
    static const char* const kKeys[] = {"name",  "unit_distance_mm", "scalar_opacity",
                                        "color", "gradient_opacity", "shading"};
    for (const auto& item : j.items()) {
        const std::string& key = item.key();  // not a structured binding: Clang 14 (fuzz build)
        if (std::find_if(std::begin(kKeys), std::end(kKeys),
                         [&](const char* k) { return key == k; }) == std::end(kKeys))
            bad(source, "unknown key \"" + key + "\"");
    }

    TransferFunction tf;
    tf.name = "custom";
    if (const auto it = j.find("name"); it != j.end()) {
        if (!it->is_string()) bad(source, "\"name\" must be a string");
        tf.name = it->get<std::string>();
    }
    tf.opacity = json_opacity(require(j, "scalar_opacity", source), source, "scalar_opacity");
    tf.color = json_color(require(j, "color", source), source);
    // Both are required: an empty list would render nothing (or black) without saying why
    if (tf.opacity.empty()) bad(source, "\"scalar_opacity\" must have at least one node");
    if (tf.color.empty()) bad(source, "\"color\" must have at least one node");
    if (const auto it = j.find("gradient_opacity"); it != j.end())
        tf.gradient_opacity = json_opacity(*it, source, "gradient_opacity");
    if (const auto it = j.find("unit_distance_mm"); it != j.end()) {
        tf.unit_distance_mm = number(*it, source, "unit_distance_mm");
        if (!(tf.unit_distance_mm > 0.0) || !std::isfinite(tf.unit_distance_mm))
            bad(source, "\"unit_distance_mm\" must be > 0");
    }
    if (const auto it = j.find("shading"); it != j.end()) {
        if (!it->is_object()) bad(source, "\"shading\" must be an object");
        for (const auto& [key, value] : it->items()) {
            const std::string where = "shading." + key;
            if (key == "enabled") {
                if (!value.is_boolean()) bad(source, "\"" + where + "\" must be true or false");
                tf.shading.enabled = value.get<bool>();
            } else if (key == "ambient") {
                tf.shading.ambient = number(value, source, where);
            } else if (key == "diffuse") {
                tf.shading.diffuse = number(value, source, where);
            } else if (key == "specular") {
                tf.shading.specular = number(value, source, where);
            } else if (key == "specular_power") {
                tf.shading.power = number(value, source, where);
            } else {
                bad(source, "unknown key \"" + where + "\"");
            }
        }
    }
    return tf;
}

std::vector<TransferFunction> parse_slicer_presets_xml(std::string_view text,
                                                       std::string_view source) {
    std::vector<TransferFunction> out;
    constexpr std::string_view kTag = "<VolumeProperty";
    std::size_t pos = 0;
    while ((pos = text.find(kTag, pos)) != std::string_view::npos) {
        const std::size_t begin = pos + kTag.size();
        // The start tag ends at the first '>' outside quotes
        std::size_t i = begin;
        char quote = 0;
        for (; i < text.size(); ++i) {
            const char ch = text[i];
            if (quote != 0) {
                if (ch == quote) quote = 0;
            } else if (ch == '"' || ch == '\'') {
                quote = ch;
            } else if (ch == '>') {
                break;
            }
        }
        if (i >= text.size()) bad(source, "unterminated <VolumeProperty> tag");
        std::size_t end = i;
        if (end > begin && text[end - 1] == '/') --end;
        out.push_back(parse_volume_property(text.substr(begin, end - begin), source));
        pos = i + 1;
    }
    if (out.empty()) bad(source, "no <VolumeProperty> entries");
    return out;
}

}  // namespace planecast::window
