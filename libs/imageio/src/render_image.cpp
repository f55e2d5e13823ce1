// SPDX-License-Identifier: Apache-2.0 — libs/imageio/src/render_image.cpp: render buffer → Image
// (moved from apps/render so that the app and the Python module write the same bytes).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>

#include <planecast/core/error.hpp>
#include <planecast/imageio/render_image.hpp>

namespace planecast::imageio {

std::uint8_t srgb8(float linear) noexcept {
    const float c = std::clamp(linear, 0.0f, 1.0f);
    const float s = c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
    return static_cast<std::uint8_t>(std::lround(255.0f * s));
}

Image render_to_image(std::span<const float> rgba, int width, int height, PixelType type) {
    if (type == PixelType::U16)
        throw Error(Errc::Usage, "a rendered image is written as 8-bit sRGB or float");
    const std::size_t n = static_cast<std::size_t>(std::max(width, 0)) *
                          static_cast<std::size_t>(std::max(height, 0));
    if (width < 1 || height < 1 || rgba.size() != 4 * n)
        throw Error(Errc::Usage, "a rendered image needs width x height x 4 floats");
    const bool png = type == PixelType::U8;
    Image im = Image::make(width, height, 4, type);
    for (std::size_t i = 0; i < n; ++i) {
        const float* p = &rgba[4 * i];
        if (!png) {
            std::copy(p, p + 4, &im.f32[4 * i]);
            continue;
        }
        const float a = p[3], inv = a > 0.0f ? 1.0f / a : 0.0f;
        for (int c = 0; c < 3; ++c) im.u8[4 * i + c] = srgb8(p[c] * inv);
        im.u8[4 * i + 3] =
            static_cast<std::uint8_t>(std::lround(255.0f * std::clamp(a, 0.0f, 1.0f)));
    }
    return im;
}

Image grey_to_image(std::span<const std::uint16_t> grey, int width, int height, PixelType type) {
    if (type == PixelType::F32) throw Error(Errc::Usage, "a grey image is written as 8 or 16 bit");
    const std::size_t n = static_cast<std::size_t>(std::max(width, 0)) *
                          static_cast<std::size_t>(std::max(height, 0));
    if (width < 1 || height < 1 || grey.size() != n)
        throw Error(Errc::Usage, "grey image: buffer size does not match width x height");
    Image im = Image::make(width, height, 1, type);
    for (std::size_t i = 0; i < n; ++i) {
        if (type == PixelType::U8)
            im.u8[i] = static_cast<std::uint8_t>(grey[i]);
        else
            im.u16[i] = grey[i];
    }
    return im;
}

PixelType render_pixel_type(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    if (ext != ".png" && ext != ".exr")
        throw Error(Errc::Usage, path + ": output must end in .png or .exr");
    return ext == ".png" ? PixelType::U8 : PixelType::F32;
}

}  // namespace planecast::imageio
