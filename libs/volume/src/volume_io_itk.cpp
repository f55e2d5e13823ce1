// SPDX-License-Identifier: Apache-2.0 — libs/volume/src/volume_io_itk.cpp: NRRD / NIfTI / MetaImage
// reading and writing through ITK's ImageFileReader/Writer (the one ITK IO translation unit).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <optional>
#include <string>
#include <system_error>

#include "itk_bridge.hpp"
#include <itkImage.h>
#include <itkImageFileReader.h>
#include <itkImageFileWriter.h>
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
core::Volume read_as(const fs::path& path, itk::ImageIOBase* io) {
    using Image = itk::Image<T, 3>;
    auto reader = itk::ImageFileReader<Image>::New();
    reader->SetImageIO(io);
    reader->SetFileName(path.string());
    reader->Update();
    const Image* image = reader->GetOutput();
    core::Geometry g = detail::geometry_of(*image);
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

template <class T>
void write_as(const fs::path& temp, itk::ImageIOBase* io, const core::Volume& volume) {
    using Image = itk::Image<T, 3>;
    const T* data = nullptr;
    if constexpr (std::is_same_v<T, std::int16_t>)
        data = volume.int16().data();
    else
        data = volume.float32().data();
    typename Image::Pointer image = detail::wrap<T>(volume.geometry(), data);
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

core::Volume read_volume(const fs::path& path) {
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
        if (dynamic_cast<itk::NiftiImageIO*>(io.GetPointer()))
            if (const auto unscaled = nifti_zero_slope(path)) {
                core::Volume v = read_as<float>(path, io);
                const auto inter = static_cast<float>(unscaled->intercept);
                for (float& x : v.float32()) x -= inter;  // exact for stored integers < 2^24
                if (unscaled->datatype != NIFTI_TYPE_INT16) return v;
                core::Volume s = core::Volume::make_int16(v.geometry());
                std::transform(v.float32().begin(), v.float32().end(), s.int16().begin(),
                               [](float x) { return static_cast<std::int16_t>(std::lround(x)); });
                return s;
            }
        if (io->GetComponentType() == itk::IOComponentEnum::SHORT)
            return read_as<std::int16_t>(path, io);
        return read_as<float>(path, io);
    } catch (const itk::ExceptionObject& e) {
        throw Error(Errc::BadInput, path.string() + ": cannot read volume: " +
                                        detail::one_line(e.GetDescription()));
    }
}

void write_volume(const fs::path& path, const core::Volume& volume) {
    const Extension ext = output_extension(path);
    core::validate(volume.geometry(), path.string());
    // ITK 5.2 writes a sheared grid's qform as the nearest rotation and reads the qform back,
    // so a tilted stack would come back silently rotated (measured: 15° tilt → 7.5° rotation).
    if (ext.format == Format::Nifti && !volume.geometry().is_orthonormal(1e-6))
        throw Error(Errc::Unsupported,
                    path.string() +
                        ": NIfTI through ITK cannot keep a sheared (gantry-tilt) grid; write "
                        ".nrrd or .mha, or resample to an orthogonal grid first");
    core::AtomicOutput out(path, ext.text);
    try {
        auto io = make_io(ext.format);
        if (volume.type() == core::VoxelType::Int16)
            write_as<std::int16_t>(out.temp_path(), io, volume);
        else
            write_as<float>(out.temp_path(), io, volume);
    } catch (const itk::ExceptionObject& e) {
        throw Error(Errc::WriteFailed, path.string() + ": cannot write volume: " +
                                           detail::one_line(e.GetDescription()));
    }
    out.commit();
}

}  // namespace planecast::volume
