// SPDX-License-Identifier: Apache-2.0 — libs/dicom/src/decode_pixels.cpp: one file's frames to
// stored values: DCMTK for native/deflate/JPEG/JPEG-LS/RLE, OpenJPEG for JPEG 2000 fragments.
#include <mutex>

#include "read_internal.hpp"
#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcfilefo.h>
#include <dcmtk/dcmdata/dcpixel.h>
#include <dcmtk/dcmdata/dcpixseq.h>
#include <dcmtk/dcmdata/dcpxitem.h>
#include <dcmtk/dcmdata/dcrledrg.h>
#include <dcmtk/dcmdata/dcxfer.h>
#include <dcmtk/dcmjpeg/djdecode.h>
#include <dcmtk/dcmjpls/djdecode.h>

#include <planecast/core/volume.hpp>

namespace planecast::dicom::detail {
namespace {

namespace fs = std::filesystem;

bool is_j2k(E_TransferSyntax x) {
    return x == EXS_JPEG2000LosslessOnly || x == EXS_JPEG2000 ||
           x == EXS_JPEG2000MulticomponentLosslessOnly || x == EXS_JPEG2000Multicomponent;
}

// Stored pixel layout, read from the dataset being decoded.
struct PixelFormat {
    std::int64_t rows = 0, columns = 0, frames = 1;
    int bits_allocated = 16, bits_stored = 16, high_bit = 15, pixel_representation = 0;
};

PixelFormat read_format(DcmItem& ds, const std::string& name) {
    PixelFormat f;
    Uint16 u = 0;
    if (ds.findAndGetUint16(DCM_Rows, u).good()) f.rows = u;
    if (ds.findAndGetUint16(DCM_Columns, u).good()) f.columns = u;
    Sint32 frames = 1;
    if (ds.findAndGetSint32(DCM_NumberOfFrames, frames).good()) f.frames = frames;
    if (ds.findAndGetUint16(DCM_BitsAllocated, u).good()) f.bits_allocated = u;
    f.bits_stored = f.bits_allocated;
    if (ds.findAndGetUint16(DCM_BitsStored, u).good()) f.bits_stored = u;
    f.high_bit = f.bits_stored - 1;
    if (ds.findAndGetUint16(DCM_HighBit, u).good()) f.high_bit = u;
    if (ds.findAndGetUint16(DCM_PixelRepresentation, u).good()) f.pixel_representation = u;
    if (f.rows <= 0 || f.columns <= 0 || f.frames < 1)
        throw Error(Errc::BadDicom, name + ": missing or zero Rows/Columns/NumberOfFrames");
    if (static_cast<long double>(f.rows) * f.columns * f.frames >
        static_cast<long double>(core::kMaxVoxels))
        throw Error(Errc::LimitExceeded,
                    name + ": Rows x Columns x frames exceeds the voxel limit");
    if (f.bits_allocated != 8 && f.bits_allocated != 16)
        throw Error(Errc::Unsupported, name + ": BitsAllocated " +
                                           std::to_string(f.bits_allocated) + " not supported");
    if (f.bits_stored < 1 || f.bits_stored > f.bits_allocated || f.high_bit < f.bits_stored - 1 ||
        f.high_bit >= f.bits_allocated)
        throw Error(Errc::BadDicom, name + ": inconsistent BitsStored/HighBit/BitsAllocated");
    return f;
}

// Mask to BitsStored below HighBit and sign-extend (PS3.5 8.1.1): junk high bits are dropped.
struct Unpack {
    int shift;
    std::uint32_t mask;
    std::uint32_t sign;
    std::uint32_t kept;   ///< the BitsStored bits of the stored word
    std::uint32_t above;  ///< the allocated bits outside them
    explicit Unpack(const PixelFormat& f)
        : shift(f.high_bit + 1 - f.bits_stored),
          mask(f.bits_stored >= 32 ? 0xffffffffu : ((1u << f.bits_stored) - 1u)),
          sign(f.pixel_representation ? (1u << (f.bits_stored - 1)) : 0u),
          kept(mask << shift),
          above(((1u << f.bits_allocated) - 1u) & ~kept) {}
    /// Bits outside BitsStored that are neither zero nor (signed, HighBit at the top of the
    /// stored bits) a plain sign extension — e.g. the 0x0F0F stripes of MANIFEST's 12-bit set.
    bool junk(std::uint32_t word) const noexcept {
        const std::uint32_t hi = word & above;
        if (hi == 0) return false;
        if (sign && shift == 0 && ((word >> shift) & sign)) return hi != above;
        return true;
    }
    std::int32_t operator()(std::uint32_t word) const noexcept {
        const std::uint32_t v = (word >> shift) & mask;
        if (sign && (v & sign))
            return static_cast<std::int32_t>(v) - static_cast<std::int32_t>(mask) - 1;
        return static_cast<std::int32_t>(v);
    }
};

// Fragments of frame `f`: one frame may span several fragments (MANIFEST: 12-13 per frame).
// With one frame, all fragments; with a basic offset table, its ranges; otherwise a new frame
// starts at each fragment beginning with the J2K SOC+SIZ markers (FF4F FF51).
std::vector<std::vector<std::uint8_t>> split_frames(DcmPixelSequence& seq, std::int64_t frames,
                                                    const std::string& name) {
    std::vector<std::vector<std::uint8_t>> out;
    const unsigned long n = seq.card();
    if (n < 2) throw Error(Errc::BadDicom, name + ": encapsulated PixelData has no fragments");
    for (unsigned long i = 1; i < n; ++i) {
        DcmPixelItem* item = nullptr;
        if (seq.getItem(item, i).bad() || !item) continue;
        Uint8* p = nullptr;
        const Uint32 len = item->getLength();
        if (len == 0 || item->getUint8Array(p).bad() || !p) continue;
        const bool soc = len >= 4 && p[0] == 0xff && p[1] == 0x4f && p[2] == 0xff && p[3] == 0x51;
        const bool jp2 = len >= 8 && p[4] == 0x6a && p[5] == 0x50;
        if (out.empty() ||
            (frames > 1 && (soc || jp2) && static_cast<std::int64_t>(out.size()) < frames))
            out.emplace_back();
        out.back().insert(out.back().end(), p, p + len);
    }
    return out;
}

}  // namespace

void register_read_codecs() {
    static std::once_flag once;
    std::call_once(once, [] {
        DJDecoderRegistration::registerCodecs();
        DJLSDecoderRegistration::registerCodecs();
        DcmRLEDecoderRegistration::registerCodecs();
    });
}

namespace {

// JPEG 2000: OpenJPEG on the concatenated fragments of each frame
void decode_j2k_frames(DcmElement* el, const PixelFormat& format,
                       const std::vector<std::int32_t>& frames, const FrameSink& sink,
                       const std::string& name) {
    auto* pd = dynamic_cast<DcmPixelData*>(el);
    DcmPixelSequence* seq = nullptr;
    const DcmRepresentationParameter* rp = nullptr;
    if (pd) {
        E_TransferSyntax orig = EXS_Unknown;
        pd->getOriginalRepresentationKey(orig, rp);
        if (pd->getEncapsulatedRepresentation(orig, rp, seq).bad()) seq = nullptr;
    }
    if (!seq) throw Error(Errc::BadDicom, name + ": JPEG 2000 PixelData is not encapsulated");
    const auto parts = split_frames(*seq, format.frames, name);
    for (const auto f : frames) {
        if (static_cast<std::size_t>(f) >= parts.size())
            throw Error(Errc::BadDicom,
                        name + ": JPEG 2000 frame " + std::to_string(f) + " missing");
        const auto& bytes = parts[static_cast<std::size_t>(f)];
        std::vector<std::int32_t> v =
            decode_j2k(bytes.data(), bytes.size(), format.rows, format.columns, name);
        sink(f, v.data(), format.rows, format.columns);
    }
}

// Everything else DCMTK can decode in place to explicit little endian; returns the decoded
// PixelData
DcmElement* decode_in_place(DcmDataset& ds, E_TransferSyntax xfer, const DcmXfer& xf,
                            const std::string& name) {
    DcmElement* el = nullptr;
    const OFCondition c = ds.chooseRepresentation(EXS_LittleEndianExplicit, nullptr);
    // A codec we register that fails means corrupt data; anything else is unsupported
    const bool have_codec = xfer == EXS_RLELossless || xfer == EXS_JPEGLSLossless ||
                            xfer == EXS_JPEGLSLossy ||
                            (xfer >= EXS_JPEGProcess1 && xfer <= EXS_JPEGProcess14SV1);
    if (c.bad() || !ds.canWriteXfer(EXS_LittleEndianExplicit))
        throw Error(have_codec ? Errc::BadDicom : Errc::Unsupported,
                    name + ": transfer syntax " + xf.getXferName() + " (" + xf.getXferID() +
                        ") cannot be decoded" + (c.bad() ? std::string(": ") + c.text() : ""));
    if (ds.findAndGetElement(DCM_PixelData, el).bad() || !el)
        throw Error(Errc::BadDicom, name + ": no PixelData after decoding");
    return el;
}

// Native samples (8 or 16 bits) of each requested frame, masked and sign-extended; returns
// the count of samples with junk high bits
template <class Word>
std::int64_t unpack_frames(const Word* p, const PixelFormat& format,
                           const std::vector<std::int32_t>& frames, const FrameSink& sink) {
    const std::size_t frame_px = static_cast<std::size_t>(format.rows * format.columns);
    const Unpack unpack(format);
    std::vector<std::int32_t> values(frame_px);
    std::int64_t junk = 0;
    for (const auto f : frames) {
        const Word* src = p + static_cast<std::size_t>(f) * frame_px;
        for (std::size_t i = 0; i < frame_px; ++i) {
            values[i] = unpack(src[i]);
            junk += unpack.junk(src[i]);
        }
        sink(f, values.data(), format.rows, format.columns);
    }
    return junk;
}

}  // namespace

std::int64_t decode_frames(const fs::path& file, const std::vector<std::int32_t>& frames,
                           const FrameSink& sink) {
    register_read_codecs();
    quiet_dcmtk_log();
    const std::string name = file.string();
    DcmFileFormat ff;
    const OFCondition st =
        ff.loadFile(name.c_str(), EXS_Unknown, EGL_noChange, DCM_MaxReadLength, ERM_autoDetect);
    if (st.bad()) throw Error(Errc::BadDicom, name + ": not readable as DICOM (" + st.text() + ")");
    DcmDataset& ds = *ff.getDataset();
    const E_TransferSyntax xfer = ds.getOriginalXfer();
    const DcmXfer xf(xfer);
    const PixelFormat format = read_format(ds, name);
    const std::size_t frame_px = static_cast<std::size_t>(format.rows * format.columns);
    for (const auto f : frames)
        if (f < 0 || f >= format.frames)
            throw Error(Errc::BadDicom, name + ": frame " + std::to_string(f) + " out of range");

    DcmElement* el = nullptr;
    if (ds.findAndGetElement(DCM_PixelData, el).bad() || !el)
        throw Error(Errc::BadDicom, name + ": no PixelData");
    if (is_j2k(xfer)) {
        decode_j2k_frames(el, format, frames, sink, name);
        return 0;
    }
    if (xf.isEncapsulated()) el = decode_in_place(ds, xfer, xf, name);
    const std::size_t need = frame_px * static_cast<std::size_t>(format.frames);
    if (format.bits_allocated == 16) {
        Uint16* p = nullptr;
        if (el->getUint16Array(p).bad() || !p)
            throw Error(Errc::BadDicom, name + ": PixelData could not be read");
        if (el->getLength() / 2 < need)
            throw Error(Errc::BadDicom, name + ": PixelData shorter than Rows x Columns x frames");
        return unpack_frames<Uint16>(p, format, frames, sink);
    }
    Uint8* p = nullptr;
    if (el->getUint8Array(p).bad() || !p)
        throw Error(Errc::BadDicom, name + ": PixelData could not be read");
    if (el->getLength() < need)
        throw Error(Errc::BadDicom, name + ": PixelData shorter than Rows x Columns x frames");
    return unpack_frames<Uint8>(p, format, frames, sink);
}

}  // namespace planecast::dicom::detail
