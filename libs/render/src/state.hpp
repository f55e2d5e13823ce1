// SPDX-License-Identifier: Apache-2.0 — libs/render/src/state.hpp: the prepared volume behind a
// Renderer (Renderer::State) and its prepared resources, each a Cached value with the key it was
// built for (macro cells, skip bounds, pre-classified copy, pre-integration table).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "job.hpp"

#include <planecast/render/render.hpp>
#include <planecast/window/transfer.hpp>

namespace planecast::render {

/// A prepared resource and the key it was built for: rebuilt only when the key changes.
template <class Key, class Value>
struct Cached {
    std::optional<Key> key;
    Value value{};
    /// Builds the value for k unless it is already; true when it was (re)built.
    template <class Build>
    bool ensure(const Key& k, Build&& build) {
        if (key && *key == k) return false;
        build(value);
        key = k;
        return true;
    }
};

/// Min/max HU over each macro cell's vertices (kCell³ cells).
struct MacroCells {
    static constexpr int kCell = 8;
    int nc[3]{1, 1, 1};
    std::vector<float> cmin, cmax;
};
/// MIP/MinIP skipping: every value a sample in a cell can take lies in [blo, bhi] (Job::blo);
/// dlo/dhi the same over 2 cells along the axes (Job::dlo).
struct SkipBounds {
    std::vector<float> blo, bhi;
    std::vector<float> dlo[4], dhi[4];
};

struct Renderer::State {
    const core::Volume* volume = nullptr;
    core::Volume sanitized;  // only when the input had NaN/Inf
    std::int64_t replaced = 0;
    detail::Grid grid{};
    core::Affine p2i;
    float grad_m[9]{};
    // The prepared resources, each keyed by what it was built from
    Cached<int, MacroCells> cells;     // key: the cell size
    Cached<float, SkipBounds> bounds;  // key: the reach the bounds are widened by
    std::vector<std::uint8_t> occ;     // rebuilt per image (cheap), key-less
    Cached<std::vector<float>, std::vector<std::array<std::uint8_t, 4>>> rgba;  // key: raw LUT
    Cached<std::vector<float>, detail::PreintTable> preint;  // key: raw LUT, its grid, unit

    const void* voxels() const noexcept {
        return volume->type() == core::VoxelType::Int16
                   ? static_cast<const void*>(volume->int16().data())
                   : static_cast<const void*>(volume->float32().data());
    }
    float value(std::size_t i) const noexcept {
        return volume->type() == core::VoxelType::Int16 ? volume->int16()[i] : volume->float32()[i];
    }
    const MacroCells& build_cells();
    void prepare_preclassified(detail::Job& job, int threads);
    double prepare_preintegration(detail::Job& job, const window::TransferFunction& tf);
    void prepare_skipping(detail::Job& job, const RenderSettings& s);
};

detail::Grid make_grid(const core::Geometry& g);

/// The render LUTs from the TF (raw, and opacity corrected for the regular step unless
/// per_sample), the pre-classified alpha correction and the gradient-opacity table.
void build_luts(const window::TransferFunction& tf, double step, bool per_sample, detail::Job& job,
                std::vector<std::string>& warnings);

}  // namespace planecast::render
