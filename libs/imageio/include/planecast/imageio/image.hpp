// SPDX-License-Identifier: Apache-2.0 — planecast/imageio/image.hpp: 2-D images and their files
// (PNG, TIFF, EXR through OpenImageIO, which stays private to this library).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace planecast::imageio {

/// Pixel storage of an image: 8-bit, 16-bit unsigned or 32-bit float channels.
enum class PixelType { U8, U16, F32 };

/// A 2-D image, row-major, top row first, channels interleaved:
/// sample (x, y, c) at index (y·width + x)·channels + c. Exactly one of the vectors is used.
struct Image {
    int width = 0;
    int height = 0;
    int channels = 1;  ///< 1 grey, 3 RGB, 4 RGBA
    PixelType type = PixelType::U8;
    std::vector<std::uint8_t> u8;
    std::vector<std::uint16_t> u16;
    std::vector<float> f32;
    /// Text metadata written into the file (e.g. "planecast:scene"); never PHI.
    std::vector<std::pair<std::string, std::string>> metadata;

    static Image make(int width, int height, int channels, PixelType type);
    /// The samples of the vector `type` names, and how many it holds.
    const void* data() const noexcept {
        return type == PixelType::U8    ? static_cast<const void*>(u8.data())
               : type == PixelType::U16 ? static_cast<const void*>(u16.data())
                                        : static_cast<const void*>(f32.data());
    }
    void* data() noexcept { return const_cast<void*>(static_cast<const Image*>(this)->data()); }
    std::size_t samples() const noexcept {
        return type == PixelType::U8 ? u8.size() : type == PixelType::U16 ? u16.size() : f32.size();
    }
};

/// Writes by extension (.png, .tif/.tiff, .exr) atomically (temporary name, then rename).
/// PNG/TIFF take U8 or U16; EXR takes F32 (linear). Throws Error{WriteFailed} naming the file,
/// Error{Usage} for an unknown extension or a type the format cannot hold.
void write_image(const std::filesystem::path& path, const Image& image);
/// Reads any format OpenImageIO reads, in the file's pixel type (U8, U16 or F32).
Image read_image(const std::filesystem::path& path);

}  // namespace planecast::imageio
