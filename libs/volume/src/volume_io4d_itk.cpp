// SPDX-License-Identifier: Apache-2.0 — libs/volume/src/volume_io4d_itk.cpp: a 4-D series (time
// points of one 3-D grid, one buffer) written as NIfTI, NRRD or MetaImage with a time axis.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>

#include "itk_bridge.hpp"
#include <itkImage.h>
#include <itkImageFileWriter.h>
#include <itkMetaImageIO.h>
#include <itkNiftiImageIO.h>
#include <itkNrrdImageIO.h>

#include <planecast/core/atomic_file.hpp>
#include <planecast/core/error.hpp>
#include <planecast/volume/volume_io.hpp>

namespace planecast::volume {
namespace {

namespace fs = std::filesystem;

struct Target {
    itk::ImageIOBase::Pointer io;
    std::string ext;
};

Target target_of(const fs::path& path) {
    std::string name = path.filename().string();
    std::transform(name.begin(), name.end(), name.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    auto ends = [&](const std::string& e) {
        return name.size() >= e.size() && name.compare(name.size() - e.size(), e.size(), e) == 0;
    };
    if (ends(".nrrd")) return {itk::NrrdImageIO::New().GetPointer(), ".nrrd"};
    if (ends(".nii.gz")) return {itk::NiftiImageIO::New().GetPointer(), ".nii.gz"};
    if (ends(".nii")) return {itk::NiftiImageIO::New().GetPointer(), ".nii"};
    if (ends(".mha")) return {itk::MetaImageIO::New().GetPointer(), ".mha"};
    throw Error(
        Errc::Unsupported,
        path.string() + ": unsupported volume extension (use .nrrd, .nii, .nii.gz or .mha)");
}

template <class T>
void write4(const fs::path& temp, itk::ImageIOBase* io, const T* data, const core::Geometry& g,
            std::int64_t volumes, double interval_s) {
    using Image = itk::Image<T, 4>;
    auto image = Image::New();
    typename Image::SizeType size;
    typename Image::SpacingType spacing;
    typename Image::PointType origin;
    typename Image::DirectionType direction;
    direction.SetIdentity();
    for (int a = 0; a < 3; ++a) {
        size[a] = static_cast<itk::SizeValueType>(g.extent[a]);
        spacing[a] = g.spacing[a];
        origin[a] = g.origin[a];
        for (int c = 0; c < 3; ++c) direction(a, c) = g.direction(a, c);
    }
    size[3] = static_cast<itk::SizeValueType>(volumes);
    spacing[3] = interval_s;
    origin[3] = 0.0;
    image->SetRegions(typename Image::RegionType(size));
    image->SetSpacing(spacing);
    image->SetOrigin(origin);
    image->SetDirection(direction);
    // Viewed, not copied: ITK only reads a writer's input (peak memory = the 4-D volume)
    image->GetPixelContainer()->SetImportPointer(
        const_cast<T*>(data), static_cast<std::size_t>(g.voxel_count() * volumes), false);
    detail::write_image<Image>(image, io, temp);
}

}  // namespace

void write_volume_4d(const fs::path& path, const core::Volume& volumes, const core::Geometry& g,
                     std::int64_t count, double interval_s) {
    Target t = target_of(path);
    core::validate(g, path.string());
    if (count < 1 || static_cast<std::int64_t>(volumes.size()) != g.voxel_count() * count)
        throw Error(Errc::BadInput, path.string() + ": " + std::to_string(volumes.size()) +
                                        " voxels are not " + std::to_string(count) +
                                        " volumes of the grid");
    if (!(interval_s > 0.0) || !std::isfinite(interval_s)) interval_s = 1.0;
    core::AtomicOutput out(path, t.ext);
    try {
        if (volumes.type() == core::VoxelType::Int16)
            write4<std::int16_t>(out.temp_path(), t.io, volumes.int16().data(), g, count,
                                 interval_s);
        else
            write4<float>(out.temp_path(), t.io, volumes.float32().data(), g, count, interval_s);
    } catch (const itk::ExceptionObject& e) {
        throw Error(Errc::WriteFailed, path.string() + ": cannot write volume: " +
                                           detail::one_line(e.GetDescription()));
    }
    out.commit();
}

}  // namespace planecast::volume
