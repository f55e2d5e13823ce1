// SPDX-License-Identifier: Apache-2.0 — libs/imageio/src/image.cpp: PNG/TIFF/EXR reading and
// atomic writing through OpenImageIO.
#include <algorithm>
#include <cctype>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include <OpenImageIO/imageio.h>

#include <planecast/core/atomic_file.hpp>
#include <planecast/core/error.hpp>
#include <planecast/imageio/image.hpp>

namespace planecast::imageio {
namespace {

namespace fs = std::filesystem;
namespace oiio = OIIO;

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

oiio::TypeDesc oiio_type(PixelType t) noexcept {
    switch (t) {
        case PixelType::U8:
            return oiio::TypeDesc::UINT8;
        case PixelType::U16:
            return oiio::TypeDesc::UINT16;
        case PixelType::F32:
            return oiio::TypeDesc::FLOAT;
    }
    return oiio::TypeDesc::UINT8;
}

const void* pixels(const Image& im) noexcept {
    switch (im.type) {
        case PixelType::U8:
            return im.u8.data();
        case PixelType::U16:
            return im.u16.data();
        case PixelType::F32:
            return im.f32.data();
    }
    return nullptr;
}

std::size_t stored_samples(const Image& im) noexcept {
    switch (im.type) {
        case PixelType::U8:
            return im.u8.size();
        case PixelType::U16:
            return im.u16.size();
        case PixelType::F32:
            return im.f32.size();
    }
    return 0;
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
    if (stored_samples(im) != expected)
        throw Error(Errc::Internal, path.string() + ": image buffer holds " +
                                        std::to_string(stored_samples(im)) + " samples, expected " +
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

namespace {

// The whole file decodes to the image's shape (a truncated PNG/TIFF/EXR fails to decode)
bool reads_back(const std::string& file, const Image& image) {
    auto in = oiio::ImageInput::open(file);
    if (!in) {
        (void)oiio::geterror();  // clear OIIO's pending global error message
        return false;
    }
    const oiio::ImageSpec& spec = in->spec();
    if (spec.width != image.width || spec.height != image.height ||
        spec.nchannels != image.channels)
        return false;
    std::vector<float> pixels(static_cast<std::size_t>(spec.width) * spec.height * spec.nchannels);
    const bool ok = in->read_image(0, 0, 0, spec.nchannels, oiio::TypeDesc::FLOAT, pixels.data());
    if (!ok) (void)in->geterror();
    in->close();
    return ok;
}

}  // namespace

void write_image(const fs::path& path, const Image& image) {
    const Format f = format_of(path);
    check_writable(path, image, f);
    // The temporary keeps the extension (.x.png.tmp-PID-N.png); throws WriteFailed when the
    // folder is missing or unwritable
    core::AtomicOutput out(path, path.extension().string());

    // Describe the pixels and the text metadata
    oiio::ImageSpec spec(image.width, image.height, image.channels, oiio_type(image.type));
    for (const auto& [key, value] : image.metadata) spec.attribute(key, value);
    // Alpha is straight (unassociated) in our images, as PNG stores it: no premultiplication
    if (image.channels == 4) {
        spec.alpha_channel = 3;
        spec.attribute("oiio:UnassociatedAlpha", 1);
    }
    if (f == Format::Tiff) spec.attribute("compression", "zip");
    // OpenImageIO's TIFF and EXR writers stamp the wall-clock time (DateTime) unless told a
    // value; an empty one writes none, so the same pixels give the same bytes (reproducible
    // outputs, content-keyed caches)
    if (spec.find_attribute("DateTime") == nullptr) spec.attribute("DateTime", "");
    if (f == Format::Exr) spec.attribute("compression", "zip");

    // Write to the temporary sibling, then rename
    auto writer = oiio::ImageOutput::create(oiio_name(f));
    if (!writer)
        throw Error(Errc::Unsupported, path.string() + ": OpenImageIO has no " + oiio_name(f) +
                                           " writer: " + oiio::geterror());
    const std::string temp = out.temp_path().string();
    if (!writer->open(temp, spec))
        throw Error(Errc::WriteFailed,
                    path.string() + ": cannot open for writing: " + writer->geterror());
    if (!writer->write_image(oiio_type(image.type), pixels(image))) {
        const std::string why = writer->geterror();
        writer->close();
        throw Error(Errc::WriteFailed, path.string() + ": write failed: " + why);
    }
    if (!writer->close())
        throw Error(Errc::WriteFailed, path.string() + ": close failed: " + writer->geterror());
    // OpenImageIO's writers do not report a failed fwrite (a full disk leaves an empty or cut
    // file and close() succeeds): read the temporary back before it takes the final name
    // (issue 14, crash_safety_test FullDisk...)
    if (!reads_back(temp, image))
        throw Error(Errc::WriteFailed,
                    path.string() +
                        ": could not be written (the file does not read back; is the "
                        "disk full?)");
    out.commit();
}

Image read_image(const fs::path& path) {
    std::error_code ec;
    if (!fs::exists(path, ec)) throw Error(Errc::InputMissing, path.string() + ": no such file");
    // Keep straight alpha as stored (OIIO would otherwise premultiply PNG/TIFF alpha)
    oiio::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = oiio::ImageInput::open(path.string(), &config);
    if (!in)
        throw Error(Errc::BadInput, path.string() + ": cannot read image: " + oiio::geterror());
    const oiio::ImageSpec& spec = in->spec();
    PixelType type = PixelType::F32;
    if (spec.format == oiio::TypeDesc::UINT8) type = PixelType::U8;
    if (spec.format == oiio::TypeDesc::UINT16) type = PixelType::U16;
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 || spec.nchannels > 4)
        throw Error(Errc::Unsupported,
                    path.string() + ": unsupported image shape " + std::to_string(spec.width) +
                        "x" + std::to_string(spec.height) + "x" + std::to_string(spec.nchannels));
    Image im = Image::make(spec.width, spec.height, spec.nchannels, type);
    void* data = nullptr;
    switch (type) {
        case PixelType::U8:
            data = im.u8.data();
            break;
        case PixelType::U16:
            data = im.u16.data();
            break;
        case PixelType::F32:
            data = im.f32.data();
            break;
    }
    if (!in->read_image(0, 0, 0, spec.nchannels, oiio_type(type), data))
        throw Error(Errc::BadInput, path.string() + ": cannot decode image: " + in->geterror());
    in->close();
    // String metadata comes back as text (PNG tEXt, TIFF/EXR attributes)
    for (const auto& attr : spec.extra_attribs)
        if (attr.type() == oiio::TypeDesc::STRING)
            im.metadata.emplace_back(attr.name().string(), attr.get_string());
    return im;
}

}  // namespace planecast::imageio
