// SPDX-License-Identifier: Apache-2.0 — libs/volume/src/itk_bridge.hpp: core::Geometry ↔ itk::Image
// metadata and zero-copy wrapping of core::Volume buffers (private; ITK translation units only).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include <itkImage.h>
#include <itkImageFileWriter.h>

#include <planecast/core/volume.hpp>

namespace planecast::volume::detail {

/// ITK and planecast both use LPS with direction columns = index axes, so this is a copy.
template <class Image>
core::Geometry geometry_of(const Image& image) {
    core::Geometry g;
    const auto size = image.GetLargestPossibleRegion().GetSize();
    for (int a = 0; a < 3; ++a) {
        g.extent[a] = static_cast<std::int64_t>(size[a]);
        g.spacing[a] = image.GetSpacing()[a];
        g.origin[a] = image.GetOrigin()[a];
        for (int c = 0; c < 3; ++c) g.direction(a, c) = image.GetDirection()(a, c);
    }
    return g;
}

/// Sets region, spacing, origin and direction of `image` from `g`.
template <class Image>
void set_geometry(Image& image, const core::Geometry& g) {
    typename Image::SizeType size;
    typename Image::SpacingType spacing;
    typename Image::PointType origin;
    typename Image::DirectionType direction;
    for (int a = 0; a < 3; ++a) {
        size[a] = static_cast<itk::SizeValueType>(g.extent[a]);
        spacing[a] = g.spacing[a];
        origin[a] = g.origin[a];
        for (int c = 0; c < 3; ++c) direction(a, c) = g.direction(a, c);
    }
    image.SetRegions(typename Image::RegionType(size));
    image.SetSpacing(spacing);
    image.SetOrigin(origin);
    image.SetDirection(direction);
}

/// An itk::Image viewing `data` (not owned, not copied); `data` must outlive the image.
template <class T>
typename itk::Image<T, 3>::Pointer wrap(const core::Geometry& g, const T* data) {
    auto image = itk::Image<T, 3>::New();
    set_geometry(*image, g);
    // ITK's import container takes a non-const pointer; ITK only reads it as a filter input
    image->GetPixelContainer()->SetImportPointer(const_cast<T*>(data),
                                                 static_cast<std::size_t>(g.voxel_count()), false);
    return image;
}

/// Writes `image` to `file` through `io` (the caller catches itk::ExceptionObject).
template <class Image>
void write_image(const Image* image, itk::ImageIOBase* io, const std::filesystem::path& file) {
    auto writer = itk::ImageFileWriter<Image>::New();
    writer->SetImageIO(io);
    writer->SetInput(image);
    writer->SetFileName(file.string());
    writer->Update();
}

/// ITK descriptions span lines; planecast errors are one line.
inline std::string one_line(std::string s) {
    for (char& c : s)
        if (c == '\n' || c == '\r') c = ' ';
    while (!s.empty() && s.back() == ' ') s.pop_back();
    return s;
}

}  // namespace planecast::volume::detail
