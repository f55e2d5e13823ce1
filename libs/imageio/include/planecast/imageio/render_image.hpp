// SPDX-License-Identifier: Apache-2.0 — planecast/imageio/render_image.hpp: a rendered linear,
// premultiplied float RGBA buffer as the image planecast-render writes (and the Python module).
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include <planecast/imageio/image.hpp>

namespace planecast::imageio {

/// A linear value (clamped to [0, 1]) encoded as 8-bit sRGB (IEC 61966-2-1 transfer function,
/// rounded to nearest): the one encoding of every PNG planecast writes from a render.
std::uint8_t srgb8(float linear) noexcept;

/// `rgba` is width·height·4 linear premultiplied floats, top row first. PixelType::U8 gives
/// un-premultiplied sRGB 8-bit RGBA (for PNG); PixelType::F32 a copy (premultiplied linear, EXR).
/// Throws Error{Usage} for U16 or a buffer of the wrong size.
Image render_to_image(std::span<const float> rgba, int width, int height, PixelType type);

/// The pixel type a rendered image is written with to `path`: PixelType::U8 for .png (sRGB
/// 8-bit), PixelType::F32 for .exr (linear float), the extension in any case; any other name
/// throws Error{Usage} "PATH: output must end in .png or .exr".
PixelType render_pixel_type(const std::string& path);

/// A grey image of width·height values, top row first, as planecast-window writes it: 8-bit
/// (PixelType::U8, each value < 256) or 16-bit (PixelType::U16). Throws Error{Usage} for F32 or a
/// buffer of the wrong size.
Image grey_to_image(std::span<const std::uint16_t> grey, int width, int height, PixelType type);

}  // namespace planecast::imageio
