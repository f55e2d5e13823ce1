// SPDX-License-Identifier: Apache-2.0 — libs/qc/src/body_mask.cpp: threshold, per-slice opening,
// 3-D largest component, regrowth inside the threshold, per-slice hole filling.
#include <algorithm>
#include <cmath>

#include <planecast/qc/body_mask.hpp>

namespace planecast::qc {
namespace {

using Plane = std::vector<std::uint8_t>;

// Box filter on one binary plane through an integral image: erode (all set) or dilate (any set)
Plane box_filter(const Plane& in, std::int64_t nx, std::int64_t ny, std::int64_t rx,
                 std::int64_t ry, bool erode) {
    std::vector<std::int32_t> s(static_cast<std::size_t>((nx + 1) * (ny + 1)), 0);
    for (std::int64_t j = 0; j < ny; ++j)
        for (std::int64_t i = 0; i < nx; ++i)
            s[(j + 1) * (nx + 1) + i + 1] = in[j * nx + i] + s[j * (nx + 1) + i + 1] +
                                            s[(j + 1) * (nx + 1) + i] - s[j * (nx + 1) + i];
    Plane out(in.size(), 0);
    for (std::int64_t j = 0; j < ny; ++j)
        for (std::int64_t i = 0; i < nx; ++i) {
            const std::int64_t i0 = i - rx, i1 = i + rx + 1, j0 = j - ry, j1 = j + ry + 1;
            const std::int64_t ci0 = std::max<std::int64_t>(0, i0), ci1 = std::min(nx, i1);
            const std::int64_t cj0 = std::max<std::int64_t>(0, j0), cj1 = std::min(ny, j1);
            const std::int64_t sum = s[cj1 * (nx + 1) + ci1] - s[cj0 * (nx + 1) + ci1] -
                                     s[cj1 * (nx + 1) + ci0] + s[cj0 * (nx + 1) + ci0];
            out[j * nx + i] = erode ? sum == (i1 - i0) * (j1 - j0) : sum > 0;
        }
    return out;
}

// The largest 6-connected component of `m`
std::vector<std::uint8_t> largest_component(const std::vector<std::uint8_t>& m,
                                            const std::array<std::int64_t, 3>& e) {
    std::vector<std::int32_t> label(m.size(), 0);
    std::vector<std::int64_t> sizes{0}, stack;
    const std::int64_t plane = e[0] * e[1];
    for (std::size_t start = 0; start < m.size(); ++start) {
        if (!m[start] || label[start]) continue;
        const auto id = static_cast<std::int32_t>(sizes.size());
        std::int64_t n = 0;
        label[start] = id;
        stack.assign(1, static_cast<std::int64_t>(start));
        while (!stack.empty()) {
            const std::int64_t p = stack.back();
            stack.pop_back();
            ++n;
            const std::int64_t i = p % e[0], j = (p / e[0]) % e[1], k = p / plane;
            const std::int64_t nb[6][3] = {{i - 1, j, k}, {i + 1, j, k}, {i, j - 1, k},
                                           {i, j + 1, k}, {i, j, k - 1}, {i, j, k + 1}};
            for (const auto& q : nb) {
                if (q[0] < 0 || q[1] < 0 || q[2] < 0 || q[0] >= e[0] || q[1] >= e[1] ||
                    q[2] >= e[2])
                    continue;
                const std::int64_t r = (q[2] * e[1] + q[1]) * e[0] + q[0];
                if (m[r] && !label[r]) label[r] = id, stack.push_back(r);
            }
        }
        sizes.push_back(n);
    }
    const auto best =
        static_cast<std::int32_t>(std::max_element(sizes.begin(), sizes.end()) - sizes.begin());
    std::vector<std::uint8_t> out(m.size(), 0);
    if (best == 0) return out;
    for (std::size_t i = 0; i < m.size(); ++i) out[i] = label[i] == best;
    return out;
}

// Background reachable from the plane's border (4-connected) stays out; the rest is body
void fill_holes(Plane& p, std::int64_t nx, std::int64_t ny) {
    Plane outside(p.size(), 0);
    std::vector<std::int64_t> stack;
    const auto push = [&](std::int64_t i, std::int64_t j) {
        if (i < 0 || j < 0 || i >= nx || j >= ny) return;
        const std::int64_t r = j * nx + i;
        if (!p[r] && !outside[r]) outside[r] = 1, stack.push_back(r);
    };
    for (std::int64_t i = 0; i < nx; ++i) push(i, 0), push(i, ny - 1);
    for (std::int64_t j = 0; j < ny; ++j) push(0, j), push(nx - 1, j);
    while (!stack.empty()) {
        const std::int64_t r = stack.back();
        stack.pop_back();
        const std::int64_t i = r % nx, j = r / nx;
        push(i - 1, j), push(i + 1, j), push(i, j - 1), push(i, j + 1);
    }
    for (std::size_t r = 0; r < p.size(); ++r) p[r] = !outside[r];
}

}  // namespace

BodyMask body_mask(const core::Volume& v, const BodyMaskOptions& o) {
    const auto& g = v.geometry();
    const auto& e = g.extent;
    const std::int64_t nx = e[0], ny = e[1], plane = nx * ny;
    const auto rx = static_cast<std::int64_t>(std::lround(o.opening_mm / g.spacing.x));
    const auto ry = static_cast<std::int64_t>(std::lround(o.opening_mm / g.spacing.y));
    std::vector<std::uint8_t> above(v.size(), 0), opened(v.size(), 0);
    for (std::int64_t k = 0; k < e[2]; ++k) {
        Plane p(static_cast<std::size_t>(plane));
        for (std::int64_t j = 0; j < ny; ++j)
            for (std::int64_t i = 0; i < nx; ++i)
                p[j * nx + i] = v.at(i, j, k) > o.air_threshold_hu;
        std::copy(p.begin(), p.end(), above.begin() + k * plane);
        const Plane op = box_filter(box_filter(p, nx, ny, rx, ry, true), nx, ny, rx, ry, false);
        std::copy(op.begin(), op.end(), opened.begin() + k * plane);
    }
    std::vector<std::uint8_t> body = largest_component(opened, e);
    BodyMask m;
    m.inside.assign(v.size(), 0);
    for (std::int64_t k = 0; k < e[2]; ++k) {
        Plane p(body.begin() + k * plane, body.begin() + (k + 1) * plane);
        // Grown back geodesically (one pixel per step, only into voxels above the threshold)
        // for o.regrow_mm: thin parts of the body (skull, skin folds) come back, a table
        // further than that along thin contacts does not
        const auto steps = static_cast<int>(std::lround(o.regrow_mm / g.spacing.x));
        for (int t = 0; t < steps; ++t) {
            p = box_filter(p, nx, ny, 1, 1, false);
            for (std::int64_t r = 0; r < plane; ++r) p[r] = p[r] && above[k * plane + r];
        }
        fill_holes(p, nx, ny);
        std::copy(p.begin(), p.end(), m.inside.begin() + k * plane);
    }
    for (std::size_t r = 0; r < m.inside.size(); ++r) {
        m.voxels += m.inside[r];
        m.removed_voxels += above[r] && !m.inside[r];
    }
    return m;
}

core::Volume masked_copy(const core::Volume& v, const BodyMask& mask, double outside) {
    core::Volume out = v;
    if (out.type() == core::VoxelType::Int16) {
        auto d = out.int16();
        const auto o = static_cast<std::int16_t>(std::clamp(outside, -32768.0, 32767.0));
        for (std::size_t r = 0; r < d.size(); ++r)
            if (!mask.inside[r]) d[r] = o;
    } else {
        auto d = out.float32();
        for (std::size_t r = 0; r < d.size(); ++r)
            if (!mask.inside[r]) d[r] = static_cast<float>(outside);
    }
    return out;
}

}  // namespace planecast::qc
