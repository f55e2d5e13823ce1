// SPDX-License-Identifier: Apache-2.0 — libs/dicom/test/reference_compare.hpp: read a dcm2niix
// NIfTI-1 reference (348-byte header, optional voxels) and match its affine/voxels to an imported
// volume.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <planecast/core/volume.hpp>

namespace planecast::dicom::test {

/// The parts of a NIfTI-1 file the comparison needs; `values` empty for header-only files.
struct Nifti {
    std::int64_t dim[3] = {0, 0, 0};
    float pixdim[3] = {0, 0, 0};
    double srow[3][4] = {};  ///< RAS, as stored
    double slope = 1.0, inter = 0.0;
    std::vector<double> values;  ///< raw stored values, x fastest (every volume, time slowest)
    std::int64_t volumes = 1;    ///< dim[4] of a 4-D file
    float pixdim_t = 0;          ///< pixdim[4]

    /// Volume `t` of a 4-D file as a 3-D one.
    Nifti volume(std::int64_t t) const {
        Nifti v = *this;
        v.volumes = 1;
        const auto n = static_cast<std::size_t>(dim[0] * dim[1] * dim[2]);
        v.values.clear();
        if (values.size() >= n * static_cast<std::size_t>(t + 1))
            v.values.assign(values.begin() + static_cast<std::ptrdiff_t>(n * t),
                            values.begin() + static_cast<std::ptrdiff_t>(n * (t + 1)));
        return v;
    }
};

inline Nifti read_nifti(const std::filesystem::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::vector<char> b((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    Nifti n;
    if (b.size() < 348) {
        ADD_FAILURE() << p << ": shorter than a NIfTI-1 header";
        return n;
    }
    auto i16 = [&](std::size_t off) {
        std::int16_t v;
        std::memcpy(&v, &b[off], 2);
        return v;
    };
    auto f32 = [&](std::size_t off) {
        float v;
        std::memcpy(&v, &b[off], 4);
        return v;
    };
    for (int a = 0; a < 3; ++a) {
        n.dim[a] = i16(42 + 2 * a);
        n.pixdim[a] = f32(80 + 4 * a);
        for (int c = 0; c < 4; ++c) n.srow[a][c] = f32(280 + 16 * a + 4 * c);
    }
    if (i16(40) >= 4 && i16(48) > 1) n.volumes = i16(48);
    n.pixdim_t = f32(92);
    n.slope = f32(112) == 0.0f ? 1.0 : f32(112);
    n.inter = f32(116);
    const int datatype = i16(70);
    const auto offset = static_cast<std::size_t>(f32(108));
    const auto count = static_cast<std::size_t>(n.dim[0] * n.dim[1] * n.dim[2] * n.volumes);
    const std::size_t bytes = datatype == 2 ? 1 : datatype == 16 ? 4 : 2;
    if (b.size() < offset + count * bytes) return n;  // header only
    n.values.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
        const char* q = &b[offset + i * bytes];
        if (datatype == 2) {
            n.values[i] = static_cast<unsigned char>(*q);
        } else if (datatype == 4) {
            std::int16_t v;
            std::memcpy(&v, q, 2);
            n.values[i] = v;
        } else if (datatype == 512) {
            std::uint16_t v;
            std::memcpy(&v, q, 2);
            n.values[i] = v;
        } else if (datatype == 16) {
            float v;
            std::memcpy(&v, q, 4);
            n.values[i] = v;
        } else {
            ADD_FAILURE() << p << ": NIfTI datatype " << datatype << " not handled";
            n.values.clear();
            return n;
        }
    }
    return n;
}

/// Ref axis c ↔ our axis `axis[c]`, flipped when `flip[c]` (index e-1-i).
struct AxisMatch {
    int axis[3] = {0, 1, 2};
    bool flip[3] = {false, false, false};
};

/// Derives the permutation/flip from the two affines (LPS for both) and checks it is one.
inline AxisMatch match_axes(const core::Geometry& g, const double lps[3][4]) {
    AxisMatch m;
    bool used[3] = {false, false, false};
    for (int c = 0; c < 3; ++c) {
        const core::Vec3 rc{lps[0][c], lps[1][c], lps[2][c]};
        double best = -1.0;
        for (int a = 0; a < 3; ++a) {
            const double cosang = core::dot(core::normalized(rc), g.direction.column(a));
            if (std::abs(cosang) > best && !used[a]) {
                best = std::abs(cosang);
                m.axis[c] = a;
                m.flip[c] = cosang < 0;
            }
        }
        used[m.axis[c]] = true;
        EXPECT_GT(best, 0.9) << "reference axis " << c << " matches none of ours";
    }
    return m;
}

/// What of the affine to compare: everything, or (tilted stacks) column 0 and the origin.
enum class Compare { Full, TiltedStack };

/// Compares geometry (1e-3 mm per affine entry after the axis match) and, when the
/// reference has voxels, every voxel after applying scl_slope/scl_inter.
/// How voxel values are compared: real-world values (default) or stored values (ours
/// un-rescaled with slope/inter), optionally after a fix-up of the reference value.
struct ValueCompare {
    double tolerance = 0.0;
    bool stored = false;
    double slope = 1.0, inter = 0.0;
    double (*fix_reference)(double) = nullptr;
};

inline void expect_matches(const core::Volume& v, const Nifti& ref, Compare what,
                           const ValueCompare& vc = {}) {
    const core::Geometry& g = v.geometry();
    double lps[3][4];
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) lps[r][c] = (r < 2 ? -1.0 : 1.0) * ref.srow[r][c];
    const AxisMatch m = match_axes(g, lps);
    for (int c = 0; c < 3; ++c)
        EXPECT_EQ(ref.dim[c], g.extent[m.axis[c]]) << "extent of axis " << c;

    // Columns: ref column c = ± our column axis[c] × spacing
    for (int c = 0; c < 3; ++c) {
        if (what == Compare::TiltedStack && c != 0) continue;
        const int a = m.axis[c];
        const core::Vec3 ours = g.direction.column(a) * (g.spacing[a] * (m.flip[c] ? -1.0 : 1.0));
        for (int r = 0; r < 3; ++r)
            EXPECT_NEAR(lps[r][c], ours[r], 1e-3) << "affine row " << r << " column " << c;
    }
    // Translation: ref voxel 0 is our voxel (e-1) along flipped axes
    core::Vec3 idx;
    for (int c = 0; c < 3; ++c)
        idx[m.axis[c]] = m.flip[c] ? static_cast<double>(g.extent[m.axis[c]] - 1) : 0.0;
    const core::Vec3 p = g.index_to_patient().apply(idx);
    for (int r = 0; r < 3; ++r)
        EXPECT_NEAR(lps[r][3], p[r], 1e-3) << "affine row " << r << " translation";

    // Voxels, ref order, mapped to ours
    if (ref.values.empty()) return;
    std::int64_t bad = 0;
    for (std::int64_t k = 0; k < ref.dim[2]; ++k)
        for (std::int64_t j = 0; j < ref.dim[1]; ++j)
            for (std::int64_t i = 0; i < ref.dim[0]; ++i) {
                const std::int64_t rc[3] = {i, j, k};
                std::int64_t o[3];
                for (int c = 0; c < 3; ++c) {
                    const std::int64_t e = g.extent[m.axis[c]];
                    o[m.axis[c]] = m.flip[c] ? e - 1 - rc[c] : rc[c];
                }
                const double raw =
                    ref.values[static_cast<std::size_t>((k * ref.dim[1] + j) * ref.dim[0] + i)];
                double expect = vc.stored ? raw : raw * ref.slope + ref.inter;
                if (vc.fix_reference) expect = vc.fix_reference(expect);
                double ours = v.at(o[0], o[1], o[2]);
                if (vc.stored) ours = (ours - vc.inter) / vc.slope;
                if (std::abs(expect - ours) > vc.tolerance + 1e-6 * std::abs(expect)) {
                    if (bad < 5)
                        ADD_FAILURE() << "voxel (" << i << "," << j << "," << k << "): reference "
                                      << expect << ", ours " << ours;
                    ++bad;
                }
            }
    EXPECT_EQ(bad, 0) << "voxels differing from the reference";
}

}  // namespace planecast::dicom::test
