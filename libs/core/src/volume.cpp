// SPDX-License-Identifier: Apache-2.0 — geometry validation and storage for core::Volume.
#include <algorithm>
#include <cmath>

#include <planecast/core/check.hpp>
#include <planecast/core/error.hpp>
#include <planecast/core/parallel.hpp>
#include <planecast/core/volume.hpp>

namespace planecast::core {
namespace {

// Fills slice by slice on all cores: the first touch of each page happens here, in parallel.
template <class Vector, class T>
void parallel_fill(Vector& voxels, const Geometry& g, T fill) {
    voxels.resize(static_cast<std::size_t>(g.voxel_count()));
    const auto slice = static_cast<std::size_t>(g.extent[0] * g.extent[1]);
    T* data = voxels.data();
    parallel_for(g.extent[2], 0, [&](std::int64_t k) {
        std::fill_n(data + static_cast<std::size_t>(k) * slice, slice, fill);
    });
}

}  // namespace

Affine Geometry::index_to_patient() const noexcept {
    return {direction * Mat3::diagonal(spacing), origin};
}

Affine Geometry::patient_to_index() const {
    const auto inv = inverse(index_to_patient());
    if (!inv) throw Error(Errc::BadInput, "volume direction matrix is singular");
    return *inv;
}

bool Geometry::is_orthonormal(double tol) const noexcept {
    const Mat3 g = transpose(direction) * direction;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
            if (std::abs(g(r, c) - (r == c ? 1.0 : 0.0)) > tol) return false;
    return true;
}

void validate(const Geometry& g, const std::string& what) {
    // Extent first, in overflow-safe arithmetic: an absurd extent is refused before allocating.
    double voxels = 1.0;
    for (int a = 0; a < 3; ++a) {
        if (g.extent[a] < 1)
            throw Error(Errc::BadInput, what + ": extent must be positive along every axis, got " +
                                            std::to_string(g.extent[a]));
        voxels *= static_cast<double>(g.extent[a]);
    }
    if (voxels > static_cast<double>(kMaxVoxels))
        throw Error(Errc::LimitExceeded,
                    what + ": " + std::to_string(g.extent[0]) + "x" + std::to_string(g.extent[1]) +
                        "x" + std::to_string(g.extent[2]) + " voxels exceeds the limit of " +
                        std::to_string(kMaxVoxels));
    for (int a = 0; a < 3; ++a)
        if (!(g.spacing[a] > 0.0) || !std::isfinite(g.spacing[a]))
            throw Error(Errc::BadInput, what + ": spacing must be positive and finite, got " +
                                            std::to_string(g.spacing[a]));
    for (double v : g.direction.e)
        if (!std::isfinite(v)) throw Error(Errc::BadInput, what + ": direction is not finite");
    for (int a = 0; a < 3; ++a)
        if (!std::isfinite(g.origin[a]))
            throw Error(Errc::BadInput, what + ": origin is not finite");
    if (!inverse(g.direction))
        throw Error(Errc::BadInput, what + ": direction columns are not independent");
}

const char* to_string(VoxelType t) noexcept { return t == VoxelType::Int16 ? "int16" : "float32"; }

Volume Volume::make_int16(const Geometry& g, std::int16_t fill) {
    validate(g, "volume");
    Volume v;
    v.m_geometry = g;
    v.m_type = VoxelType::Int16;
    parallel_fill(v.m_i16, g, fill);
    return v;
}

Volume Volume::make_float(const Geometry& g, float fill) {
    validate(g, "volume");
    Volume v;
    v.m_geometry = g;
    v.m_type = VoxelType::Float32;
    parallel_fill(v.m_f32, g, fill);
    return v;
}

std::size_t Volume::size() const noexcept {
    return m_type == VoxelType::Int16 ? m_i16.size() : m_f32.size();
}
std::size_t Volume::bytes() const noexcept {
    return m_type == VoxelType::Int16 ? m_i16.size() * 2 : m_f32.size() * 4;
}

std::span<std::int16_t> Volume::int16() {
    PLANECAST_CHECK(m_type == VoxelType::Int16);
    return m_i16;
}
std::span<const std::int16_t> Volume::int16() const {
    PLANECAST_CHECK(m_type == VoxelType::Int16);
    return m_i16;
}
std::span<float> Volume::float32() {
    PLANECAST_CHECK(m_type == VoxelType::Float32);
    return m_f32;
}
std::span<const float> Volume::float32() const {
    PLANECAST_CHECK(m_type == VoxelType::Float32);
    return m_f32;
}

double Volume::at(std::int64_t i, std::int64_t j, std::int64_t k) const noexcept {
    const std::size_t n = linear_index(i, j, k);
    return m_type == VoxelType::Int16 ? m_i16[n] : m_f32[n];
}

void Volume::set(std::int64_t i, std::int64_t j, std::int64_t k, double v) noexcept {
    const std::size_t n = linear_index(i, j, k);
    if (m_type == VoxelType::Float32) {
        m_f32[n] = static_cast<float>(v);
    } else {
        const double r = std::clamp(std::nearbyint(v), -32768.0, 32767.0);
        m_i16[n] = static_cast<std::int16_t>(r);
    }
}

}  // namespace planecast::core
