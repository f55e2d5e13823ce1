// SPDX-License-Identifier: Apache-2.0 — planecast/core/group.hpp: items grouped by a key in the
// order each key first appears, and the range of a value over a group: the grouped warning lines
// of planecast-scan, -import, -resample and the report (dicom::warning_lines,
// volume::warning_lines) are built on these.
#pragma once

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include <planecast/core/text.hpp>

namespace planecast::core {

/// `items` grouped by `key(item)` (any type with ==): the groups in the order of their first
/// item, each group's items in input order; pointers into `items`.
template <class T, class Key>
std::vector<std::vector<const T*>> group_in_order(const std::vector<T>& items, Key key) {
    using K = decltype(key(items.front()));
    std::vector<std::pair<K, std::vector<const T*>>> groups;
    for (const T& item : items) {
        K k = key(item);
        auto it =
            std::find_if(groups.begin(), groups.end(), [&](const auto& g) { return g.first == k; });
        if (it == groups.end())
            groups.push_back({std::move(k), {&item}});
        else
            it->second.push_back(&item);
    }
    std::vector<std::vector<const T*>> out;
    out.reserve(groups.size());
    for (auto& g : groups) out.push_back(std::move(g.second));
    return out;
}

/// value_range() of `value(item)` over a non-empty group: "6", or "2.5 to 9".
template <class Group, class Value>
std::string value_range_of(const Group& group, Value value) {
    const auto [lo, hi] =
        std::minmax_element(group.begin(), group.end(),
                            [&](const auto& a, const auto& b) { return value(a) < value(b); });
    return value_range(value(*lo), value(*hi));
}

}  // namespace planecast::core
