// SPDX-License-Identifier: Apache-2.0 — libs/volume/src/nifti_sform_itk.cpp: sheared sform and
// closest-orthogonal qform in NIfTI files, through ITK's bundled NIfTI library (nifti1_io).
#include <cmath>

#include "nifti_sform.hpp"
#include <nifti1_io.h>

#include <planecast/core/error.hpp>

namespace planecast::volume::detail {
namespace {

// LPS → RAS: x and y change sign.
constexpr double kRas[3] = {-1.0, -1.0, 1.0};

}  // namespace

NiftiHeader read_nifti_header(const std::filesystem::path& file) {
    return NiftiHeader(nifti_image_read(file.c_str(), 0));
}

void write_sheared_sform(const std::filesystem::path& file, const core::Geometry& g,
                         const void* voxels) {
    // The header alone when the voxels are in memory (no second copy of them), else all of it
    NiftiHeader im(nifti_image_read(file.c_str(), voxels ? 0 : 1));
    if (!im || (!voxels && !im->data) ||
        (voxels && im->nvox != static_cast<std::size_t>(g.voxel_count())))
        throw Error(Errc::WriteFailed,
                    file.string() + ": cannot reopen the NIfTI file to set its sform");
    // The library only reads nim->data while writing; it is detached again below
    struct Detach {
        nifti_image* p;
        bool own;
        ~Detach() {
            if (!own) p->data = nullptr;
        }
    } detach{im.get(), voxels == nullptr};
    if (voxels) im->data = const_cast<void*>(voxels);
    mat44 m{};
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c)
            m.m[r][c] = static_cast<float>(kRas[r] * g.direction(r, c) * g.spacing[c]);
        m.m[r][3] = static_cast<float>(kRas[r] * g.origin[r]);
    }
    m.m[3][3] = 1.0f;
    nifti_image& n = *im;
    n.sform_code = NIFTI_XFORM_SCANNER_ANAT;
    n.sto_xyz = m;
    n.sto_ijk = nifti_mat44_inverse(m);
    // qform: the closest orthogonal frame (nifti_mat44_to_quatern orthogonalises by polar
    // decomposition), with the same voxel sizes
    float qb, qc, qd, qx, qy, qz, dx, dy, dz, qfac;
    nifti_mat44_to_quatern(m, &qb, &qc, &qd, &qx, &qy, &qz, &dx, &dy, &dz, &qfac);
    n.qform_code = NIFTI_XFORM_SCANNER_ANAT;
    n.quatern_b = qb, n.quatern_c = qc, n.quatern_d = qd;
    n.qoffset_x = qx, n.qoffset_y = qy, n.qoffset_z = qz;
    n.qfac = qfac;
    n.qto_xyz = nifti_quatern_to_mat44(qb, qc, qd, qx, qy, qz, n.dx, n.dy, n.dz, qfac);
    n.qto_ijk = nifti_mat44_inverse(n.qto_xyz);
    nifti_image_write(im.get());
    if (!sheared_sform_geometry(read_nifti_header(file)))
        throw Error(Errc::WriteFailed, file.string() + ": the sheared sform did not read back");
}

std::optional<core::Geometry> sheared_sform_geometry(const NiftiHeader& im) {
    if (!im || im->sform_code <= 0) return std::nullopt;
    core::Geometry g;
    const mat44& m = im->sto_xyz;
    for (int c = 0; c < 3; ++c) {
        double len = 0.0;
        for (int r = 0; r < 3; ++r) len += double(m.m[r][c]) * double(m.m[r][c]);
        len = std::sqrt(len);
        if (!(len > 0.0)) return std::nullopt;
        g.spacing[c] = len;
        for (int r = 0; r < 3; ++r) g.direction(r, c) = kRas[r] * double(m.m[r][c]) / len;
    }
    for (int r = 0; r < 3; ++r) g.origin[r] = kRas[r] * double(m.m[r][3]);
    g.extent = {im->nx, im->ny, im->nz};
    if (g.is_orthonormal(1e-4)) return std::nullopt;  // ITK reads an orthogonal one itself
    return g;
}

}  // namespace planecast::volume::detail
