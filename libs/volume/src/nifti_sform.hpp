// SPDX-License-Identifier: Apache-2.0 — libs/volume/src/nifti_sform.hpp: a sheared (gantry-tilt)
// grid in NIfTI through the NIfTI library itself (ITK's bundled niftiio): sheared sform, closest
// orthogonal qform; the header as the library reads it (private; ITK translation units only).
#pragma once

#include <filesystem>
#include <optional>

#include <nifti1_io.h>

#include <planecast/core/volume.hpp>

namespace planecast::volume::detail {

/// A NIfTI header as nifti_image_read(…, 0) gives it (no voxels), freed on destruction.
class NiftiHeader {
public:
    NiftiHeader() = default;
    explicit NiftiHeader(nifti_image* p) noexcept : m_p(p) {}
    NiftiHeader(NiftiHeader&& o) noexcept : m_p(o.m_p) { o.m_p = nullptr; }
    NiftiHeader& operator=(NiftiHeader&& o) noexcept {
        std::swap(m_p, o.m_p);
        return *this;
    }
    NiftiHeader(const NiftiHeader&) = delete;
    NiftiHeader& operator=(const NiftiHeader&) = delete;
    ~NiftiHeader() {
        if (m_p) nifti_image_free(m_p);
    }
    explicit operator bool() const noexcept { return m_p != nullptr; }
    nifti_image* get() const noexcept { return m_p; }
    nifti_image* operator->() const noexcept { return m_p; }
    nifti_image& operator*() const noexcept { return *m_p; }

private:
    nifti_image* m_p = nullptr;
};

/// The header of the NIfTI file `file`; empty when the library cannot read it.
NiftiHeader read_nifti_header(const std::filesystem::path& file);

/// Rewrites the NIfTI file `file` (written by ITK from `voxels`, with the geometry's extent) so
/// that its sform is the full, sheared affine of `g` (RAS, code scanner) and its qform the
/// closest orthogonal frame (NIfTI's polar decomposition). `voxels` (the bytes ITK wrote, or
/// nullptr) are written again from memory; nullptr reloads them from the file (the NIfTI
/// library's load replaces non-finite floats by 0, so a float volume with NaN/Inf passes
/// nullptr to keep that). Throws Error{WriteFailed} naming `file`.
void write_sheared_sform(const std::filesystem::path& file, const core::Geometry& g,
                         const void* voxels);

/// The LPS geometry of a NIfTI header's sform when it is set and sheared (not orthogonal), which
/// ITK 5.2 would otherwise replace by the qform; nullopt for any other header (or none).
std::optional<core::Geometry> sheared_sform_geometry(const NiftiHeader& header);

}  // namespace planecast::volume::detail
