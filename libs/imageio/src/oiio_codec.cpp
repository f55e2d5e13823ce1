// SPDX-License-Identifier: Apache-2.0 — libs/imageio/src/oiio_codec.cpp: the OpenImageIO codec
// module (libplanecast_imageio_oiio.so), the only OpenImageIO code; codec.hpp is its interface.
#include <cstddef>
#include <exception>
#include <string>
#include <vector>

#include "codec.hpp"
#include <OpenImageIO/imageio.h>

namespace planecast::imageio::detail {
namespace {

namespace oiio = OIIO;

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

CodecStatus fail(Errc code, std::string message) { return {code, std::move(message)}; }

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

CodecStatus write_file(const std::string& file, const char* format, const Image& image) {
    // Describe the pixels and the text metadata
    oiio::ImageSpec spec(image.width, image.height, image.channels, oiio_type(image.type));
    for (const auto& [key, value] : image.metadata) spec.attribute(key, value);
    // Alpha is straight (unassociated) in our images, as PNG stores it: no premultiplication
    if (image.channels == 4) {
        spec.alpha_channel = 3;
        spec.attribute("oiio:UnassociatedAlpha", 1);
    }
    const std::string f = format;
    if (f == "tiff") spec.attribute("compression", "zip");
    // OpenImageIO's TIFF and EXR writers stamp the wall-clock time (DateTime) unless told a
    // value; an empty one writes none, so the same pixels give the same bytes (reproducible
    // outputs, content-keyed caches)
    if (spec.find_attribute("DateTime") == nullptr) spec.attribute("DateTime", "");
    if (f == "openexr") spec.attribute("compression", "zip");

    auto writer = oiio::ImageOutput::create(f);
    if (!writer)
        return fail(Errc::Unsupported, "OpenImageIO has no " + f + " writer: " + oiio::geterror());
    if (!writer->open(file, spec))
        return fail(Errc::WriteFailed, "cannot open for writing: " + writer->geterror());
    if (!writer->write_image(oiio_type(image.type), image.data())) {
        const std::string why = writer->geterror();
        writer->close();
        return fail(Errc::WriteFailed, "write failed: " + why);
    }
    if (!writer->close()) return fail(Errc::WriteFailed, "close failed: " + writer->geterror());
    // OpenImageIO's writers do not report a failed fwrite (a full disk leaves an empty or cut
    // file and close() succeeds): read the file back before it takes the final name
    // (issue 14, crash_safety_test FullDisk...)
    if (!reads_back(file, image))
        return fail(Errc::WriteFailed,
                    "could not be written (the file does not read back; is the disk full?)");
    return {};
}

CodecStatus read_file(const std::string& file, Image& im) {
    // Keep straight alpha as stored (OIIO would otherwise premultiply PNG/TIFF alpha)
    oiio::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = oiio::ImageInput::open(file, &config);
    if (!in) return fail(Errc::BadInput, "cannot read image: " + oiio::geterror());
    const oiio::ImageSpec& spec = in->spec();
    PixelType type = PixelType::F32;
    if (spec.format == oiio::TypeDesc::UINT8) type = PixelType::U8;
    if (spec.format == oiio::TypeDesc::UINT16) type = PixelType::U16;
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 || spec.nchannels > 4)
        return fail(Errc::Unsupported, "unsupported image shape " + std::to_string(spec.width) +
                                           "x" + std::to_string(spec.height) + "x" +
                                           std::to_string(spec.nchannels));
    im = Image{};
    im.width = spec.width;
    im.height = spec.height;
    im.channels = spec.nchannels;
    im.type = type;
    const std::size_t n = static_cast<std::size_t>(spec.width) *
                          static_cast<std::size_t>(spec.height) *
                          static_cast<std::size_t>(spec.nchannels);
    if (type == PixelType::U8) im.u8.assign(n, 0);
    if (type == PixelType::U16) im.u16.assign(n, 0);
    if (type == PixelType::F32) im.f32.assign(n, 0.0f);
    if (!in->read_image(0, 0, 0, spec.nchannels, oiio_type(type), im.data()))
        return fail(Errc::BadInput, "cannot decode image: " + in->geterror());
    in->close();
    // String metadata comes back as text (PNG tEXt, TIFF/EXR attributes)
    for (const auto& attr : spec.extra_attribs)
        if (attr.type() == oiio::TypeDesc::STRING)
            im.metadata.emplace_back(attr.name().string(), attr.get_string());
    return {};
}

// No exception leaves the module: each one becomes a status (an allocation failure included)
template <class F>
CodecStatus guarded(F&& f) noexcept {
    try {
        return f();
    } catch (const std::exception& e) {
        return fail(Errc::Internal, std::string("OpenImageIO: ") + e.what());
    } catch (...) {
        return fail(Errc::Internal, "OpenImageIO: unknown exception");
    }
}

CodecStatus write_entry(const std::string& file, const char* format, const Image& image) {
    return guarded([&] { return write_file(file, format, image); });
}
CodecStatus read_entry(const std::string& file, Image& out) {
    return guarded([&] { return read_file(file, out); });
}

constexpr Codec kCodec{kCodecAbi, &write_entry, &read_entry};

}  // namespace
}  // namespace planecast::imageio::detail

extern "C" __attribute__((visibility("default"))) const planecast::imageio::detail::Codec*
planecast_imageio_codec() {
    return &planecast::imageio::detail::kCodec;
}
