// SPDX-License-Identifier: Apache-2.0 — libs/dicom/src/j2k_decode.cpp: JPEG 2000 (J2K codestream or
// JP2 file) decoding from memory with OpenJPEG, since DCMTK's free edition has no J2K codec.
#include <cstring>

#include "read_internal.hpp"
#include <openjpeg.h>

namespace planecast::dicom::detail {
namespace {

struct MemoryStream {
    const std::uint8_t* data;
    std::size_t size;
    std::size_t pos = 0;
};

OPJ_SIZE_T read_fn(void* out, OPJ_SIZE_T n, void* user) {
    auto* m = static_cast<MemoryStream*>(user);
    if (m->pos >= m->size) return static_cast<OPJ_SIZE_T>(-1);
    const std::size_t k = std::min<std::size_t>(n, m->size - m->pos);
    std::memcpy(out, m->data + m->pos, k);
    m->pos += k;
    return k;
}
OPJ_OFF_T skip_fn(OPJ_OFF_T n, void* user) {
    auto* m = static_cast<MemoryStream*>(user);
    if (n < 0) {
        const auto back = std::min<std::size_t>(static_cast<std::size_t>(-n), m->pos);
        m->pos -= back;
        return -static_cast<OPJ_OFF_T>(back);
    }
    const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(n), m->size - m->pos);
    m->pos += k;
    return static_cast<OPJ_OFF_T>(k);
}
OPJ_BOOL seek_fn(OPJ_OFF_T n, void* user) {
    auto* m = static_cast<MemoryStream*>(user);
    if (n < 0 || static_cast<std::size_t>(n) > m->size) return OPJ_FALSE;
    m->pos = static_cast<std::size_t>(n);
    return OPJ_TRUE;
}
void quiet(const char*, void*) {}

// RAII owners for the three OpenJPEG objects.
struct Owned {
    opj_codec_t* codec = nullptr;
    opj_stream_t* stream = nullptr;
    opj_image_t* image = nullptr;
    ~Owned() {
        if (image) opj_image_destroy(image);
        if (stream) opj_stream_destroy(stream);
        if (codec) opj_destroy_codec(codec);
    }
};

}  // namespace

std::vector<std::int32_t> decode_j2k(const std::uint8_t* data, std::size_t size, std::int64_t rows,
                                     std::int64_t columns, const std::string& what) {
    static constexpr std::uint8_t kJp2[] = {0, 0, 0, 0x0c, 0x6a, 0x50, 0x20, 0x20};
    if (size < 12) throw Error(Errc::BadDicom, what + ": JPEG 2000 frame is truncated");
    const bool jp2 = std::memcmp(data, kJp2, sizeof kJp2) == 0;
    MemoryStream mem{data, size};
    Owned o;
    o.codec = opj_create_decompress(jp2 ? OPJ_CODEC_JP2 : OPJ_CODEC_J2K);
    opj_set_info_handler(o.codec, quiet, nullptr);
    opj_set_warning_handler(o.codec, quiet, nullptr);
    opj_set_error_handler(o.codec, quiet, nullptr);
    opj_dparameters_t params;
    opj_set_default_decoder_parameters(&params);
    o.stream = opj_stream_create(64 * 1024, OPJ_TRUE);
    opj_stream_set_user_data(o.stream, &mem, nullptr);
    opj_stream_set_user_data_length(o.stream, size);
    opj_stream_set_read_function(o.stream, read_fn);
    opj_stream_set_skip_function(o.stream, skip_fn);
    opj_stream_set_seek_function(o.stream, seek_fn);
    if (!opj_setup_decoder(o.codec, &params) || !opj_read_header(o.stream, o.codec, &o.image) ||
        !o.image)
        throw Error(Errc::BadDicom, what + ": JPEG 2000 header could not be read");
    // Refuse a codestream whose size disagrees with Rows × Columns before decoding it
    if (o.image->numcomps < 1 || static_cast<std::int64_t>(o.image->x1 - o.image->x0) != columns ||
        static_cast<std::int64_t>(o.image->y1 - o.image->y0) != rows)
        throw Error(Errc::BadDicom, what + ": JPEG 2000 image size differs from Rows x Columns");
    if (!opj_decode(o.codec, o.stream, o.image) || !opj_end_decompress(o.codec, o.stream))
        throw Error(Errc::BadDicom, what + ": JPEG 2000 data is corrupt");
    const opj_image_comp_t& c = o.image->comps[0];
    if (!c.data || static_cast<std::int64_t>(c.w) != columns ||
        static_cast<std::int64_t>(c.h) != rows)
        throw Error(Errc::BadDicom,
                    what + ": JPEG 2000 component size differs from Rows x Columns");
    return std::vector<std::int32_t>(c.data, c.data + rows * columns);
}

}  // namespace planecast::dicom::detail
