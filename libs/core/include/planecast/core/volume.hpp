// SPDX-License-Identifier: Apache-2.0 — planecast/core/volume.hpp: the volume type, the common
// currency between stages (SPEC §2). Voxels are one contiguous array, x fastest:
// index = (k·Ey + j)·Ex + i.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <planecast/core/geometry.hpp>

namespace planecast::core {

/// Largest number of voxels any stage allocates (2^31, 4 GiB as int16); larger is refused
/// before allocating with Errc::LimitExceeded.
inline constexpr std::int64_t kMaxVoxels = std::int64_t{1} << 31;

/// Where samples sit: p = origin + direction · diag(spacing) · (i, j, k), all LPS mm.
/// `direction` columns are the index axes in LPS; they need not be orthogonal (a tilted
/// stack keeps its shear) but must be linearly independent.
struct Geometry {
    std::array<std::int64_t, 3> extent{1, 1, 1};  ///< samples along i, j, k
    Vec3 spacing{1.0, 1.0, 1.0};                  ///< mm between samples along each index axis
    Vec3 origin;                                  ///< LPS mm of sample (0, 0, 0)
    Mat3 direction;                               ///< unit index axes in LPS, as columns

    std::int64_t voxel_count() const noexcept { return extent[0] * extent[1] * extent[2]; }
    /// Continuous index (i, j, k) → LPS mm.
    Affine index_to_patient() const noexcept;
    /// LPS mm → continuous index; throws Error{BadInput} if the direction is singular.
    Affine patient_to_index() const;
    /// True when the direction columns are orthonormal within `tol`.
    bool is_orthonormal(double tol = 1e-6) const noexcept;
};

/// Throws Error{BadInput} for a non-positive extent or spacing, a non-finite or singular
/// geometry, and Error{LimitExceeded} beyond kMaxVoxels. `what` names the source in messages.
void validate(const Geometry& g, const std::string& what);

namespace detail {
/// Leaves elements default-initialised (uninitialised for scalars) on resize, so a large volume
/// is first touched by the parallel fill in make_int16/make_float rather than by one thread.
template <class T>
struct DefaultInitAllocator : std::allocator<T> {
    template <class U>
    struct rebind {
        using other = DefaultInitAllocator<U>;
    };
    DefaultInitAllocator() = default;
    template <class U>
    DefaultInitAllocator(const DefaultInitAllocator<U>&) noexcept {}
    template <class U>
    void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
        ::new (static_cast<void*>(p)) U;
    }
    template <class U, class... Args>
    void construct(U* p, Args&&... args) {
        ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
};
}  // namespace detail

enum class VoxelType { Int16, Float32 };
const char* to_string(VoxelType t) noexcept;

/// A gridded scalar volume in HU (or MR signal): int16 where values fit, float32 otherwise.
class Volume {
public:
    Volume() = default;
    /// Allocates after validate(); voxels start at `fill` (filled in parallel, slice by slice).
    static Volume make_int16(const Geometry& g, std::int16_t fill = 0);
    static Volume make_float(const Geometry& g, float fill = 0.0f);

    const Geometry& geometry() const noexcept { return m_geometry; }
    Geometry& geometry() noexcept { return m_geometry; }
    VoxelType type() const noexcept { return m_type; }
    std::size_t size() const noexcept;
    std::size_t bytes() const noexcept;

    /// Typed access; PLANECAST_CHECKs the type.
    std::span<std::int16_t> int16();
    std::span<const std::int16_t> int16() const;
    std::span<float> float32();
    std::span<const float> float32() const;

    std::size_t linear_index(std::int64_t i, std::int64_t j, std::int64_t k) const noexcept {
        const auto& e = m_geometry.extent;
        return static_cast<std::size_t>((k * e[1] + j) * e[0] + i);
    }
    /// Value at an integer index as double (slow path: tests and tools, not hot loops).
    double at(std::int64_t i, std::int64_t j, std::int64_t k) const noexcept;
    /// Sets a value, rounding and saturating to int16 when the volume is int16.
    void set(std::int64_t i, std::int64_t j, std::int64_t k, double v) noexcept;

private:
    Geometry m_geometry;
    VoxelType m_type = VoxelType::Int16;
    std::vector<std::int16_t, detail::DefaultInitAllocator<std::int16_t>> m_i16;
    std::vector<float, detail::DefaultInitAllocator<float>> m_f32;
};

}  // namespace planecast::core
