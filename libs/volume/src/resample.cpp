// SPDX-License-Identifier: Apache-2.0 — libs/volume/src/resample.cpp: output-grid planning and
// planecast's exact nearest/linear path over per-slice positions with a padding mask (no ITK).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <string>
#include <utility>

#include "resample_itk.hpp"
#include <nlohmann/json.hpp>

#include <planecast/core/error.hpp>
#include <planecast/core/parallel.hpp>
#include <planecast/volume/resample.hpp>

namespace planecast::volume {
namespace {

using core::Geometry;
using core::Mat3;
using core::Vec3;
using core::Volume;

// A gap of 1.5× the median or more is named in a warning: it means at least one slice is missing
// (a lone missing slice is exactly 2×, which a strict "wider than 2×" rule would let pass).
constexpr double kNamedGapFactor = 1.5;

std::string fmt(double v, int digits = 3) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return buf;
}

// One acquired slice: its index in the input, its offset along direction column 2 (mm) and its
// position on the slice normal (mm from the origin's plane).
struct Slice {
    std::int64_t k;
    double offset_mm;
    double h_mm;
};

// The input stack seen from patient space: r = M⁻¹(p − O) gives (u₀, v₀, h), the in-plane index
// at offset 0 and the height on the normal; slice s sits at (u₀ − o·w_u, v₀ − o·w_v) (shear).
struct StackModel {
    const Volume* volume = nullptr;
    Vec3 origin;
    Mat3 m_inv;   // inverse of [Δx·c0, Δy·c1, n]
    Vec3 shear;   // M⁻¹·c2: in-plane index shift per mm of offset (and h per mm, in .z)
    Vec3 normal;  // n, unit, dot(n, c2) > 0
    Vec3 e0, e1;  // orthonormalised in-plane axes
    std::vector<Slice> slices;  // sorted by h, strictly increasing
    double median_gap = 0.0;
    double min_gap = 0.0;
    bool irregular = false;
    bool regular_offsets = true;  // offsets absent or within 1e-3 mm of k·Δz
    double tilt_deg = 0.0;
    std::vector<SliceGap> gaps;
};

StackModel make_model(const Volume& v, const std::vector<double>& offsets) {
    const Geometry& g = v.geometry();
    core::validate(g, "resample input");
    StackModel m;
    m.volume = &v;
    m.origin = g.origin;
    const Vec3 c0 = g.direction.column(0), c1 = g.direction.column(1), c2 = g.direction.column(2);
    m.e0 = core::normalized(c0);
    m.e1 = core::normalized(c1 - core::dot(c1, m.e0) * m.e0);
    m.normal = core::normalized(core::cross(m.e0, m.e1));
    if (core::dot(m.normal, c2) < 0.0) m.normal = -m.normal;
    const double cos_tilt = core::dot(m.normal, core::normalized(c2));
    if (cos_tilt < 0.1)
        throw Error(Errc::BadInput, "resample input: slice axis nearly parallel to the slices");
    m.tilt_deg = std::acos(std::min(1.0, cos_tilt)) * 180.0 / M_PI;
    const auto m_inv =
        core::inverse(Mat3::from_columns(g.spacing[0] * c0, g.spacing[1] * c1, m.normal));
    if (!m_inv) throw Error(Errc::BadInput, "resample input: singular in-plane direction");
    m.m_inv = *m_inv;
    m.shear = m.m_inv * c2;

    // Slice positions: given offsets, or k·Δz
    const std::int64_t nz = g.extent[2];
    if (!offsets.empty() && static_cast<std::int64_t>(offsets.size()) != nz)
        throw Error(Errc::BadInput, "resample input: " + std::to_string(offsets.size()) +
                                        " slice offsets for " + std::to_string(nz) + " slices");
    m.slices.reserve(static_cast<std::size_t>(nz));
    for (std::int64_t k = 0; k < nz; ++k) {
        const double o = offsets.empty() ? static_cast<double>(k) * g.spacing[2]
                                         : offsets[static_cast<std::size_t>(k)];
        if (!std::isfinite(o))
            throw Error(Errc::BadInput, "resample input: non-finite slice offset");
        if (std::abs(o - static_cast<double>(k) * g.spacing[2]) > 1e-3) m.regular_offsets = false;
        m.slices.push_back({k, o, o * m.shear.z});
    }
    std::stable_sort(m.slices.begin(), m.slices.end(),
                     [](const Slice& a, const Slice& b) { return a.h_mm < b.h_mm; });

    // Gaps on the normal: median, duplicates, irregularity (> 1 %), named gaps (≥ 1.5× median)
    if (nz == 1) {
        m.median_gap = m.min_gap = g.spacing[2] * m.shear.z;
        return m;
    }
    std::vector<double> gaps;
    for (std::size_t s = 0; s + 1 < m.slices.size(); ++s)
        gaps.push_back(m.slices[s + 1].h_mm - m.slices[s].h_mm);
    std::vector<double> sorted = gaps;
    std::sort(sorted.begin(), sorted.end());
    const std::size_t mid = sorted.size() / 2;
    m.median_gap = sorted.size() % 2 ? sorted[mid] : 0.5 * (sorted[mid - 1] + sorted[mid]);
    for (std::size_t s = 0; s < gaps.size(); ++s) {
        if (gaps[s] < std::max(1e-4, 1e-3 * m.median_gap))
            throw Error(Errc::BadInput, "resample input: slices " + std::to_string(m.slices[s].k) +
                                            " and " + std::to_string(m.slices[s + 1].k) +
                                            " share the position " + fmt(m.slices[s].h_mm) +
                                            " mm on the slice normal");
        if (std::abs(gaps[s] - m.median_gap) > 0.01 * m.median_gap) m.irregular = true;
        if (gaps[s] >= kNamedGapFactor * m.median_gap)
            m.gaps.push_back({m.slices[s].k, m.slices[s + 1].k, m.slices[s].h_mm,
                              m.slices[s + 1].h_mm, gaps[s], m.median_gap});
    }
    m.min_gap = m.irregular ? sorted.front() : m.median_gap;
    return m;
}

Mat3 output_direction(const StackModel& m, Orientation o) {
    switch (o) {
        case Orientation::Keep:
            return Mat3::from_columns(m.e0, m.e1, m.normal);
        case Orientation::Lps:
            return Mat3::identity();
        case Orientation::Ras:
            return Mat3::diagonal({-1.0, -1.0, 1.0});
    }
    return Mat3::identity();
}

Vec3 output_spacing(const StackModel& m, const Geometry& g, const Mat3& dir, const Spacing& sp) {
    const Vec3 own{g.spacing[0], g.spacing[1], m.min_gap};
    switch (sp.mode) {
        case Spacing::Mode::Given: {
            for (int a = 0; a < 3; ++a)
                if (!(sp.mm[a] > 0.0) || !std::isfinite(sp.mm[a]))
                    throw Error(Errc::Usage, "spacing must be finite and > 0 mm on every axis");
            return sp.mm;
        }
        case Spacing::Mode::Iso: {
            const double s = std::min({own.x, own.y, own.z});
            return {s, s, s};
        }
        case Spacing::Mode::Keep:
            break;
    }
    // Each output axis takes the spacing of the input axis (e0, e1, n) it is most aligned with
    const Vec3 in_axes[3] = {m.e0, m.e1, m.normal};
    Vec3 out;
    for (int a = 0; a < 3; ++a) {
        int best = 0;
        for (int b = 1; b < 3; ++b)
            if (std::abs(core::dot(in_axes[b], dir.column(a))) >
                std::abs(core::dot(in_axes[best], dir.column(a))))
                best = b;
        out[a] = own[best];
    }
    return out;
}

bool same_direction(const Mat3& a, const Mat3& b) {
    for (int n = 0; n < 9; ++n)
        if (std::abs(a.e[n] - b.e[n]) > 1e-9) return false;
    return true;
}

// True when resampling is the identity: regular orthonormal input, same axes, same spacing.
bool is_identity(const StackModel& m, const Geometry& g, const Mat3& dir, const Vec3& spacing) {
    if (!g.is_orthonormal(1e-6) || !m.regular_offsets || m.irregular) return false;
    if (!same_direction(core::transpose(dir) * g.direction, Mat3::identity()) &&
        !(std::abs(core::dot(dir.column(0), g.direction.column(0)) - 1.0) < 1e-9 &&
          std::abs(core::dot(dir.column(1), g.direction.column(1)) - 1.0) < 1e-9 &&
          std::abs(core::dot(dir.column(2), g.direction.column(2)) - 1.0) < 1e-9))
        return false;
    for (int a = 0; a < 3; ++a)
        if (std::abs(spacing[a] - g.spacing[a]) > 1e-6 * g.spacing[a]) return false;
    return true;
}

struct Plan {
    StackModel model;
    Geometry output;
    bool identity = false;
};

Plan make_plan(const Volume& vol, const std::vector<double>& offsets, const ResampleOptions& opt) {
    Plan p;
    p.model = make_model(vol, offsets);
    const StackModel& m = p.model;
    const Geometry& g = vol.geometry();
    const Mat3 dir = output_direction(m, opt.orientation);
    const Vec3 spacing = output_spacing(m, g, dir, opt.spacing);
    if (is_identity(m, g, dir, spacing)) {
        p.identity = true;
        p.output = g;
        return p;
    }

    // Bounding box of every slice's four corner voxel centres, in the output axes
    Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    const Vec3 c0 = g.direction.column(0), c1 = g.direction.column(1), c2 = g.direction.column(2);
    for (const Slice& s : m.slices)
        for (int ci = 0; ci < 4; ++ci) {
            const double u = (ci & 1) ? static_cast<double>(g.extent[0] - 1) : 0.0;
            const double v = (ci & 2) ? static_cast<double>(g.extent[1] - 1) : 0.0;
            const Vec3 corner =
                g.origin + (u * g.spacing[0]) * c0 + (v * g.spacing[1]) * c1 + s.offset_mm * c2;
            for (int a = 0; a < 3; ++a) {
                const double q = core::dot(corner, dir.column(a));
                lo[a] = std::min(lo[a], q);
                hi[a] = std::max(hi[a], q);
            }
        }
    Geometry out;
    out.direction = dir;
    out.spacing = spacing;
    double voxels = 1.0;
    for (int a = 0; a < 3; ++a) {
        const double cells = (hi[a] - lo[a]) / spacing[a];
        if (cells > 1e9)
            throw Error(Errc::LimitExceeded,
                        "output grid would have more than 1e9 samples along axis " +
                            std::to_string(a) + " at " + fmt(spacing[a], 4) +
                            " mm; use a coarser spacing");
        // ceil with a tolerance of 1/100 voxel, so a grid that already fits is not widened by
        // rounding nor by a near-aligned input (a 2.7e-5 direction component spreads the box by
        // ~0.002 voxel): the same extent for every output orientation (issue 18)
        out.extent[a] = static_cast<std::int64_t>(std::ceil(cells - 0.01)) + 1;
        voxels *= static_cast<double>(out.extent[a]);
    }
    if (voxels > static_cast<double>(core::kMaxVoxels))
        throw Error(Errc::LimitExceeded, "output grid " + std::to_string(out.extent[0]) + "x" +
                                             std::to_string(out.extent[1]) + "x" +
                                             std::to_string(out.extent[2]) +
                                             " exceeds the limit of 2^31 voxels; use a "
                                             "coarser spacing");
    out.origin = lo[0] * dir.column(0) + lo[1] * dir.column(1) + lo[2] * dir.column(2);
    p.output = out;
    return p;
}

// ---- The exact nearest / linear path -------------------------------------------------------

template <class T>
bool excluded(T value, const std::optional<double>& padding) noexcept {
    if constexpr (std::is_floating_point_v<T>)
        if (value != value) return true;  // NaN never blends (SPEC §9)
    return padding && static_cast<double>(value) == *padding;
}

template <class U>
U store(double v) noexcept {
    if constexpr (std::is_same_v<U, std::int16_t>) {
        // Round half away from zero without a libm call; convex blends of int16 stay in range
        const double r = v + (v >= 0.0 ? 0.5 : -0.5);
        return static_cast<std::int16_t>(std::clamp(r, -32768.0, 32767.0));
    } else {
        return static_cast<float>(v);
    }
}

// The input's in-plane grid: extent, last index and voxels per slice
struct SliceGrid {
    std::int64_t ex, ey;
    double max_u, max_v;
    std::size_t slice_size;
};

// The sorted slices s0 < s1 around a height h and the weight f of s1; -1 for none. Within
// half an end gap beyond the first or last slice that slice alone is used (with weight
// 1 − beyond); further out `outside` is set.
struct Bracket {
    std::int64_t s0 = -1, s1 = -1;
    double f = 0.0;
    bool outside = false;
};

// Bracket h between sorted slices s and s+1 (walk from the previous voxel's slot `hint`).
// This and the two taps below run per output voxel: always inlined into run_exact's loop.
[[gnu::always_inline]] inline Bracket bracket(const StackModel& m, double h, std::int64_t& hint,
                                              double end_gap_lo, double end_gap_hi) {
    const std::int64_t ns = static_cast<std::int64_t>(m.slices.size());
    Bracket b;
    if (h < m.slices[0].h_mm) {
        const double beyond = (m.slices[0].h_mm - h) / end_gap_lo;
        if (beyond > 0.5) {
            b.outside = true;
            return b;
        }
        b.s1 = 0, b.f = 1.0 - beyond;
    } else if (h > m.slices[ns - 1].h_mm) {
        const double beyond = (h - m.slices[ns - 1].h_mm) / end_gap_hi;
        if (beyond > 0.5) {
            b.outside = true;
            return b;
        }
        b.s0 = ns - 1, b.f = beyond;
    } else if (ns == 1) {
        b.s0 = 0;
    } else {
        while (hint > 0 && m.slices[hint].h_mm > h) --hint;
        while (hint < ns - 2 && m.slices[hint + 1].h_mm <= h) ++hint;
        b.s0 = hint, b.s1 = hint + 1;
        b.f = (h - m.slices[b.s0].h_mm) / (m.slices[b.s1].h_mm - m.slices[b.s0].h_mm);
        if (b.f >= 1.0) b.s0 = b.s1, b.s1 = -1, b.f = 0.0;
    }
    return b;
}

// Nearest slice (ties to the lower one), nearest pixel in it
template <class T, class U>
[[gnu::always_inline]] inline U nearest_value(const StackModel& m, std::span<const T> in,
                                              const SliceGrid& sg, const Bracket& b, const Vec3& r,
                                              U pad_out, const std::optional<double>& padding) {
    const std::int64_t s = (b.s1 < 0 || (b.s0 >= 0 && b.f <= 0.5)) ? b.s0 : b.s1;
    const Slice& sl = m.slices[static_cast<std::size_t>(s)];
    const double u = r.x - sl.offset_mm * m.shear.x, v = r.y - sl.offset_mm * m.shear.y;
    if (!(u >= -0.5 && u < sg.max_u + 0.5 && v >= -0.5 && v < sg.max_v + 0.5)) return pad_out;
    const auto iu = static_cast<std::int64_t>(u + 0.5), iv = static_cast<std::int64_t>(v + 0.5);
    const T val = in[static_cast<std::size_t>(sl.k) * sg.slice_size +
                     static_cast<std::size_t>(iv * sg.ex + iu)];
    return excluded(val, padding) ? pad_out : store<U>(static_cast<double>(val));
}

// Bilinear in slice s at its own position, weighted wz, into acc and wsum; excluded and
// out-of-slice taps drop out (the caller renormalises)
template <class T>
[[gnu::always_inline]] inline void add_bilinear(const StackModel& m, std::span<const T> in,
                                                const SliceGrid& sg, std::int64_t s, double wz,
                                                const Vec3& r, const std::optional<double>& padding,
                                                double& acc, double& wsum) {
    if (s < 0 || wz <= 0.0) return;
    const std::int64_t ex = sg.ex, ey = sg.ey;
    const Slice& sl = m.slices[static_cast<std::size_t>(s)];
    const double u = r.x - sl.offset_mm * m.shear.x, v = r.y - sl.offset_mm * m.shear.y;
    if (!(u > -1.0 && u < sg.max_u + 1.0 && v > -1.0 && v < sg.max_v + 1.0)) return;
    // floor() without a libm call: u, v > −1, so truncating u + 1 is floor(u) + 1
    const auto i0 = static_cast<std::int64_t>(u + 1.0) - 1;
    const auto j0 = static_cast<std::int64_t>(v + 1.0) - 1;
    const double fu = u - static_cast<double>(i0), fv = v - static_cast<double>(j0);
    const T* base = in.data() + static_cast<std::size_t>(sl.k) * sg.slice_size;
    // Fast path: all four taps inside the slice and none excluded
    if (i0 >= 0 && j0 >= 0 && i0 + 1 < ex && j0 + 1 < ey) {
        const T* p = base + j0 * ex + i0;
        const T t00 = p[0], t10 = p[1], t01 = p[ex], t11 = p[ex + 1];
        if (!excluded(t00, padding) && !excluded(t10, padding) && !excluded(t01, padding) &&
            !excluded(t11, padding)) {
            acc += wz * ((1.0 - fv) * ((1.0 - fu) * double(t00) + fu * double(t10)) +
                         fv * ((1.0 - fu) * double(t01) + fu * double(t11)));
            wsum += wz;
            return;
        }
    }
    const double wu[2] = {1.0 - fu, fu}, wv[2] = {1.0 - fv, fv};
    for (int dj = 0; dj < 2; ++dj) {
        const std::int64_t jj = j0 + dj;
        if (wv[dj] == 0.0 || jj < 0 || jj >= ey) continue;
        for (int di = 0; di < 2; ++di) {
            const std::int64_t ii = i0 + di;
            if (wu[di] == 0.0 || ii < 0 || ii >= ex) continue;
            const T val = base[jj * ex + ii];
            if (excluded(val, padding)) continue;
            const double w = wz * wu[di] * wv[dj];
            acc += w * static_cast<double>(val);
            wsum += w;
        }
    }
}

// Resamples `m` onto geometry `out` (any direction; also used to regularise before ITK).
template <class T, class U>
void run_exact(const StackModel& m, std::span<const T> in, std::span<U> dst, const Geometry& out,
               bool nearest, double pad, const std::optional<double>& padding, int threads) {
    const Geometry& g = m.volume->geometry();
    const std::int64_t ex = g.extent[0], ey = g.extent[1];
    const SliceGrid sg{ex, ey, static_cast<double>(ex - 1), static_cast<double>(ey - 1),
                       static_cast<std::size_t>(ex * ey)};
    const std::int64_t ns = static_cast<std::int64_t>(m.slices.size());
    // Output index → r = (u₀, v₀, h): one affine, evaluated per voxel from its index (exact)
    const core::Affine to_patient = out.index_to_patient();
    const Mat3 a_lin = m.m_inv * to_patient.linear;
    const Vec3 a_t = m.m_inv * (to_patient.translation - m.origin);
    const double end_gap_lo = ns > 1 ? m.slices[1].h_mm - m.slices[0].h_mm : m.median_gap;
    const double end_gap_hi = ns > 1 ? m.slices[ns - 1].h_mm - m.slices[ns - 2].h_mm : m.median_gap;
    const U pad_out = store<U>(pad);

    core::parallel_for(out.extent[1] * out.extent[2], threads, [&](std::int64_t row) {
        const std::int64_t j = row % out.extent[1], k = row / out.extent[1];
        U* o = dst.data() + static_cast<std::size_t>(row * out.extent[0]);
        // The row's first slot by binary search; along the row h changes slowly, so walk from it
        const double h_row =
            (a_lin * Vec3{0.0, static_cast<double>(j), static_cast<double>(k)} + a_t).z;
        std::int64_t hint = std::clamp<std::int64_t>(
            std::upper_bound(m.slices.begin(), m.slices.end(), h_row,
                             [](double h, const Slice& sl) { return h < sl.h_mm; }) -
                m.slices.begin() - 1,
            0, std::max<std::int64_t>(ns - 2, 0));
        for (std::int64_t i = 0; i < out.extent[0]; ++i) {
            const Vec3 r = a_lin * Vec3{static_cast<double>(i), static_cast<double>(j),
                                        static_cast<double>(k)} +
                           a_t;
            const Bracket b = bracket(m, r.z, hint, end_gap_lo, end_gap_hi);
            if (b.outside) {
                o[i] = pad_out;
                continue;
            }
            if (nearest) {
                o[i] = nearest_value<T, U>(m, in, sg, b, r, pad_out, padding);
                continue;
            }
            // Linear: bilinear in each bracketing slice at its own position, linear between;
            // excluded and out-of-slice taps drop out and the rest are renormalised
            double acc = 0.0, wsum = 0.0;
            add_bilinear<T>(m, in, sg, b.s0, 1.0 - b.f, r, padding, acc, wsum);
            add_bilinear<T>(m, in, sg, b.s1, b.f, r, padding, acc, wsum);
            // Half of the interpolation weight must come from acquired, unpadded voxels
            o[i] = wsum >= 0.5 ? store<U>(wsum == 1.0 ? acc : acc / wsum) : pad_out;
        }
    });
}

template <class T, class U>
void run_exact_typed(const StackModel& m, Volume& dst, const Geometry& out, bool nearest,
                     double pad, const std::optional<double>& padding, int threads) {
    std::span<const T> in;
    if constexpr (std::is_same_v<T, std::int16_t>)
        in = m.volume->int16();
    else
        in = m.volume->float32();
    std::span<U> o;
    if constexpr (std::is_same_v<U, std::int16_t>)
        o = dst.int16();
    else
        o = dst.float32();
    run_exact<T, U>(m, in, o, out, nearest, pad, padding, threads);
}

Volume resample_exact(const StackModel& m, const Geometry& out, bool nearest, bool float_out,
                      double pad, const std::optional<double>& padding, int threads) {
    const bool in16 = m.volume->type() == core::VoxelType::Int16;
    Volume dst = float_out || !in16 ? Volume::make_float(out) : Volume::make_int16(out);
    if (in16 && !float_out)
        run_exact_typed<std::int16_t, std::int16_t>(m, dst, out, nearest, pad, padding, threads);
    else if (in16)
        run_exact_typed<std::int16_t, float>(m, dst, out, nearest, pad, padding, threads);
    else
        run_exact_typed<float, float>(m, dst, out, nearest, pad, padding, threads);
    return dst;
}

// The identity: the voxels themselves; excluded voxels become the pad value.
Volume apply_identity(Volume v, const ResampleOptions& opt) {
    if (v.type() == core::VoxelType::Int16) {
        if (opt.padding_value)
            for (auto& x : v.int16())
                if (excluded(x, opt.padding_value)) x = store<std::int16_t>(opt.pad_hu);
    } else {
        for (auto& x : v.float32())
            if (excluded(x, opt.padding_value)) x = static_cast<float>(opt.pad_hu);
    }
    return v;
}

// The output became float32 because the pad is no int16 value: recorded and warned
void note_promotion(ResampleResult& r, double pad_hu) {
    r.transform.float_output = true;
    r.warnings.push_back("pad " + fmt(pad_hu) +
                         " HU is not an int16 value: output promoted to float32");
}

// The transform of a plan (grids, slice model, gaps) and the gap warnings, before any voxel
ResampleResult describe(const Volume& vol, const Plan& plan, const ResampleOptions& opt) {
    const StackModel& m = plan.model;
    ResampleResult r;
    ResampleTransform& t = r.transform;
    t.input = vol.geometry();
    t.output = plan.output;
    t.interpolator = opt.interpolator;
    t.orientation = opt.orientation;
    t.spacing = opt.spacing;
    t.pad_hu = opt.pad_hu;
    t.padding_value = opt.padding_value;
    t.slice_normal = m.normal;
    t.tilt_deg = m.tilt_deg;
    t.irregular = m.irregular;
    t.median_slice_spacing_mm = m.median_gap;
    t.slice_positions_mm.resize(m.slices.size());
    for (const Slice& s : m.slices) t.slice_positions_mm[static_cast<std::size_t>(s.k)] = s.h_mm;
    t.gaps = m.gaps;
    t.output_index_to_input_index =
        core::compose(vol.geometry().patient_to_index(), plan.output.index_to_patient());
    for (const SliceGap& gap : m.gaps)
        r.warnings.push_back(
            "gap of " + fmt(gap.gap_mm) + " mm between slices " + std::to_string(gap.after_slice) +
            " and " + std::to_string(gap.next_slice) + " (at " + fmt(gap.from_mm) + " and " +
            fmt(gap.to_mm) + " mm on the slice normal), " + fmt(gap.gap_mm / gap.median_mm, 2) +
            "x the median " + fmt(gap.median_mm) + " mm: filled by interpolation");
    return r;
}

// Identity: no interpolation at all, so the output is bit-identical (a pad an int16 cannot
// hold with a padding value makes it float32 first)
void copy_identity(ResampleResult& r, const Volume& vol, Volume* movable, bool promote_pad,
                   const ResampleOptions& opt) {
    r.transform.engine = "copy";
    if (promote_pad && opt.padding_value) {
        Volume f = Volume::make_float(vol.geometry());
        std::transform(vol.int16().begin(), vol.int16().end(), f.float32().begin(),
                       [](std::int16_t x) { return float(x); });
        note_promotion(r, opt.pad_hu);
        r.volume = apply_identity(std::move(f), opt);
        return;
    }
    r.volume = apply_identity(movable ? std::move(*movable) : vol, opt);
}

// B-spline / sinc through ITK on a regular float grid. An irregular stack is first made
// regular along its own (sheared) slice axis at the smallest gap, with the exact linear path.
Volume regular_float_input(ResampleResult& r, const Volume& vol, const StackModel& m,
                           const ResampleOptions& opt, int threads) {
    const Geometry& g = vol.geometry();
    Volume regular;
    if (m.irregular || !m.regular_offsets) {
        Geometry reg = g;
        const double step = m.min_gap / m.shear.z;  // mm along c2
        const double o_lo = m.slices.front().offset_mm, o_hi = m.slices.back().offset_mm;
        reg.origin = g.origin + o_lo * g.direction.column(2);
        reg.spacing[2] = step;
        reg.extent[2] = static_cast<std::int64_t>(std::ceil((o_hi - o_lo) / step - 1e-6)) + 1;
        core::validate(reg, "regularised input");
        regular = resample_exact(m, reg, false, true, opt.pad_hu, opt.padding_value, threads);
        r.transform.regularised_before_itk = true;
        r.warnings.push_back("irregular slices regularised with linear interpolation at " +
                             fmt(m.min_gap) + " mm before " + to_string(opt.interpolator));
    } else {
        regular = vol.type() == core::VoxelType::Float32 ? vol : Volume::make_float(g);
        if (vol.type() == core::VoxelType::Int16)
            std::transform(vol.int16().begin(), vol.int16().end(), regular.float32().begin(),
                           [](std::int16_t x) { return float(x); });
        // ITK cannot mask: excluded voxels take the pad value (their influence is limited to the
        // kernel support near the field-of-view edge)
        for (auto& x : regular.float32())
            if (excluded(x, opt.padding_value)) x = static_cast<float>(opt.pad_hu);
    }
    return regular;
}

ResampleResult resample_impl(const Volume& vol, const std::vector<double>& offsets, Volume* movable,
                             const ResampleOptions& opt) {
    if (!std::isfinite(opt.pad_hu)) throw Error(Errc::Usage, "pad value must be finite");
    if (opt.threads < 0) throw Error(Errc::Usage, "threads must be >= 0");
    const int threads = opt.threads > 0 ? opt.threads : core::default_thread_count();
    Plan plan = make_plan(vol, offsets, opt);
    const StackModel& m = plan.model;
    ResampleResult r = describe(vol, plan, opt);
    ResampleTransform& t = r.transform;

    // A pad an int16 output cannot hold (40000, 0.5) promotes the output to float32, so the
    // value recorded in the transform is the value written (issue 18)
    const bool promote_pad =
        vol.type() == core::VoxelType::Int16 &&
        !(opt.pad_hu == std::round(opt.pad_hu) && opt.pad_hu >= -32768.0 && opt.pad_hu <= 32767.0);

    if (plan.identity) {
        copy_identity(r, vol, movable, promote_pad, opt);
        return r;
    }
    if (m.tilt_deg > 1e-3)
        r.warnings.push_back("de-sheared a gantry tilt of " + fmt(m.tilt_deg, 2) + " degrees");

    if (opt.interpolator == Interpolator::Nearest || opt.interpolator == Interpolator::Linear) {
        const bool nearest = opt.interpolator == Interpolator::Nearest;
        t.engine = nearest ? "planecast-nearest" : "planecast-linear";
        if (promote_pad) note_promotion(r, opt.pad_hu);
        r.volume = resample_exact(m, plan.output, nearest, promote_pad, opt.pad_hu,
                                  opt.padding_value, threads);
        return r;
    }
    const Volume regular = regular_float_input(r, vol, m, opt, threads);
    t.engine = opt.interpolator == Interpolator::BSpline ? "itk-bspline3" : "itk-windowed-sinc";
    t.float_output = vol.type() == core::VoxelType::Int16;
    if (t.float_output)
        r.warnings.push_back(std::string(to_string(opt.interpolator)) +
                             " overshoots the input range: output promoted to float32");
    r.volume = detail::itk_resample(regular, plan.output, opt.interpolator, opt.pad_hu, threads);
    return r;
}

}  // namespace

std::optional<Interpolator> parse_interpolator(std::string_view name) noexcept {
    if (name == "nearest") return Interpolator::Nearest;
    if (name == "linear") return Interpolator::Linear;
    if (name == "bspline") return Interpolator::BSpline;
    if (name == "sinc") return Interpolator::Sinc;
    return std::nullopt;
}

const char* to_string(Interpolator i) noexcept {
    switch (i) {
        case Interpolator::Nearest:
            return "nearest";
        case Interpolator::Linear:
            return "linear";
        case Interpolator::BSpline:
            return "bspline";
        case Interpolator::Sinc:
            return "sinc";
    }
    return "?";
}

ResampleOptions resample_options(const std::string& spacing, const std::string& interp,
                                 const std::string& orient, double pad,
                                 std::optional<double> padding_value, int threads) {
    ResampleOptions o;
    const auto sp = parse_spacing(spacing);
    if (!sp)
        throw Error(Errc::Usage,
                    "--spacing " + spacing + ": expected keep, iso or SX,SY,SZ with each > 0 mm");
    o.spacing = *sp;
    const auto ip = parse_interpolator(interp);
    if (!ip)
        throw Error(Errc::Usage,
                    "--interp " + interp + ": expected nearest, linear, bspline or sinc");
    o.interpolator = *ip;
    const auto orr = parse_orientation(orient);
    if (!orr) throw Error(Errc::Usage, "--orient " + orient + ": expected keep, lps or ras");
    o.orientation = *orr;
    if (!std::isfinite(pad)) throw Error(Errc::Usage, "--pad must be a finite HU value");
    o.pad_hu = pad;
    o.padding_value = padding_value;
    if (threads < 0) throw Error(Errc::Usage, "--threads must be >= 0");
    o.threads = threads;
    return o;
}

std::optional<Orientation> parse_orientation(std::string_view name) noexcept {
    if (name == "keep") return Orientation::Keep;
    if (name == "lps") return Orientation::Lps;
    if (name == "ras") return Orientation::Ras;
    return std::nullopt;
}

const char* to_string(Orientation o) noexcept {
    switch (o) {
        case Orientation::Keep:
            return "keep";
        case Orientation::Lps:
            return "lps";
        case Orientation::Ras:
            return "ras";
    }
    return "?";
}

std::optional<Spacing> parse_spacing(std::string_view text) noexcept {
    if (text == "keep") return Spacing{};
    if (text == "iso") return Spacing{Spacing::Mode::Iso, {}};
    Spacing s{Spacing::Mode::Given, {}};
    for (int a = 0; a < 3; ++a) {
        const std::size_t comma = text.find(',');
        if ((a < 2) != (comma != std::string_view::npos)) return std::nullopt;
        const std::string part(text.substr(0, comma));
        if (part.empty()) return std::nullopt;
        char* end = nullptr;
        const double v = std::strtod(part.c_str(), &end);
        if (end != part.c_str() + part.size() || !std::isfinite(v) || !(v > 0.0))
            return std::nullopt;
        s.mm[a] = v;
        text = a < 2 ? text.substr(comma + 1) : std::string_view{};
    }
    return s;
}

std::vector<double> slice_offsets_from_positions(const Geometry& g,
                                                 const std::vector<Vec3>& positions) {
    if (static_cast<std::int64_t>(positions.size()) != g.extent[2])
        throw Error(Errc::BadInput, "stack: " + std::to_string(positions.size()) +
                                        " slice positions for " + std::to_string(g.extent[2]) +
                                        " slices");
    const Vec3 c2 = core::normalized(g.direction.column(2));
    // Half a pixel: above what rounding of stored positions reaches (docs/dicom.md), below
    // anything visible
    const double tol = 0.5 * std::min(g.spacing[0], g.spacing[1]);
    std::vector<double> offsets;
    offsets.reserve(positions.size());
    for (std::size_t k = 0; k < positions.size(); ++k) {
        const Vec3 d = positions[k] - g.origin;
        const double o = core::dot(d, c2);
        if (core::norm(d - o * c2) > tol)
            throw Error(Errc::BadInput, "stack: slice " + std::to_string(k) + " lies " +
                                            fmt(core::norm(d - o * c2)) +
                                            " mm off the stack's slice axis");
        offsets.push_back(o);
    }
    return offsets;
}

Stack stack_from_positions(Volume volume, const std::vector<Vec3>& positions) {
    Stack s;
    s.slice_offsets_mm = slice_offsets_from_positions(volume.geometry(), positions);
    s.volume = std::move(volume);
    return s;
}

Geometry plan_output_geometry(const Stack& in, const ResampleOptions& options) {
    return make_plan(in.volume, in.slice_offsets_mm, options).output;
}

ResampleResult resample(const Stack& in, const ResampleOptions& options) {
    return resample_impl(in.volume, in.slice_offsets_mm, nullptr, options);
}

ResampleResult resample(Stack&& in, const ResampleOptions& options) {
    return resample_impl(in.volume, in.slice_offsets_mm, &in.volume, options);
}

ResampleResult resample(const Volume& in, const ResampleOptions& options) {
    static const std::vector<double> regular;
    return resample_impl(in, regular, nullptr, options);
}

std::string to_json(const ResampleResult& result) {
    using nlohmann::json;
    const ResampleTransform& t = result.transform;
    auto vec = [](const Vec3& v) { return json::array({v.x, v.y, v.z}); };
    auto geom = [&](const Geometry& g) {
        json d = json::array();
        for (int c = 0; c < 3; ++c) d.push_back(vec(g.direction.column(c)));
        return json{{"extent", {g.extent[0], g.extent[1], g.extent[2]}},
                    {"spacing_mm", vec(g.spacing)},
                    {"origin_lps_mm", vec(g.origin)},
                    {"direction_columns_lps", d}};
    };
    json affine;
    for (int r = 0; r < 3; ++r)
        affine.push_back({t.output_index_to_input_index.linear(r, 0),
                          t.output_index_to_input_index.linear(r, 1),
                          t.output_index_to_input_index.linear(r, 2),
                          t.output_index_to_input_index.translation[r]});
    json gaps = json::array();
    for (const SliceGap& g : t.gaps)
        gaps.push_back({{"after_slice", g.after_slice},
                        {"next_slice", g.next_slice},
                        {"from_mm", g.from_mm},
                        {"to_mm", g.to_mm},
                        {"gap_mm", g.gap_mm},
                        {"median_mm", g.median_mm}});
    const char* spacing_mode = t.spacing.mode == Spacing::Mode::Keep  ? "keep"
                               : t.spacing.mode == Spacing::Mode::Iso ? "iso"
                                                                      : "given";
    json j{{"step", "resample"},
           {"engine", t.engine},
           {"interpolator", to_string(t.interpolator)},
           {"orientation", to_string(t.orientation)},
           {"spacing", spacing_mode},
           {"pad_hu", t.pad_hu},
           {"padding_value", t.padding_value ? json(*t.padding_value) : json(nullptr)},
           {"input", geom(t.input)},
           {"output", geom(t.output)},
           {"output_voxel_type", to_string(result.volume.type())},
           {"float_output_promoted", t.float_output},
           {"slice_normal_lps", vec(t.slice_normal)},
           {"tilt_deg", t.tilt_deg},
           {"irregular", t.irregular},
           {"regularised_before_itk", t.regularised_before_itk},
           {"median_slice_spacing_mm", t.median_slice_spacing_mm},
           {"slice_positions_mm", t.slice_positions_mm},
           {"gaps", gaps},
           {"output_index_to_input_index", affine},
           {"warnings", result.warnings}};
    return j.dump(2);
}

}  // namespace planecast::volume
