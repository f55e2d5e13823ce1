// SPDX-License-Identifier: Apache-2.0 — planecast/core/json_reader.hpp: strict reading of one
// JSON object (the phantom scene and the render scene): every key known, every value checked,
// each error naming the file and the key path ("effects.clip.box"). A template over the JSON
// type (nlohmann::json at the callers), so core itself stays standard-library only.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <planecast/core/error.hpp>
#include <planecast/core/geometry.hpp>

namespace planecast::core {

/// A JSON object being read, with its key path for messages. Errors are Error{BadInput}
/// "WHAT: MESSAGE", WHAT being the file (or "scene") the object came from.
template <class Json>
class JsonReader {
public:
    JsonReader(const Json& j, std::string path, std::string what)
        : m_j(j), m_path(std::move(path)), m_what(std::move(what)) {
        if (!m_j.is_object()) fail(label("") + "must be an object");
    }

    [[noreturn]] void fail(const std::string& message) const {
        throw Error(Errc::BadInput, m_what + ": " + message);
    }
    std::string key_path(std::string_view key) const {
        return m_path.empty() ? std::string(key) : m_path + "." + std::string(key);
    }
    /// "\"a.b\" " for a key (or this object when `key` is empty), "the scene " at the root.
    std::string label(std::string_view key) const {
        const std::string p = key.empty() ? m_path : key_path(key);
        return p.empty() ? std::string("the scene ") : "\"" + p + "\" ";
    }
    /// Every key must be one the format defines.
    void allow(std::initializer_list<std::string_view> keys) const {
        for (const auto& item : m_j.items())
            if (std::find(keys.begin(), keys.end(), item.key()) == keys.end())
                fail("unknown key \"" + key_path(item.key()) + "\"");
    }
    const std::string& what() const noexcept { return m_what; }
    bool has(std::string_view key) const { return m_j.contains(key); }
    const Json& raw(std::string_view key) const { return m_j.at(std::string(key)); }
    JsonReader child(std::string_view key) const {
        return JsonReader(raw(key), key_path(key), m_what);
    }
    /// Element i of this object's array `key` ("clip.planes[2]").
    JsonReader child_at(std::string_view key, std::size_t i) const {
        return JsonReader(raw(key)[i], key_path(key) + "[" + std::to_string(i) + "]", m_what);
    }

    double number(std::string_view key, double fallback) const {
        if (!has(key)) return fallback;
        const Json& v = raw(key);
        if (!v.is_number()) fail(label(key) + "must be a number");
        const double d = v.template get<double>();
        if (!std::isfinite(d)) fail(label(key) + "must be finite");
        return d;
    }
    std::int64_t integer(std::string_view key, std::int64_t fallback) const {
        if (!has(key)) return fallback;
        const Json& v = raw(key);
        if (!v.is_number_integer()) fail(label(key) + "must be an integer");
        return v.template get<std::int64_t>();
    }
    bool boolean(std::string_view key, bool fallback) const {
        if (!has(key)) return fallback;
        const Json& v = raw(key);
        if (!v.is_boolean()) fail(label(key) + "must be true or false");
        return v.template get<bool>();
    }
    std::string string(std::string_view key, const std::string& fallback) const {
        if (!has(key)) return fallback;
        const Json& v = raw(key);
        if (!v.is_string()) fail(label(key) + "must be a string");
        return v.template get<std::string>();
    }
    /// An array of `count` finite numbers (any length when `count` is 0); empty when absent.
    std::vector<double> numbers(std::string_view key, std::size_t count) const {
        if (!has(key)) return {};
        const Json& v = raw(key);
        const std::string expect =
            count ? "an array of " + std::to_string(count) + " numbers" : "an array of numbers";
        if (!v.is_array() || (count && v.size() != count)) fail(label(key) + "must be " + expect);
        std::vector<double> out;
        for (const Json& e : v) {
            if (!e.is_number() || !std::isfinite(e.template get<double>()))
                fail(label(key) + "must be " + expect);
            out.push_back(e.template get<double>());
        }
        return out;
    }
    Vec3 vec3(std::string_view key, Vec3 fallback) const {
        if (!has(key)) return fallback;
        const Json& v = raw(key);
        if (!v.is_array() || v.size() != 3) fail(label(key) + "must be an array of 3 numbers");
        Vec3 out;
        for (int a = 0; a < 3; ++a) {
            if (!v[a].is_number() || !std::isfinite(v[a].template get<double>()))
                fail(label(key) + "must be an array of 3 finite numbers");
            out[a] = v[a].template get<double>();
        }
        return out;
    }
    /// A string from a closed set: `parse` gives std::optional<T>; `allowed` lists the names.
    template <class T, class Parse>
    T choice(std::string_view key, T fallback, Parse parse, const char* allowed) const {
        if (!has(key)) return fallback;
        const std::string s = string(key, "");
        const auto v = parse(s);
        if (!v) fail(label(key) + "has unknown value \"" + s + "\" (allowed: " + allowed + ")");
        return *v;
    }

private:
    const Json& m_j;
    std::string m_path;
    std::string m_what;
};

}  // namespace planecast::core
