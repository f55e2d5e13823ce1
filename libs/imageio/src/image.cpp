// SPDX-License-Identifier: Apache-2.0 — libs/imageio/src/image.cpp: PNG/TIFF/EXR reading and
// atomic writing; the pixels go through the OpenImageIO codec module (codec.hpp), loaded on the
// first image.
#include <algorithm>
#include <cctype>
#include <string>
#include <system_error>

#include "codec.hpp"

#include <planecast/core/atomic_file.hpp>
#include <planecast/core/error.hpp>
#include <planecast/imageio/image.hpp>

namespace planecast::imageio {
namespace {

namespace fs = std::filesystem;

enum class Format { Png, Tiff, Exr };

// The file format from the extension (case-insensitive); Error{Usage} otherwise.
Format format_of(const fs::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext == ".png") return Format::Png;
    if (ext == ".tif" || ext == ".tiff") return Format::Tiff;
    if (ext == ".exr") return Format::Exr;
    throw Error(Errc::Usage, path.string() + ": unknown image extension \"" + ext +
                                 "\" (use .png, .tif, .tiff or .exr)");
}

// OIIO's plugin name for the format. The writer is created by name so that the format never
// depends on how the temporary sibling is spelled.
const char* oiio_name(Format f) noexcept {
    switch (f) {
        case Format::Png:
            return "png";
        case Format::Tiff:
            return "tiff";
        case Format::Exr:
            return "openexr";
    }
    return "png";
}

// Checks the image is well-formed and the format can hold its pixel type.
void check_writable(const fs::path& path, const Image& im, Format f) {
    if (im.width <= 0 || im.height <= 0)
        throw Error(Errc::Usage, path.string() + ": image has no pixels (" +
                                     std::to_string(im.width) + "x" + std::to_string(im.height) +
                                     ")");
    if (im.channels != 1 && im.channels != 3 && im.channels != 4)
        throw Error(Errc::Usage, path.string() + ": " + std::to_string(im.channels) +
                                     " channels (1 grey, 3 RGB or 4 RGBA supported)");
    const auto expected = static_cast<std::size_t>(im.width) * static_cast<std::size_t>(im.height) *
                          static_cast<std::size_t>(im.channels);
    if (im.samples() != expected)
        throw Error(Errc::Internal, path.string() + ": image buffer holds " +
                                        std::to_string(im.samples()) + " samples, expected " +
                                        std::to_string(expected));
    const bool integer = im.type == PixelType::U8 || im.type == PixelType::U16;
    if (f == Format::Exr && integer)
        throw Error(Errc::Usage, path.string() +
                                     ": EXR holds float images; use .png or .tif "
                                     "for 8/16-bit");
    if (f != Format::Exr && !integer)
        throw Error(Errc::Usage, path.string() +
                                     ": PNG/TIFF are written as 8 or 16 bit; use "
                                     ".exr for float images");
}

}  // namespace

Image Image::make(int width, int height, int channels, PixelType type) {
    if (width <= 0 || height <= 0 || channels <= 0 || channels > 4)
        throw Error(Errc::Usage, "image: invalid size " + std::to_string(width) + "x" +
                                     std::to_string(height) + "x" + std::to_string(channels));
    Image im;
    im.width = width;
    im.height = height;
    im.channels = channels;
    im.type = type;
    const auto n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height) *
                   static_cast<std::size_t>(channels);
    switch (type) {
        case PixelType::U8:
            im.u8.assign(n, 0);
            break;
        case PixelType::U16:
            im.u16.assign(n, 0);
            break;
        case PixelType::F32:
            im.f32.assign(n, 0.0f);
            break;
    }
    return im;
}

void write_image(const fs::path& path, const Image& image) {
    const Format f = format_of(path);
    check_writable(path, image, f);
    // The temporary keeps the extension (.x.png.tmp-PID-N.png); throws WriteFailed when the
    // folder is missing or unwritable
    core::AtomicOutput out(path, path.extension().string());

    // Write to the temporary sibling (read back whole by the codec), then rename
    const detail::CodecStatus st =
        detail::codec(path.string()).write(out.temp_path().string(), oiio_name(f), image);
    if (!st.ok()) throw Error(st.code, path.string() + ": " + st.message);
    out.commit();
}

Image read_image(const fs::path& path) {
    std::error_code ec;
    if (!fs::exists(path, ec)) throw Error(Errc::InputMissing, path.string() + ": no such file");
    Image im;
    const detail::CodecStatus st = detail::codec(path.string()).read(path.string(), im);
    if (!st.ok()) throw Error(st.code, path.string() + ": " + st.message);
    return im;
}

}  // namespace planecast::imageio
