// SPDX-License-Identifier: Apache-2.0 — libs/phantom/src/model_bvh.cpp: painting structures, the
// bounding-volume hierarchy over their boxes, and front-to-back compositing of a Model.
#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>

#include "model_node.hpp"

#include <planecast/core/check.hpp>
#include <planecast/phantom/model.hpp>
#include <planecast/phantom/phantom.hpp>

namespace planecast::phantom {

using core::Vec3;

std::size_t Model::paint(Id root, double hu, std::string name) {
    PLANECAST_CHECK(!finished_ && root >= 0 && std::size_t(root) < nodes_.size());
    paints_.push_back({root, hu, std::move(name), nodes_[std::size_t(root)].box});
    return paints_.size() - 1;
}

void Model::clip(std::size_t first, Id with) {
    for (std::size_t i = first; i < paints_.size(); ++i) {
        paints_[i].root = intersect(paints_[i].root, with);
        paints_[i].box = nodes_[std::size_t(paints_[i].root)].box;
    }
}

void Model::set_envelope(Id envelope, double slack_mm, Id core) {
    PLANECAST_CHECK(!finished_ && envelope >= 0 && std::size_t(envelope) < nodes_.size());
    PLANECAST_CHECK(core < 0 || std::size_t(core) < nodes_.size());
    envelope_ = envelope;
    core_ = core;
    envelope_limit_ = kEdgeHalfWidthMm + slack_mm;
}

namespace {
constexpr double kCellMm = 4.0;
}

void Model::build_envelope_grid() {
    if (envelope_ < 0) return;
    grid_box_ = nodes_[std::size_t(envelope_)].box.grown(envelope_limit_ - kEdgeHalfWidthMm);
    std::int64_t cells = 1;
    for (int k = 0; k < 3; ++k) {
        grid_n_[k] =
            static_cast<std::int64_t>(std::ceil((grid_box_.hi[k] - grid_box_.lo[k]) / kCellMm)) + 1;
        cells *= grid_n_[k];
    }
    grid_outside_.assign(static_cast<std::size_t>(cells), 0);
    std::size_t i = 0;
    for (std::int64_t z = 0; z < grid_n_[2]; ++z)
        for (std::int64_t y = 0; y < grid_n_[1]; ++y)
            for (std::int64_t x = 0; x < grid_n_[0]; ++x, ++i) {
                const Vec3 lo = grid_box_.lo + kCellMm * Vec3{double(x), double(y), double(z)};
                const Aabb cell{lo, lo + Vec3{kCellMm, kCellMm, kCellMm}};
                grid_outside_[i] = lower_bound(envelope_, cell) >= envelope_limit_  ? 1
                                   : upper_bound(envelope_, cell) < envelope_limit_ ? 2
                                                                                    : 0;
            }
}

void Model::finish() {
    PLANECAST_CHECK(!finished_);
    finished_ = true;
    build_envelope_grid();
    for (const Paint& s : paints_) boxes_.push_back(s.box);
    order_.resize(paints_.size());
    std::iota(order_.begin(), order_.end(), 0u);
    if (paints_.empty()) return;
    constexpr std::uint32_t kLeaf = 2;
    // Median split on the widest axis of the boxes' centres.
    std::function<std::int32_t(std::uint32_t, std::uint32_t)> build = [&](std::uint32_t first,
                                                                          std::uint32_t count) {
        BvhNode n;
        Aabb centres;
        for (std::uint32_t i = first; i < first + count; ++i) {
            const Aabb& b = paints_[order_[i]].box;
            n.box.add(b);
            centres.add(0.5 * (b.lo + b.hi));
        }
        const std::int32_t self = static_cast<std::int32_t>(bvh_.size());
        bvh_.push_back(n);
        if (count <= kLeaf) {
            bvh_[std::size_t(self)].first = first;
            bvh_[std::size_t(self)].count = count;
            return self;
        }
        const Vec3 ext = centres.hi - centres.lo;
        const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
        const std::uint32_t half = count / 2;
        std::nth_element(order_.begin() + first, order_.begin() + first + half,
                         order_.begin() + first + count, [&](std::uint32_t a, std::uint32_t b) {
                             const Aabb& x = paints_[a].box;
                             const Aabb& y = paints_[b].box;
                             return x.lo[axis] + x.hi[axis] < y.lo[axis] + y.hi[axis];
                         });
        const std::int32_t left = build(first, half);
        const std::int32_t right = build(first + half, count - half);
        bvh_[std::size_t(self)].left = left;
        bvh_[std::size_t(self)].right = right;
        return self;
    };
    build(0, static_cast<std::uint32_t>(paints_.size()));
}

void Model::query(const Aabb& box, std::vector<std::uint32_t>& out) const {
    out.clear();
    if (bvh_.empty()) return;
    std::int32_t stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const BvhNode& n = bvh_[std::size_t(stack[--top])];
        if (!n.box.overlaps(box)) continue;
        if (n.left < 0) {
            for (std::uint32_t i = n.first; i < n.first + n.count; ++i)
                if (paints_[order_[i]].box.overlaps(box)) out.push_back(order_[i]);
        } else {
            stack[top++] = n.left;
            stack[top++] = n.right;
        }
    }
    std::sort(out.begin(), out.end(), std::greater<>());  // front (last painted) first
}

void Model::query(Vec3 p, std::vector<std::uint32_t>& out) const { query(Aabb{p, p}, out); }

// Front to back over structures in descending paint order; stops once fully covered.
double Model::composite(const std::uint32_t* idx, std::size_t n, Vec3 p, double bg) const {
    double value = 0.0, transmit = 1.0;
    for (std::size_t i = 0; i < n; ++i) {
        if (!boxes_[idx[i]].contains(p)) continue;
        const Paint& s = paints_[idx[i]];
        const double w = edge_weight(distance(s.root, p));
        if (w == 0.0) continue;
        value += transmit * w * s.hu;
        transmit *= 1.0 - w;
        if (transmit == 0.0) return value;
    }
    return value + transmit * bg;
}

bool Model::outside_envelope(Vec3 p) const noexcept {
    if (envelope_ < 0) return false;
    if (!grid_box_.contains(p)) return true;
    std::int64_t c[3];
    for (int k = 0; k < 3; ++k)
        c[k] =
            std::min(grid_n_[k] - 1, static_cast<std::int64_t>((p[k] - grid_box_.lo[k]) / kCellMm));
    const std::uint8_t cell =
        grid_outside_[std::size_t((c[2] * grid_n_[1] + c[1]) * grid_n_[0] + c[0])];
    if (cell != 0) return cell == 1;
    if (core_ >= 0 && nodes_[std::size_t(core_)].box.contains(p) && distance(core_, p) < 0.0)
        return false;
    return distance(envelope_, p) >= envelope_limit_;
}

double Model::hu_at(Vec3 p, double bg) const noexcept {
    PLANECAST_DCHECK(finished_);
    if (outside_envelope(p)) return bg;
    // A small fixed buffer keeps the single-point path allocation-free.
    std::uint32_t found[256];
    std::size_t count = 0;
    std::int32_t stack[64];
    int top = 0;
    if (!bvh_.empty()) stack[top++] = 0;
    while (top > 0) {
        const BvhNode& n = bvh_[std::size_t(stack[--top])];
        if (!n.box.contains(p)) continue;
        if (n.left >= 0) {
            stack[top++] = n.left;
            stack[top++] = n.right;
            continue;
        }
        for (std::uint32_t i = n.first; i < n.first + n.count; ++i)
            if (paints_[order_[i]].box.contains(p)) {
                // More overlapping boxes than the buffer holds: the same sum, without the BVH.
                if (count == 256) return hu_at_without(p, bg, paints_.size());
                found[count++] = order_[i];
            }
    }
    std::sort(found, found + count, std::greater<>());
    return composite(found, count, p, bg);
}

double Model::hu_at_brute_force(Vec3 p, double bg) const noexcept {
    return linear(p, bg, paints_.size(), false);
}

double Model::hu_at_without(Vec3 p, double bg, std::size_t skip) const noexcept {
    return linear(p, bg, skip, true);
}

// Every structure but `skip`, front to back, with or without the box test.
double Model::linear(Vec3 p, double bg, std::size_t skip, bool boxes) const noexcept {
    double value = 0.0, transmit = 1.0;
    for (std::size_t i = paints_.size(); i-- > 0;) {
        if (i == skip || (boxes && !paints_[i].box.contains(p))) continue;
        const double w = weight(i, p);
        if (w == 0.0) continue;
        value += transmit * w * paints_[i].hu;
        transmit *= 1.0 - w;
        if (transmit == 0.0) return value;
    }
    return value + transmit * bg;
}

void Model::hu_at(std::span<const Vec3> points, double bg, std::span<double> out) const {
    PLANECAST_CHECK(finished_ && out.size() == points.size());
    constexpr std::size_t kChunk = 16;
    std::vector<std::uint32_t> list;
    list.reserve(paints_.size());
    for (std::size_t first = 0; first < points.size(); first += kChunk) {
        const std::size_t last = std::min(points.size(), first + kChunk);
        Aabb box;
        for (std::size_t i = first; i < last; ++i) box.add(points[i]);
        query(box, list);
        // Structures certainly at weight 0 over the whole chunk drop out (bit-identical).
        std::erase_if(list, [&](std::uint32_t s) {
            return lower_bound(paints_[s].root, box) >= kEdgeHalfWidthMm;
        });
        for (std::size_t i = first; i < last; ++i)
            out[i] = outside_envelope(points[i])
                         ? bg
                         : composite(list.data(), list.size(), points[i], bg);
    }
}

}  // namespace planecast::phantom
