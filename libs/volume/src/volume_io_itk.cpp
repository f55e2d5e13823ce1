// SPDX-License-Identifier: Apache-2.0 — libs/volume/src/volume_io_itk.cpp: NRRD / NIfTI / MetaImage
// reading and writing through ITK's ImageFileReader/Writer (the one ITK IO translation unit).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <system_error>
#include <type_traits>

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
#include <znzlib.h>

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

// One itk::ImageIORegion over the whole file, in the file's own dimensions (what
// ImageFileReader asks for when it does not stream).
itk::ImageIORegion whole_file(const itk::ImageIOBase& io) {
    itk::ImageIORegion region(io.GetNumberOfDimensions());
    for (unsigned d = 0; d < io.GetNumberOfDimensions(); ++d) {
        region.SetIndex(d, 0);
        region.SetSize(d, io.GetDimensions(d));
    }
    return region;
}

template <class T>
constexpr itk::IOComponentEnum component_of() {
    return itk::ImageIOBase::MapPixelType<T>::CType;
}

template <class From, class To>
void cast_copy(const void* src, std::span<To> dst) {
    const From* in = static_cast<const From*>(src);
    for (std::size_t n = 0; n < dst.size(); ++n) dst[n] = static_cast<To>(in[n]);
}

// The voxels of the file into `dst` (the volume's own buffer): ITK's ImageIO reads straight into
// it when the file's component type is T; any other scalar type is read into a buffer of its
// own size and cast, as ImageFileReader's ConvertPixelBuffer does (static_cast per voxel).
template <class T>
void read_voxels(itk::ImageIOBase& io, std::span<T> dst) {
    io.SetIORegion(whole_file(io));
    const itk::IOComponentEnum type = io.GetComponentType();
    if (type == component_of<T>()) {
        io.Read(dst.data());
        return;
    }
    std::unique_ptr<char[]> raw(new char[dst.size() * io.GetComponentSize()]);
    io.Read(raw.get());
    using C = itk::IOComponentEnum;
    switch (type) {
        case C::UCHAR:
            return cast_copy<unsigned char>(raw.get(), dst);
        case C::CHAR:
            return cast_copy<char>(raw.get(), dst);
        case C::USHORT:
            return cast_copy<unsigned short>(raw.get(), dst);
        case C::SHORT:
            return cast_copy<short>(raw.get(), dst);
        case C::UINT:
            return cast_copy<unsigned int>(raw.get(), dst);
        case C::INT:
            return cast_copy<int>(raw.get(), dst);
        case C::ULONG:
            return cast_copy<unsigned long>(raw.get(), dst);
        case C::LONG:
            return cast_copy<long>(raw.get(), dst);
        case C::ULONGLONG:
            return cast_copy<unsigned long long>(raw.get(), dst);
        case C::LONGLONG:
            return cast_copy<long long>(raw.get(), dst);
        case C::FLOAT:
            return cast_copy<float>(raw.get(), dst);
        case C::DOUBLE:
            return cast_copy<double>(raw.get(), dst);
        default:
            throw Error(Errc::BadInput, io.GetFileName() + std::string(": voxel type ") +
                                            itk::ImageIOBase::GetComponentTypeAsString(type) +
                                            " is not supported");
    }
}

// nifti1.h: "If the scl_slope field is nonzero, then each voxel value in the dataset should be
// scaled"; ITK 5.2 turns a zero slope into 1 and still adds scl_inter (issue 18). ITK's own
// rule for scaling (NiftiImageIO::MustRescale) on the header as read.
bool itk_rescales(const nifti_image& h) {
    constexpr double eps = std::numeric_limits<double>::epsilon();
    const double slope = std::abs(double(h.scl_slope)) < eps ? 1.0 : double(h.scl_slope);
    const double inter = h.scl_inter;
    return std::abs(slope) > eps && (std::abs(slope - 1.0) > eps || std::abs(inter) > eps);
}
bool zero_slope_with_intercept(const nifti_image& h) {
    return h.scl_slope == 0.0f && h.scl_inter != 0.0f && std::isfinite(h.scl_inter);
}

// The stored voxels of a NIfTI file straight into `dst` through the NIfTI library, as
// nifti_image_load does (same open, offset, byte swapping and float repair in
// nifti_read_buffer), but into our buffer: ITK's NiftiImageIO::Read loads into a buffer of the
// library's own and copies it. False when the stored type is not T (the caller reads via ITK).
template <class T>
bool read_nifti_voxels(const nifti_image& h, std::span<T> dst) {
    constexpr int want = std::is_same_v<T, std::int16_t> ? NIFTI_TYPE_INT16 : NIFTI_TYPE_FLOAT32;
    if (h.datatype != want || h.nbyper != static_cast<int>(sizeof(T)) || h.nvox != dst.size() ||
        !h.iname)
        return false;
    const std::size_t bytes = dst.size() * sizeof(T);
    long offset = static_cast<long>(h.iname_offset);
    if (offset < 0) {  // nifti_image_load_prep: the data are the last `bytes` of the file
        std::error_code ec;
        const auto size = fs::file_size(h.iname, ec);
        offset = !ec && size > bytes ? static_cast<long>(size - bytes) : 0;
    }
    znzFile fp = znzopen(h.iname, "rb", nifti_is_gzfile(h.iname));
    if (znz_isnull(fp))
        throw Error(Errc::InputMissing, std::string(h.iname) + ": cannot open for reading");
    const bool seeked = znzseek(fp, offset, SEEK_SET) >= 0;
    const std::size_t got =
        seeked ? nifti_read_buffer(fp, dst.data(), bytes, const_cast<nifti_image*>(&h)) : 0;
    znzclose(fp);
    if (got < bytes)
        throw Error(Errc::BadInput, std::string(h.iname) +
                                        ": cannot read volume: " + std::to_string(got) + " of " +
                                        std::to_string(bytes) + " bytes of voxel data");
    return true;
}

// The volume's voxels, read once into its own buffer (issue 13 point 9).
template <class T>
void fill(core::Volume& v, itk::ImageIOBase& io, const nifti_image* nifti) {
    std::span<T> dst;
    if constexpr (std::is_same_v<T, std::int16_t>)
        dst = v.int16();
    else
        dst = v.float32();
    if (nifti && !itk_rescales(*nifti) && io.GetComponentType() == component_of<T>() &&
        read_nifti_voxels<T>(*nifti, dst))
        return;
    read_voxels<T>(io, dst);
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
    detail::write_image<Image>(image, io, temp);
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

// ITK's NiftiImageIO hands the header's affine to VNL, which calls abort() on a non-finite
// element: check the fields the affine is built from first (corrupt-corpus finding).
void check_nifti_header_finite(const nifti_image& h, const fs::path& path) {
    bool finite = true;
    for (int d = 1; d <= 3; ++d) finite = finite && std::isfinite(h.pixdim[d]);
    for (float v :
         {h.quatern_b, h.quatern_c, h.quatern_d, h.qoffset_x, h.qoffset_y, h.qoffset_z, h.qfac})
        finite = finite && std::isfinite(v);
    if (h.sform_code > 0)
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 4; ++c) finite = finite && std::isfinite(h.sto_xyz.m[r][c]);
    if (!finite)
        throw Error(Errc::BadInput, path.string() +
                                        ": non-finite value in the NIfTI header's geometry "
                                        "(pixdim, quatern/qoffset or srow)");
}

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
        // The header through ImageFileReader's information pass (geometry as ITK gives it,
        // the metadata dictionary), checked before anything is allocated
        using InfoImage = itk::Image<float, 3>;
        auto reader = itk::ImageFileReader<InfoImage>::New();
        reader->SetImageIO(io);
        reader->SetFileName(path.string());
        // NIfTI: the header read once by the NIfTI library, before ITK reads it (checked finite
        // first), gives the sheared sform (which ITK 5.2 replaces by the qform), the zero-slope
        // rule and the voxels' place in the file; ITK's own information pass reads it again
        detail::NiftiHeader nifti;
        if (dynamic_cast<itk::NiftiImageIO*>(io.GetPointer())) {
            nifti = detail::read_nifti_header(path);
            if (nifti) check_nifti_header_finite(*nifti, path);
        }
        reader->UpdateOutputInformation();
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
        const InfoImage* info = reader->GetOutput();
        if (offsets) {
            std::string value;
            if (itk::ExposeMetaData<std::string>(info->GetMetaDataDictionary(), kSliceOffsetsKey,
                                                 value))
                *offsets = value;
        }
        core::Geometry g = detail::geometry_of(*info);

        if (const auto sform = detail::sheared_sform_geometry(nifti);
            sform && sform->extent == g.extent)
            g = *sform;
        core::validate(g, path.string());

        // The voxels, once, into the volume's own buffer
        if (nifti && zero_slope_with_intercept(*nifti)) {
            // Stored values unscaled: int16 stays int16 (read raw); other types as ITK gives
            // them (scaled by 1, plus the intercept), minus the intercept
            if (nifti->datatype == NIFTI_TYPE_INT16) {
                core::Volume v = core::Volume::make_int16(g);
                if (read_nifti_voxels<std::int16_t>(*nifti, v.int16())) return v;
            }
            core::Volume v = core::Volume::make_float(g);
            read_voxels<float>(*io, v.float32());
            const auto inter = static_cast<float>(nifti->scl_inter);
            for (float& x : v.float32()) x -= inter;  // exact for stored integers < 2^24
            return v;
        }
        if (io->GetComponentType() == itk::IOComponentEnum::SHORT) {
            core::Volume v = core::Volume::make_int16(g);
            fill<std::int16_t>(v, *io, nifti.get());
            return v;
        }
        core::Volume v = core::Volume::make_float(g);
        fill<float>(v, *io, nifti.get());
        return v;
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

// The voxels write_sheared_sform may write again from memory: all but a float volume with
// NaN/Inf, whose file the NIfTI library's reload has always repaired (non-finite → 0).
const void* rewritable(const core::Volume& volume) {
    if (volume.type() == core::VoxelType::Int16) return volume.int16().data();
    const auto v = volume.float32();
    return std::all_of(v.begin(), v.end(), [](float x) { return std::isfinite(x); }) ? v.data()
                                                                                     : nullptr;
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
            detail::write_sheared_sform(out.temp_path(), volume.geometry(), rewritable(volume));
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
