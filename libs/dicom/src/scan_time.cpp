// SPDX-License-Identifier: Apache-2.0 — libs/dicom/src/scan_time.cpp: images of one stack that
// repeat a position grouped into time points by their temporal key (issue 31, docs/dicom.md
// "Time points"); only the same position and the same key is a duplicate.
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "read_internal.hpp"

#include <planecast/core/statistics.hpp>

namespace planecast::dicom::detail {
namespace {

using core::Vec3;
using Key = std::vector<double>;  // empty = the image does not carry it

std::string fmt_key(const Key& k) {
    std::string s;
    for (std::size_t i = 0; i < k.size(); ++i) s += (i ? "/" : "") + fmt(k[i], 8);
    return s;
}

Key one(const std::optional<double>& v) { return v ? Key{*v} : Key{}; }

// The documented order (docs/dicom.md): discrete keys name their time point by value; ranked
// keys (times that differ slice by slice within a volume) by rank at each position.
struct Candidate {
    const char* name;
    bool ranked;
    std::function<Key(const ImageKeys&)> get;
};

const std::vector<Candidate>& candidates() {
    static const std::vector<Candidate> c = {
        {"TemporalPositionIndex", false,
         [](const ImageKeys& k) { return one(k.temporal_position_index); }},
        {"TemporalPositionIdentifier", false,
         [](const ImageKeys& k) { return one(k.temporal_position_identifier); }},
        {"TriggerTime", true, [](const ImageKeys& k) { return one(k.trigger_time_ms); }},
        {"NominalPercentageOfCardiacPhase", false,
         [](const ImageKeys& k) { return one(k.cardiac_phase_percent); }},
        {"CardiacPhaseNumber", false,
         [](const ImageKeys& k) { return one(k.cardiac_phase_number); }},
        {"AcquisitionTime", true, [](const ImageKeys& k) { return one(k.acquisition_time_s); }},
        {"ContentTime", true, [](const ImageKeys& k) { return one(k.content_time_s); }},
        {"DimensionIndexValues", false,
         [](const ImageKeys& k) {
             return Key(k.dimension_index.begin(), k.dimension_index.end());
         }},
        {"DiffusionBValue+Gradient", false,
         [](const ImageKeys& k) {
             if (!k.b_value) return Key{};
             Key v{*k.b_value};
             if (k.gradient) v.insert(v.end(), {k.gradient->x, k.gradient->y, k.gradient->z});
             return v;
         }},
    };
    return c;
}

// Slices at one position (norm < 1e-3 mm), in order along the normal
std::vector<std::vector<SliceRef>> position_groups(std::vector<SliceRef> slices, const Vec3& n) {
    std::stable_sort(slices.begin(), slices.end(), [&](const SliceRef& a, const SliceRef& b) {
        return core::dot(a.position, n) < core::dot(b.position, n);
    });
    std::vector<std::vector<SliceRef>> groups;
    for (auto& sl : slices) {
        if (!groups.empty() && core::norm(sl.position - groups.back().front().position) < 1e-3)
            groups.back().push_back(std::move(sl));
        else
            groups.push_back({std::move(sl)});
    }
    return groups;
}

// 0: the key is missing somewhere or tells nothing apart; 1: it tells some images apart;
// 2: it makes every image at each position unique
int separates(const Candidate& c, const std::vector<std::vector<SliceRef>>& groups) {
    bool apart = false, unique = true;
    for (const auto& g : groups) {
        std::set<Key> seen;
        for (const auto& sl : g) {
            Key k = c.get(sl.keys);
            if (k.empty()) return 0;
            if (!seen.insert(std::move(k)).second) unique = false;
        }
        apart = apart || seen.size() > 1;
    }
    return apart ? (unique ? 2 : 1) : 0;
}

void warn_duplicate(SeriesInfo& s, const SliceRef& sl, const Vec3& n, const std::string& why) {
    s.warnings.push_back({WarningKind::DuplicatePosition,
                          "duplicate slice position " + fmt(sl.position) + why + " (" +
                              sl.file.filename().string() + " dropped)",
                          core::dot(sl.position, n), 1, sl.position});
}

struct Assigned {
    std::vector<TimePoint> points;
    std::vector<std::vector<std::size_t>> groups_of;  // per time point: position groups present
};

Assigned by_value(SeriesInfo& s, const Candidate& c, std::vector<std::vector<SliceRef>>& groups,
                  const Vec3& n) {
    std::map<Key, std::int64_t> first_instance;  // diffusion volumes keep acquisition order
    for (const auto& g : groups)
        for (const auto& sl : g) {
            const Key k = c.get(sl.keys);
            const std::int64_t in = sl.keys.instance_number.value_or(0);
            auto [it, fresh] = first_instance.emplace(k, in);
            if (!fresh) it->second = std::min(it->second, in);
        }
    std::vector<Key> values;
    for (const auto& [k, in] : first_instance) values.push_back(k);
    if (std::string(c.name).rfind("Diffusion", 0) == 0)
        std::stable_sort(values.begin(), values.end(), [&](const Key& a, const Key& b) {
            return first_instance[a] < first_instance[b];
        });
    std::map<Key, std::size_t> index;
    for (std::size_t t = 0; t < values.size(); ++t) index[values[t]] = t;
    Assigned a;
    a.points.resize(values.size());
    a.groups_of.resize(values.size());
    for (std::size_t t = 0; t < values.size(); ++t)
        a.points[t].label = std::string(c.name) + " " + fmt_key(values[t]);
    for (std::size_t gi = 0; gi < groups.size(); ++gi) {
        std::set<Key> seen;
        for (auto& sl : groups[gi]) {
            const Key k = c.get(sl.keys);
            if (!seen.insert(k).second) {
                warn_duplicate(s, sl, n, ", same " + std::string(c.name) + " " + fmt_key(k));
                continue;
            }
            const std::size_t t = index[k];
            a.points[t].slices.push_back(sl);
            a.groups_of[t].push_back(gi);
        }
    }
    return a;
}

Assigned by_rank(SeriesInfo& s, const Candidate& c, std::vector<std::vector<SliceRef>>& groups,
                 const Vec3& n) {
    Assigned a;
    for (std::size_t gi = 0; gi < groups.size(); ++gi) {
        auto& g = groups[gi];
        std::stable_sort(g.begin(), g.end(), [&](const SliceRef& x, const SliceRef& y) {
            return c.get(x.keys) < c.get(y.keys);
        });
        std::size_t rank = 0;
        for (std::size_t i = 0; i < g.size(); ++i) {
            if (i > 0 && c.get(g[i].keys) == c.get(g[i - 1].keys)) {
                warn_duplicate(s, g[i], n, ", same " + std::string(c.name));
                continue;
            }
            if (rank >= a.points.size()) {
                a.points.emplace_back();
                a.points.back().label = std::string(c.name) + " rank " + std::to_string(rank + 1);
                a.groups_of.emplace_back();
            }
            a.points[rank].slices.push_back(g[i]);
            a.groups_of[rank].push_back(gi);
            ++rank;
        }
    }
    return a;
}

// Every time point at the same positions, or the first shape that is not, refused by name
void check_shape(SeriesInfo& s, const Assigned& a, const Candidate& c,
                 const std::vector<std::vector<SliceRef>>& groups) {
    std::size_t full = 0;
    for (std::size_t t = 0; t < a.points.size(); ++t)
        if (a.groups_of[t].size() > a.groups_of[full].size()) full = t;
    const std::set<std::size_t> ref(a.groups_of[full].begin(), a.groups_of[full].end());
    const std::string total = std::to_string(a.points.size());
    for (std::size_t t = 0; t < a.points.size(); ++t) {
        const std::set<std::size_t> have(a.groups_of[t].begin(), a.groups_of[t].end());
        if (have == ref) continue;
        const auto extra =
            std::find_if(have.begin(), have.end(), [&](std::size_t g) { return !ref.count(g); });
        const std::string which =
            "time point " + std::to_string(t + 1) + " of " + total + " (" + a.points[t].label + ")";
        std::string msg;
        WarningKind kind = WarningKind::TimePointShort;
        Vec3 where;
        if (extra != have.end() && !c.ranked) {
            kind = WarningKind::TimePointPositions;
            where = groups[*extra].front().position;
            msg = which + " is at other positions than time point " + std::to_string(full + 1) +
                  ": its slice at " + fmt(where) + " is not in time point " +
                  std::to_string(full + 1);
        } else {
            const auto missing =
                std::find_if(ref.begin(), ref.end(), [&](std::size_t g) { return !have.count(g); });
            where = groups[missing == ref.end() ? 0 : *missing].front().position;
            msg = c.ranked ? "position " + fmt(where) + " has fewer images than the others (" +
                                 std::to_string(a.points.size()) + " by " + c.name +
                                 ", ranked per position): a time point is short of a slice"
                           : which + " has " + std::to_string(have.size()) + " of " +
                                 std::to_string(ref.size()) + " slices: none at " + fmt(where);
        }
        s.warnings.push_back({kind, msg, 0.0, static_cast<std::int64_t>(t + 1), where});
        if (s.unsupported.empty())
            s.unsupported = msg + "; the 4-D series cannot be assembled (docs/dicom.md)";
        if (c.ranked) return;
    }
}

// Times of each time point: acquisition (else content) time from the first time point's
// earliest slice, else the trigger time; the cardiac phase; diffusion b-value and gradient
void set_times(std::vector<TimePoint>& points) {
    auto all = [&](auto get) {
        for (const auto& p : points)
            for (const auto& sl : p.slices)
                if (!get(sl.keys)) return false;
        return true;
    };
    const auto acq = [](const ImageKeys& k) { return k.acquisition_time_s; };
    const auto con = [](const ImageKeys& k) { return k.content_time_s; };
    const auto trig = [](const ImageKeys& k) { return k.trigger_time_ms; };
    const auto pct = [](const ImageKeys& k) { return k.cardiac_phase_percent; };
    std::function<std::optional<double>(const ImageKeys&)> clock;
    if (all(acq))
        clock = acq;
    else if (all(con))
        clock = con;
    std::vector<double> start;
    for (const auto& p : points) {
        double m = 1e300;
        if (clock)
            for (const auto& sl : p.slices) m = std::min(m, *clock(sl.keys));
        start.push_back(m);
    }
    const bool clock_moves =
        clock && *std::max_element(start.begin(), start.end()) > start.front() + 1e-6;
    const bool have_trig = all(trig), have_pct = all(pct);
    for (std::size_t t = 0; t < points.size(); ++t) {
        TimePoint& p = points[t];
        std::vector<double> tr, pc;
        for (const auto& sl : p.slices) {
            if (have_trig) tr.push_back(*sl.keys.trigger_time_ms);
            if (have_pct) pc.push_back(*sl.keys.cardiac_phase_percent);
        }
        if (clock_moves)
            p.time_s = start[t] - start.front();
        else if (have_trig)
            p.time_s = core::median(tr) / 1000.0;
        if (have_pct) p.phase_percent = core::median(pc);
        p.b_value = p.slices.front().keys.b_value;
        p.gradient = p.slices.front().keys.gradient;
    }
}

void warn_uneven(SeriesInfo& s) {
    const auto& tp = s.time_points;
    std::vector<double> d;
    for (std::size_t t = 1; t < tp.size(); ++t) {
        if (!tp[t].time_s || !tp[t - 1].time_s) return;
        d.push_back(*tp[t].time_s - *tp[t - 1].time_s);
    }
    if (d.size() < 2) return;
    const double med = core::median(d);
    for (std::size_t i = 0; i < d.size(); ++i)
        if (std::abs(d[i] - med) > 0.05 * std::abs(med)) {
            s.warnings.push_back({WarningKind::UnevenTiming,
                                  "uneven timing: " + fmt(d[i]) + " s from time point " +
                                      std::to_string(i + 1) + " to " + std::to_string(i + 2) +
                                      " (median interval " + fmt(med) + " s)",
                                  d[i], static_cast<std::int64_t>(i + 2), std::nullopt});
        }
}

}  // namespace

std::string fmt(double v, int precision) {
    std::ostringstream s;
    s.precision(precision);
    s << v;
    return s.str();
}
std::string fmt(const Vec3& v) {
    return "(" + fmt(v.x, 6) + ", " + fmt(v.y, 6) + ", " + fmt(v.z, 6) + ")";
}

void assemble_time_points(SeriesInfo& s, const Vec3& n) {
    auto groups = position_groups(std::move(s.slices), n);
    s.slices.clear();
    bool repeated = false;
    for (const auto& g : groups) repeated = repeated || g.size() > 1;
    // The key: the first that makes every image at a position unique, else the first that
    // tells some apart (the rest are duplicates), else none (every repeat is a duplicate)
    const Candidate* chosen = nullptr;
    if (repeated) {
        for (int want : {2, 1}) {
            for (const auto& c : candidates())
                if (separates(c, groups) >= want) {
                    chosen = &c;
                    break;
                }
            if (chosen) break;
        }
    }
    if (!chosen) {
        for (auto& g : groups) {
            s.slices.push_back(g.front());
            for (std::size_t i = 1; i < g.size(); ++i) warn_duplicate(s, g[i], n, "");
        }
        return;
    }
    Assigned a = chosen->ranked ? by_rank(s, *chosen, groups, n) : by_value(s, *chosen, groups, n);
    if (a.points.size() == 1) {
        s.slices = std::move(a.points.front().slices);
        return;
    }
    check_shape(s, a, *chosen, groups);
    set_times(a.points);
    s.time_points = std::move(a.points);
    s.time_key = chosen->name;
    s.slices = s.time_points.front().slices;
    std::string when;
    const auto& tp = s.time_points;
    if (tp.front().time_s && tp.back().time_s)
        when = ", " + fmt(*tp.front().time_s) + " to " + fmt(*tp.back().time_s) + " s";
    if (tp.front().phase_percent && tp.back().phase_percent)
        when += ", " + fmt(*tp.front().phase_percent) + " to " + fmt(*tp.back().phase_percent) +
                " % R-R";
    s.warnings.push_back({WarningKind::TimePoints,
                          "4-D series: " + std::to_string(tp.size()) + " time points of " +
                              std::to_string(s.slices.size()) + " slices, told apart by " +
                              s.time_key + when,
                          0.0, static_cast<std::int64_t>(tp.size()), std::nullopt});
    warn_uneven(s);
}

}  // namespace planecast::dicom::detail
