// SPDX-License-Identifier: Apache-2.0 — libs/volume/src/volume_io_itk.cpp: NRRD / NIfTI / MetaImage
// reading and writing through ITK's ImageFileReader/Writer (the one ITK IO translation unit).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>

#include "itk_bridge.hpp"
#include "nifti_sform.hpp"
#include <itkImage.h>
#include <itkImageFileReader.h>
#include <itkImageFileWriter.h>
#include <itkMetaDataObject.h>
#include <itkMetaImageIO.h>
#include <itkNiftiImageIO.h>
#include <itkNrrdImageIO.h>
#include <nifti1_io.h>

#include <planecast/core/atomic_file.hpp>
#include <planecast/core/error.hpp>
#include <planecast/volume/volume_io.hpp>

namespace planecast::volume {
namespace {

namespace fs = std::filesystem;

// The three formats, chosen explicitly: without ITK_USE_FILE no IO factory is registered, and
// an explicit choice keeps the format independent of which ITK modules happen to be installed.
enum class Format { Nrrd, Nifti, Meta };

itk::ImageIOBase::Pointer make_io(Format f) {
    switch (f) {
        case Format::Nrrd:
            return itk::NrrdImageIO::New().GetPointer();
        case Format::Nifti:
            return itk::NiftiImageIO::New().GetPointer();
        case Format::Meta:
            return itk::MetaImageIO::New().GetPointer();
    }
    return nullptr;
}

bool ends_with(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() &&
           s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The output extension as written (".nii.gz" counts as one), lower-cased for matching.
struct Extension {
    Format format;
    std::string text;
};

Extension output_extension(const fs::path& path) {
    std::string name = path.filename().string();
    std::transform(name.begin(), name.end(), name.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ends_with(name, ".nrrd")) return {Format::Nrrd, ".nrrd"};
    if (ends_with(name, ".nii.gz")) return {Format::Nifti, ".nii.gz"};
    if (ends_with(name, ".nii")) return {Format::Nifti, ".nii"};
    if (ends_with(name, ".mha")) return {Format::Meta, ".mha"};
    throw Error(
        Errc::Unsupported,
        path.string() + ": unsupported volume extension (use .nrrd, .nii, .nii.gz or .mha)");
}

template <class T>
core::Volume read_as(const fs::path& path, itk::ImageIOBase* io, std::string* offsets,
                     const std::optional<core::Geometry>& sform) {
    using Image = itk::Image<T, 3>;
    auto reader = itk::ImageFileReader<Image>::New();
    reader->SetImageIO(io);
    reader->SetFileName(path.string());
    reader->Update();
    const Image* image = reader->GetOutput();
    if (offsets) {
        std::string value;
        if (itk::ExposeMetaData<std::string>(image->GetMetaDataDictionary(), kSliceOffsetsKey,
                                             value))
            *offsets = value;
    }
    core::Geometry g = detail::geometry_of(*image);
    if (sform && sform->extent == g.extent) g = *sform;  // a sheared NIfTI sform wins
    core::validate(g, path.string());
    core::Volume v = [&] {
        if constexpr (std::is_same_v<T, std::int16_t>)
            return core::Volume::make_int16(g);
        else
            return core::Volume::make_float(g);
    }();
    const T* src = image->GetBufferPointer();
    if constexpr (std::is_same_v<T, std::int16_t>)
        std::copy(src, src + v.size(), v.int16().begin());
    else
        std::copy(src, src + v.size(), v.float32().begin());
    return v;
}

// nifti1.h: "If the scl_slope field is nonzero, then each voxel value in the dataset should be
// scaled"; ITK 5.2 turns a zero slope into 1 and still adds scl_inter. Returns scl_inter when the
// header has scl_slope == 0 and scl_inter != 0 (ITK's scaling must be undone), with the stored
// data type (issue 18).
struct NiftiUnscaled {
    double intercept = 0.0;
    int datatype = 0;
};
std::optional<NiftiUnscaled> nifti_zero_slope(const fs::path& path) {
    nifti_image* nim = nifti_image_read(path.c_str(), 0);
    if (!nim) return std::nullopt;
    std::optional<NiftiUnscaled> r;
    if (nim->scl_slope == 0.0 && nim->scl_inter != 0.0 && std::isfinite(nim->scl_inter))
        r = NiftiUnscaled{nim->scl_inter, nim->datatype};
    nifti_image_free(nim);
    return r;
}

// ITK's NiftiImageIO hands the header's affine to VNL, which calls abort() on a non-finite
// element: check the fields the affine is built from first (corrupt-corpus finding).
void check_nifti_header_finite(const fs::path& path) {
    nifti_image* nim = nifti_image_read(path.c_str(), 0);
    if (!nim) return;  // ITK reports what is wrong with it
    bool finite = true;
    for (int d = 1; d <= 3; ++d) finite = finite && std::isfinite(nim->pixdim[d]);
    for (float v : {nim->quatern_b, nim->quatern_c, nim->quatern_d, nim->qoffset_x, nim->qoffset_y,
                    nim->qoffset_z, nim->qfac})
        finite = finite && std::isfinite(v);
    if (nim->sform_code > 0)
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 4; ++c) finite = finite && std::isfinite(nim->sto_xyz.m[r][c]);
    nifti_image_free(nim);
    if (!finite)
        throw Error(Errc::BadInput, path.string() +
                                        ": non-finite value in the NIfTI header's geometry "
                                        "(pixdim, quatern/qoffset or srow)");
}

template <class T>
void write_as(const fs::path& temp, itk::ImageIOBase* io, const core::Volume& volume,
              const std::string& offsets) {
    using Image = itk::Image<T, 3>;
    const T* data = nullptr;
    if constexpr (std::is_same_v<T, std::int16_t>)
        data = volume.int16().data();
    else
        data = volume.float32().data();
    typename Image::Pointer image = detail::wrap<T>(volume.geometry(), data);
    if (!offsets.empty())
        itk::EncapsulateMetaData<std::string>(image->GetMetaDataDictionary(), kSliceOffsetsKey,
                                              offsets);
    auto writer = itk::ImageFileWriter<Image>::New();
    writer->SetImageIO(io);
    writer->SetInput(image);
    writer->SetFileName(temp.string());
    writer->Update();
}

}  // namespace

// ITK 5.2's NrrdIO leaks its nrrd struct and error text (biff) when it rejects a truncated file
// (seen under LeakSanitizer); suppress that third-party leak only, in every binary that links us.
// Weak, so a binary with its own suppression list still links.
extern "C" __attribute__((weak)) const char* __lsan_default_suppressions();
extern "C" __attribute__((weak)) const char* __lsan_default_suppressions() {
    return "leak:libITKNrrdIO\n";
}

namespace {

core::Volume read_impl(const fs::path& path, std::string* offsets) {
    // Existence and readability first, so the message says what is wrong with the path
    std::error_code ec;
    if (!fs::exists(path, ec)) throw Error(Errc::InputMissing, path.string() + ": no such file");
    if (fs::is_directory(path, ec))
        throw Error(Errc::InputMissing, path.string() + ": is a folder, not a volume file");
    if (!std::ifstream(path, std::ios::binary))
        throw Error(Errc::InputMissing, path.string() + ": cannot open for reading");

    try {
        // Pick the IO that recognises the file, then inspect its header before allocating
        itk::ImageIOBase::Pointer io;
        for (Format f : {Format::Nrrd, Format::Nifti, Format::Meta}) {
            auto candidate = make_io(f);
            if (candidate->CanReadFile(path.c_str())) {
                io = candidate;
                break;
            }
        }
        if (!io)
            throw Error(Errc::BadInput, path.string() + ": not a NRRD, NIfTI or MetaImage volume");
        io->SetFileName(path.string());
        if (dynamic_cast<itk::NiftiImageIO*>(io.GetPointer())) check_nifti_header_finite(path);
        io->ReadImageInformation();
        if (io->GetNumberOfComponents() != 1)
            throw Error(Errc::BadInput, path.string() + ": not a scalar volume (" +
                                            std::to_string(io->GetNumberOfComponents()) +
                                            " components per voxel)");
        std::int64_t voxels = 1;
        for (unsigned d = 0; d < io->GetNumberOfDimensions(); ++d) {
            const auto n = static_cast<std::int64_t>(io->GetDimensions(d));
            if (d >= 3 && n != 1)
                throw Error(Errc::BadInput, path.string() + ": not a 3-D volume (" +
                                                std::to_string(io->GetNumberOfDimensions()) +
                                                " dimensions)");
            if (n <= 0) throw Error(Errc::BadInput, path.string() + ": empty dimension");
            if (voxels > core::kMaxVoxels / n)
                throw Error(Errc::LimitExceeded,
                            path.string() + ": more than 2^31 voxels, refused before reading");
            voxels *= n;
        }
        if (voxels > core::kMaxVoxels)
            throw Error(Errc::LimitExceeded,
                        path.string() + ": more than 2^31 voxels, refused before reading");
        std::optional<core::Geometry> sform;
        if (dynamic_cast<itk::NiftiImageIO*>(io.GetPointer())) {
            sform = detail::sheared_sform_geometry(path);
            if (const auto unscaled = nifti_zero_slope(path)) {
                core::Volume v = read_as<float>(path, io, offsets, sform);
                const auto inter = static_cast<float>(unscaled->intercept);
                for (float& x : v.float32()) x -= inter;  // exact for stored integers < 2^24
                if (unscaled->datatype != NIFTI_TYPE_INT16) return v;
                core::Volume s = core::Volume::make_int16(v.geometry());
                std::transform(v.float32().begin(), v.float32().end(), s.int16().begin(),
                               [](float x) { return static_cast<std::int16_t>(std::lround(x)); });
                return s;
            }
        }
        if (io->GetComponentType() == itk::IOComponentEnum::SHORT)
            return read_as<std::int16_t>(path, io, offsets, sform);
        return read_as<float>(path, io, offsets, sform);
    } catch (const itk::ExceptionObject& e) {
        throw Error(Errc::BadInput, path.string() + ": cannot read volume: " +
                                        detail::one_line(e.GetDescription()));
    }
}

// Largest distance of a slice from the even grid k · spacing[2], mm.
double max_offset_deviation(const core::Geometry& g, const std::vector<double>& offsets) {
    double worst = 0.0;
    for (std::size_t k = 0; k < offsets.size(); ++k)
        worst = std::max(worst, std::abs(offsets[k] - static_cast<double>(k) * g.spacing[2]));
    return worst;
}

void write_impl(const fs::path& path, const core::Volume& volume,
                const std::vector<double>& offsets) {
    const Extension ext = output_extension(path);
    core::validate(volume.geometry(), path.string());
    std::string offsets_text;
    if (!offsets.empty()) {
        const core::Geometry& g = volume.geometry();
        if (static_cast<std::int64_t>(offsets.size()) != g.extent[2])
            throw Error(Errc::BadInput, path.string() + ": " + std::to_string(offsets.size()) +
                                            " slice offsets for " + std::to_string(g.extent[2]) +
                                            " slices");
        if (ext.format == Format::Nifti) {
            if (max_offset_deviation(g, offsets) > 0.1 * g.spacing[2])
                throw Error(Errc::Unsupported,
                            path.string() +
                                ": NIfTI cannot keep an unevenly spaced stack's slice positions; "
                                "write .nrrd or .mha (they carry them), or planecast-resample "
                                "the series to a regular grid first");
        } else if (offsets_needed(g, offsets)) {
            std::ostringstream text;
            for (std::size_t k = 0; k < offsets.size(); ++k) {
                char b[40];
                std::snprintf(b, sizeof b, "%.17g", offsets[k]);
                text << (k ? " " : "") << b;
            }
            offsets_text = text.str();
        }
    }
    core::AtomicOutput out(path, ext.text);
    try {
        auto io = make_io(ext.format);
        if (volume.type() == core::VoxelType::Int16)
            write_as<std::int16_t>(out.temp_path(), io, volume, offsets_text);
        else
            write_as<float>(out.temp_path(), io, volume, offsets_text);
        // ITK 5.2 writes a sheared grid's qform as the nearest rotation and reads the qform back
        // (measured: 15° tilt → 7.5° rotation); NIfTI's sform holds any affine, so the NIfTI
        // library sets the sheared sform and the closest orthogonal qform (as dcm2niix does)
        if (ext.format == Format::Nifti && !volume.geometry().is_orthonormal(1e-6))
            detail::write_sheared_sform(out.temp_path(), volume.geometry());
    } catch (const itk::ExceptionObject& e) {
        throw Error(Errc::WriteFailed, path.string() + ": cannot write volume: " +
                                           detail::one_line(e.GetDescription()));
    }
    out.commit();
}

}  // namespace

bool offsets_needed(const core::Geometry& g, const std::vector<double>& offsets) noexcept {
    return !offsets.empty() && max_offset_deviation(g, offsets) > 1e-3;
}

core::Volume read_volume(const fs::path& path) { return read_impl(path, nullptr); }

VolumeFile read_volume_file(const fs::path& path) {
    VolumeFile f;
    std::string text;
    f.volume = read_impl(path, &text);
    if (text.empty()) return f;
    std::istringstream in(text);
    double o = 0.0;
    while (in >> o) {
        if (!std::isfinite(o)) break;
        f.slice_offsets_mm.push_back(o);
    }
    if (!in.eof() ||
        static_cast<std::int64_t>(f.slice_offsets_mm.size()) != f.volume.geometry().extent[2])
        throw Error(Errc::BadInput, path.string() + ": field " + kSliceOffsetsKey +
                                        " is not one finite offset (mm) per slice");
    return f;
}

void write_volume(const fs::path& path, const core::Volume& volume) {
    write_impl(path, volume, {});
}

void write_volume(const fs::path& path, const core::Volume& volume,
                  const std::vector<double>& slice_offsets_mm) {
    write_impl(path, volume, slice_offsets_mm);
}

}  // namespace planecast::volume
