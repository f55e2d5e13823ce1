// SPDX-License-Identifier: Apache-2.0 — libs/dicom/src/read_header.cpp: one file's header (tags,
// per-frame functional groups, Siemens CSA mosaic count) without loading its pixel data.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>
#include <string_view>

#include "read_internal.hpp"
#include "text_utf8.hpp"
#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcfilefo.h>
#include <dcmtk/dcmdata/dcmetinf.h>
#include <dcmtk/dcmdata/dcuid.h>
#include <dcmtk/dcmdata/dcxfer.h>
#include <dcmtk/oflog/oflog.h>

#include <planecast/core/volume.hpp>

namespace planecast::dicom::detail {
namespace {

namespace fs = std::filesystem;

std::string get_string(DcmItem& item, const DcmTagKey& tag) {
    OFString s;
    if (item.findAndGetOFStringArray(tag, s).good()) {
        std::string out(s.c_str());
        while (!out.empty() && (out.back() == ' ' || out.back() == '\0')) out.pop_back();
        return out;
    }
    return {};
}

std::optional<double> get_double(DcmItem& item, const DcmTagKey& tag, unsigned long pos = 0) {
    Float64 v = 0.0;
    if (item.findAndGetFloat64(tag, v, pos).good() && std::isfinite(v)) return v;
    return std::nullopt;
}

std::vector<double> get_doubles(DcmItem& item, const DcmTagKey& tag) {
    std::vector<double> out;
    for (unsigned long i = 0; i < 64; ++i) {
        const auto v = get_double(item, tag, i);
        if (!v) break;
        out.push_back(*v);
    }
    return out;
}

std::optional<long> get_int(DcmItem& item, const DcmTagKey& tag) {
    Sint32 s = 0;
    if (item.findAndGetSint32(tag, s).good()) return s;
    Uint16 u = 0;
    if (item.findAndGetUint16(tag, u).good()) return u;
    Sint16 i16 = 0;
    if (item.findAndGetSint16(tag, i16).good()) return i16;
    return std::nullopt;
}

template <std::size_t N>
std::optional<std::array<double, N>> get_array(DcmItem& item, const DcmTagKey& tag) {
    std::array<double, N> a{};
    for (std::size_t i = 0; i < N; ++i) {
        const auto v = get_double(item, tag, static_cast<unsigned long>(i));
        if (!v) return std::nullopt;
        a[i] = *v;
    }
    return a;
}

// Siemens CSA header (SV10 layout, as read by dcm2niix and nibabel): name[64], vm, vr[4],
// syngodt, nitems, xx; then nitems × (4 int32, data padded to 4). Returns up to `count`
// values of tag `key`, every offset bounds-checked.
std::vector<std::string> csa_values(const std::uint8_t* p, std::size_t n, std::string_view key,
                                    int count) {
    std::vector<std::string> out;
    auto rd32 = [&](std::size_t off) -> std::int32_t {
        std::int32_t v = 0;
        if (off + 4 <= n) std::memcpy(&v, p + off, 4);
        return v;
    };
    if (n < 16 || std::memcmp(p, "SV10", 4) != 0) return out;
    const std::int32_t ntags = rd32(8);
    std::size_t off = 16;
    for (std::int32_t t = 0; t < ntags && t < 1000; ++t) {
        if (off + 84 > n) return {};
        const char* name = reinterpret_cast<const char*>(p + off);
        const bool match = std::string(name, strnlen(name, 64)) == key;
        const std::int32_t nitems = rd32(off + 76);
        if (nitems < 0 || nitems > 10000) return {};
        off += 84;
        for (std::int32_t k = 0; k < nitems; ++k) {
            const std::int32_t len = rd32(off + 4);
            if (len < 0 || off + 16 + static_cast<std::size_t>(len) > n) return {};
            if (match && static_cast<int>(out.size()) < count && len > 0) {
                const char* d = reinterpret_cast<const char*>(p + off + 16);
                out.emplace_back(d, strnlen(d, static_cast<std::size_t>(len)));
            }
            off += 16 + ((static_cast<std::size_t>(len) + 3) / 4) * 4;
        }
        if (match) return out;
    }
    return {};
}

bool starts_with(const std::string& s, std::string_view prefix) {
    return s.compare(0, prefix.size(), prefix) == 0;
}

// SOP classes that never hold a scalar image volume (PS3.4 B.5): SR, RT, presentation
// states, key objects, encapsulated documents, waveforms, raw data, registration.
std::optional<std::string> non_image_class(const std::string& uid) {
    struct Prefix {
        std::string_view uid, name;
    };
    static constexpr Prefix kPrefixes[] = {
        {"1.2.840.10008.1.3.10", "DICOMDIR (media storage directory)"},
        {"1.2.840.10008.5.1.4.1.1.88.", "structured report"},
        {"1.2.840.10008.5.1.4.1.1.481.", "radiotherapy object"},
        {"1.2.840.10008.5.1.4.1.1.11.", "presentation state"},
        {"1.2.840.10008.5.1.4.1.1.9.", "waveform"},
        {"1.2.840.10008.5.1.4.1.1.66", "raw data / registration / segmentation"},
    };
    for (const auto& p : kPrefixes)
        if (starts_with(uid, p.uid)) return std::string(p.name);
    return std::nullopt;
}

constexpr std::string_view kEncapsulatedDocument = "1.2.840.10008.5.1.4.1.1.104.";

// DCMTK's name of a SOP class, spaced ("SecondaryCaptureImageStorage" → "Secondary Capture
// Image Storage", "EncapsulatedPDFStorage" → "Encapsulated PDF Storage"); the UID if unknown.
std::string sop_class_name(const std::string& uid) {
    if (uid.empty()) return {};
    const char* raw = dcmFindNameOfUID(uid.c_str(), nullptr);
    if (!raw) return uid;
    const std::string n(raw);
    auto upper = [](char c) { return c >= 'A' && c <= 'Z'; };
    auto lower = [](char c) { return c >= 'a' && c <= 'z'; };
    std::string out;
    for (std::size_t i = 0; i < n.size(); ++i) {
        if (i > 0 && upper(n[i]) &&
            (lower(n[i - 1]) || (upper(n[i - 1]) && i + 1 < n.size() && lower(n[i + 1]))))
            out += ' ';
        out += n[i];
    }
    return out;
}

// "Secondary Capture Image Storage" → "Secondary Capture" (the kind of object, for reasons)
std::string short_class_name(std::string name) {
    for (std::string_view tail : {" Image Storage", " Storage"})
        if (name.size() > tail.size() &&
            name.compare(name.size() - tail.size(), tail.size(), tail) == 0) {
            name.resize(name.size() - tail.size());
            break;
        }
    return name;
}

// Philips' private MRScaleSlope (2005,100E, FL; searched into sequences) when finite and > 0.
std::optional<double> philips_scale_slope(DcmItem& item, bool search_into_sequences) {
    const DcmTagKey tag(0x2005, 0x100E);
    Float32 f = 0.0f;
    Float64 d = 0.0;
    double v = 0.0;
    if (item.findAndGetFloat32(tag, f, 0, search_into_sequences).good())
        v = f;
    else if (item.findAndGetFloat64(tag, d, 0, search_into_sequences).good())
        v = d;
    if (std::isfinite(v) && v > 0.0) return v;
    return std::nullopt;
}

// Geometry and rescale of one functional-group item (shared or per frame) into `f`.
void read_functional_group(DcmItem& group, FrameHeader& f) {
    DcmItem* sub = nullptr;
    if (group.findAndGetSequenceItem(DCM_PlanePositionSequence, sub, 0).good() && sub)
        if (auto a = get_array<3>(*sub, DCM_ImagePositionPatient))
            f.position = core::Vec3{(*a)[0], (*a)[1], (*a)[2]};
    if (group.findAndGetSequenceItem(DCM_PlaneOrientationSequence, sub, 0).good() && sub)
        if (auto a = get_array<6>(*sub, DCM_ImageOrientationPatient)) f.orientation = a;
    if (group.findAndGetSequenceItem(DCM_PixelMeasuresSequence, sub, 0).good() && sub)
        if (auto a = get_array<2>(*sub, DCM_PixelSpacing)) f.pixel_spacing = a;
    if (group.findAndGetSequenceItem(DCM_PixelValueTransformationSequence, sub, 0).good() && sub) {
        if (auto s = get_double(*sub, DCM_RescaleSlope)) f.slope = *s;
        if (auto i = get_double(*sub, DCM_RescaleIntercept)) f.intercept = *i;
    }
    if (auto ss = philips_scale_slope(group, true)) f.philips_scale_slope = ss;
    if (group.findAndGetSequenceItem(DCM_FrameVOILUTSequence, sub, 0).good() && sub) {
        auto c = get_doubles(*sub, DCM_WindowCenter), w = get_doubles(*sub, DCM_WindowWidth);
        if (!c.empty() && !w.empty())
            f.window_centers = std::move(c), f.window_widths = std::move(w);
    }
    for (const auto& seq : {DCM_MRImageFrameTypeSequence, DCM_CTImageFrameTypeSequence})
        if (group.findAndGetSequenceItem(seq, sub, 0).good() && sub) {
            const std::string t = get_string(*sub, DCM_FrameType);
            if (!t.empty()) f.frame_type = t;
        }
}

// The Frame VOI LUT item of a functional group, or nullptr.
DcmItem* frame_voi_lut(DcmItem* group) {
    DcmItem* voi = nullptr;
    if (group && group->findAndGetSequenceItem(DCM_FrameVOILUTSequence, voi, 0).good()) return voi;
    return nullptr;
}

void fix_slope(FrameHeader& f) {
    if (f.slope == 0.0 || !std::isfinite(f.slope)) {
        f.slope = 1.0;
        f.slope_invalid = true;
    }
    if (!std::isfinite(f.intercept)) f.intercept = 0.0;
}

}  // namespace

void quiet_dcmtk_log() {
    // DCMTK logs parse problems to stderr; ours are reported once, per file, as data.
    static std::once_flag once;
    std::call_once(once, [] { OFLog::configure(OFLogger::FATAL_LOG_LEVEL); });
}

namespace {

// Identity and classification
void read_identity(DcmDataset& ds, DcmMetaInfo& meta, FileHeader& h) {
    h.sop_class_uid = get_string(ds, DCM_SOPClassUID);
    if (h.sop_class_uid.empty()) h.sop_class_uid = get_string(meta, DCM_MediaStorageSOPClassUID);
    const DcmXfer xf(ds.getOriginalXfer());
    h.transfer_syntax_uid = get_string(meta, DCM_TransferSyntaxUID);
    if (h.transfer_syntax_uid.empty()) h.transfer_syntax_uid = xf.getXferID();
    h.transfer_syntax_name = xf.getXferName();
    h.series_uid = get_string(ds, DCM_SeriesInstanceUID);
    h.study_uid = get_string(ds, DCM_StudyInstanceUID);
    h.sop_class_name = sop_class_name(h.sop_class_uid);
}

// CT dose and exposure tags (issue 30): classic CT Image module tags, else the enhanced
// objects' CT Exposure functional group (searched into sequences); absent stays absent
void read_dose_tags(DcmDataset& ds, SeriesMetadata& m) {
    // FD/DS values read as Float64; IS values (Exposure, XRayTubeCurrent ...) as Sint32
    const auto deep = [&](const DcmTagKey& tag) -> std::optional<double> {
        Float64 v = 0.0;
        if (ds.findAndGetFloat64(tag, v, 0, true).good() && std::isfinite(v)) return v;
        Sint32 n = 0;
        if (ds.findAndGetSint32(tag, n, 0, true).good()) return static_cast<double>(n);
        return std::nullopt;
    };
    m.ctdivol_mgy = deep(DCM_CTDIvol);
    DcmItem* phantom = nullptr;
    if (ds.findAndGetSequenceItem(DCM_CTDIPhantomTypeCodeSequence, phantom, 0, true).good() &&
        phantom) {
        m.ctdi_phantom_code = get_string(*phantom, DCM_CodeValue);
        m.ctdi_phantom = get_string(*phantom, DCM_CodeMeaning);
    }
    m.exposure_mas = deep(DCM_Exposure);
    if (!m.exposure_mas)
        if (auto uas = deep(DCM_ExposureInuAs)) m.exposure_mas = *uas / 1000.0;
    if (!m.exposure_mas) m.exposure_mas = deep(DCM_ExposureInmAs);
    m.tube_current_ma = deep(DCM_XRayTubeCurrent);
    if (!m.tube_current_ma) m.tube_current_ma = deep(DCM_XRayTubeCurrentInmA);
    m.exposure_time_ms = deep(DCM_ExposureTime);
    if (!m.exposure_time_ms) m.exposure_time_ms = deep(DCM_ExposureTimeInms);
    OFString mod;
    if (ds.findAndGetOFStringArray(DCM_ExposureModulationType, mod, true).good())
        m.exposure_modulation = mod.c_str();
    while (!m.exposure_modulation.empty() && m.exposure_modulation.back() == ' ')
        m.exposure_modulation.pop_back();
    m.contrast_agent = get_string(ds, DCM_ContrastBolusAgent);
    m.irradiation_event_uid = get_string(ds, DCM_IrradiationEventUID);
    m.reconstruction_diameter_mm = deep(DCM_ReconstructionDiameter);
    m.table_height_mm = deep(DCM_TableHeight);
}

// Metadata (de-identified by construction: only these tags are read)
// Every text value to UTF-8 per SpecificCharacterSet before it reaches any output
void read_metadata(DcmDataset& ds, FileHeader& h) {
    SeriesMetadata& m = h.meta;
    TextToUtf8 text(get_string(ds, DCM_SpecificCharacterSet));
    m.modality = text(get_string(ds, DCM_Modality));
    m.description = text(get_string(ds, DCM_SeriesDescription));
    m.manufacturer = text(get_string(ds, DCM_Manufacturer));
    m.model = text(get_string(ds, DCM_ManufacturerModelName));
    m.convolution_kernel = text(get_string(ds, DCM_ConvolutionKernel));
    m.body_part = text(get_string(ds, DCM_BodyPartExamined));
    m.image_type = text(get_string(ds, DCM_ImageType));
    m.photometric = text(get_string(ds, DCM_PhotometricInterpretation));
    h.text_problem = text.problem();
    m.sop_class_uid = h.sop_class_uid;
    m.kvp = get_double(ds, DCM_KVP);
    m.slice_thickness_mm = get_double(ds, DCM_SliceThickness);
    if (auto n = get_int(ds, DCM_SeriesNumber)) m.series_number = static_cast<int>(*n);
    m.window_centers = get_doubles(ds, DCM_WindowCenter);
    m.window_widths = get_doubles(ds, DCM_WindowWidth);
    m.transfer_syntaxes = {h.transfer_syntax_uid};
    read_dose_tags(ds, m);
}

[[noreturn]] void fail(const FileHeader& h, Errc code, const std::string& msg) {
    throw HeaderError(code, msg, h.series_uid);
}

// Encapsulated documents are listed as a series of their own; other non-images skipped.
// True when the file is one of them (h.skip says which). An image (Rows and Columns set, no
// non-image SOP class) without PixelData is a file cut before or inside its PixelData element
// header: a bad slice of its series, never a silently skipped "non-image" (corrupt corpus).
bool classify_non_image(FileHeader& h, bool has_pixels, bool has_image_size) {
    if (starts_with(h.sop_class_uid, kEncapsulatedDocument)) {
        h.skip = SkipKind::Document;
        h.skip_reason = short_class_name(h.sop_class_name) + " document, not an image volume";
        return true;
    }
    if (auto what = non_image_class(h.sop_class_uid)) {
        h.skip = SkipKind::NonImage;
        h.skip_reason = "non-image object: " + *what;
        return true;
    }
    if (!has_pixels && has_image_size)
        fail(h, Errc::BadDicom,
             h.file.string() +
                 ": image without PixelData (Rows and Columns set): truncated before its pixels?");
    if (!has_pixels) {
        h.skip = SkipKind::NonImage;
        h.skip_reason = "no PixelData (not an image)";
        return true;
    }
    return false;
}

// Pixel layout, refusing absurd sizes before anything allocates (SPEC §10). True when the
// image is colour (listed, never imported: h.skip is Colour).
bool read_pixel_layout(DcmDataset& ds, FileHeader& h, const std::string& name) {
    SeriesMetadata& m = h.meta;
    const auto rows = get_int(ds, DCM_Rows);
    const auto cols = get_int(ds, DCM_Columns);
    if (!rows || !cols || *rows <= 0 || *cols <= 0)
        fail(h, Errc::BadDicom, name + ": missing or zero Rows/Columns");
    h.rows = *rows;
    h.columns = *cols;
    if (auto f = get_int(ds, DCM_NumberOfFrames)) h.frames = *f;
    if (h.frames < 1) fail(h, Errc::BadDicom, name + ": NumberOfFrames < 1");
    h.samples_per_pixel = static_cast<int>(get_int(ds, DCM_SamplesPerPixel).value_or(1));
    h.bits_allocated = static_cast<int>(get_int(ds, DCM_BitsAllocated).value_or(16));
    h.bits_stored = static_cast<int>(get_int(ds, DCM_BitsStored).value_or(h.bits_allocated));
    h.high_bit = static_cast<int>(get_int(ds, DCM_HighBit).value_or(h.bits_stored - 1));
    h.pixel_representation = static_cast<int>(get_int(ds, DCM_PixelRepresentation).value_or(0));
    m.bits_allocated = h.bits_allocated;
    m.bits_stored = h.bits_stored;
    m.pixel_representation = h.pixel_representation;

    const long double voxels = static_cast<long double>(h.rows) * h.columns * h.frames;
    if (voxels > static_cast<long double>(core::kMaxVoxels))
        fail(h, Errc::LimitExceeded,
             name + ": " + std::to_string(h.rows) + " x " + std::to_string(h.columns) + " x " +
                 std::to_string(h.frames) + " frames exceeds the limit of " +
                 std::to_string(core::kMaxVoxels) + " voxels");
    // Per-frame records are allocated per frame: bound them too
    constexpr std::int64_t kMaxFrames = std::int64_t{1} << 18;
    if (h.frames > kMaxFrames)
        fail(h, Errc::LimitExceeded,
             name + ": NumberOfFrames " + std::to_string(h.frames) + " exceeds the limit of " +
                 std::to_string(kMaxFrames));
    if (h.samples_per_pixel != 1) {
        h.skip = SkipKind::Colour;
        h.skip_reason = "colour " + short_class_name(h.sop_class_name) + " image (" +
                        (m.photometric.empty() ? std::string("no photometric") : m.photometric) +
                        ", SamplesPerPixel " + std::to_string(h.samples_per_pixel) +
                        "), not a scalar volume";
        return true;
    }
    if (h.bits_allocated != 8 && h.bits_allocated != 16)
        fail(h, Errc::Unsupported,
             name + ": BitsAllocated " + std::to_string(h.bits_allocated) +
                 " not supported (8 or 16)");
    if (h.bits_stored < 1 || h.bits_stored > h.bits_allocated || h.high_bit < h.bits_stored - 1 ||
        h.high_bit >= h.bits_allocated)
        fail(h, Errc::BadDicom, name + ": inconsistent BitsStored/HighBit/BitsAllocated");

    // Native pixel data must hold Rows × Columns × frames samples
    if (!DcmXfer(ds.getOriginalXfer()).isEncapsulated()) {
        DcmElement* pd = nullptr;
        if (ds.findAndGetElement(DCM_PixelData, pd).good() && pd) {
            const auto need = static_cast<std::uint64_t>(voxels) * (h.bits_allocated / 8);
            const std::uint64_t have = pd->getLength();
            if (have < need)
                fail(h, Errc::BadDicom,
                     name + ": PixelData has " + std::to_string(have) + " bytes, " +
                         std::to_string(need) + " needed for Rows x Columns x frames");
        }
    }
    return false;
}

// Padding, slice spacing and tilt tags; localizer / scout (SPEC §3): ImageType value 3 LOCALIZER
void read_acquisition(DcmDataset& ds, FileHeader& h) {
    SeriesMetadata& m = h.meta;
    if (auto pad = get_int(ds, DCM_PixelPaddingValue)) h.pixel_padding = *pad;
    if (h.pixel_padding) m.pixel_padding_value = static_cast<double>(*h.pixel_padding);
    if (auto lim = get_int(ds, DCM_PixelPaddingRangeLimit); lim && h.pixel_padding)
        m.pixel_padding_range_limit = static_cast<double>(*lim);
    h.spacing_between_slices = get_double(ds, DCM_SpacingBetweenSlices);
    h.gantry_tilt_deg = get_double(ds, DCM_GantryDetectorTilt);
    if (m.image_type.find("LOCALIZER") != std::string::npos) {
        h.skip = SkipKind::Localizer;
        h.skip_reason = "localizer (ImageType " + m.image_type + ")";
    }
}

// Siemens mosaic: count of tiles from the CSA image header, else (0019,100A)
void read_mosaic(DcmDataset& ds, FileHeader& h) {
    h.mosaic = h.meta.image_type.find("MOSAIC") != std::string::npos;
    if (!h.mosaic) return;
    const Uint8* csa = nullptr;
    unsigned long csa_len = 0;
    if (ds.findAndGetUint8Array(DcmTagKey(0x0029, 0x1010), csa, &csa_len).good() && csa) {
        const auto nv_mosaic = csa_values(csa, csa_len, "NumberOfImagesInMosaic", 1);
        if (!nv_mosaic.empty()) h.mosaic_images = std::atoi(nv_mosaic[0].c_str());
        const auto nv = csa_values(csa, csa_len, "SliceNormalVector", 3);
        if (nv.size() == 3)
            h.csa_slice_normal = core::Vec3{std::atof(nv[0].c_str()), std::atof(nv[1].c_str()),
                                            std::atof(nv[2].c_str())};
    }
    if (h.mosaic_images <= 0)
        if (auto n = get_int(ds, DcmTagKey(0x0019, 0x100a))) h.mosaic_images = *n;
    if (h.mosaic_images > 4096) h.mosaic_images = 0;  // implausible: reported as unsupported
}

// Per-frame geometry: classic tags, then shared groups, then per-frame groups
void read_frame_geometry(DcmDataset& ds, FileHeader& h) {
    SeriesMetadata& m = h.meta;
    FrameHeader base;
    if (auto a = get_array<3>(ds, DCM_ImagePositionPatient))
        base.position = core::Vec3{(*a)[0], (*a)[1], (*a)[2]};
    base.orientation = get_array<6>(ds, DCM_ImageOrientationPatient);
    base.pixel_spacing = get_array<2>(ds, DCM_PixelSpacing);
    base.slope = get_double(ds, DCM_RescaleSlope).value_or(1.0);
    base.intercept = get_double(ds, DCM_RescaleIntercept).value_or(0.0);
    base.philips_scale_slope = philips_scale_slope(ds, false);
    base.window_centers = m.window_centers;
    base.window_widths = m.window_widths;
    DcmItem* shared = nullptr;
    if (ds.findAndGetSequenceItem(DCM_SharedFunctionalGroupsSequence, shared, 0).good() && shared) {
        h.enhanced = true;
        read_functional_group(*shared, base);
    }
    h.frame_headers.assign(static_cast<std::size_t>(h.frames), base);
    DcmSequenceOfItems* per_frame = nullptr;
    if (ds.findAndGetSequence(DCM_PerFrameFunctionalGroupsSequence, per_frame).good() &&
        per_frame) {
        h.enhanced = true;
        const auto n =
            std::min<unsigned long>(per_frame->card(), static_cast<unsigned long>(h.frames));
        for (unsigned long i = 0; i < n; ++i)
            if (DcmItem* item = per_frame->getItem(i))
                read_functional_group(*item, h.frame_headers[i]);
    }
    for (auto& f : h.frame_headers) fix_slope(f);
    // Enhanced objects carry their windows in the Frame VOI LUT functional group (PS3.3
    // C.7.6.16.2.10): shared first, else the first frame's.
    if (m.window_centers.empty()) {
        DcmItem* group = shared;
        if (!frame_voi_lut(group) && per_frame && per_frame->card() > 0)
            group = per_frame->getItem(0);
        if (DcmItem* voi = frame_voi_lut(group)) {
            m.window_centers = get_doubles(*voi, DCM_WindowCenter);
            m.window_widths = get_doubles(*voi, DCM_WindowWidth);
        }
    }
    m.rescale_slope = h.frame_headers.front().slope;
    m.rescale_intercept = h.frame_headers.front().intercept;
    m.frame_type = h.frame_headers.front().frame_type;
}

}  // namespace

FileHeader read_file_header(const fs::path& file) {
    const std::string name = file.string();
    FileHeader h;
    h.file = file;

    // Parse (pixel data and other long values stay on disk: maxReadLength 4 KiB)
    std::error_code ec;
    const auto size = fs::file_size(file, ec);
    if (ec) throw Error(Errc::InputMissing, name + ": cannot read (" + ec.message() + ")");
    if (size == 0) throw Error(Errc::BadDicom, name + ": empty file (0 bytes), not DICOM");
    quiet_dcmtk_log();
    DcmFileFormat ff;
    const OFCondition st =
        ff.loadFile(name.c_str(), EXS_Unknown, EGL_noChange, 4096, ERM_autoDetect);
    DcmDataset& ds = *ff.getDataset();
    if (st.bad())  // a truncated file still names its series, so the series can report it
        throw HeaderError(Errc::BadDicom, name + ": not readable as DICOM (" + st.text() + ")",
                          get_string(ds, DCM_SeriesInstanceUID));

    read_identity(ds, *ff.getMetaInfo(), h);
    const bool has_pixels = ds.tagExists(DCM_PixelData);
    if (h.sop_class_uid.empty() && !has_pixels && !ds.tagExists(DCM_Rows))
        throw Error(Errc::BadDicom, name + ": not DICOM (no SOPClassUID, no image tags)");
    read_metadata(ds, h);
    if (classify_non_image(h, has_pixels, ds.tagExists(DCM_Rows) && ds.tagExists(DCM_Columns)))
        return h;
    if (read_pixel_layout(ds, h, name)) return h;
    read_acquisition(ds, h);
    read_mosaic(ds, h);
    read_frame_geometry(ds, h);
    read_image_keys(ds, h);  // issue 31: time points (read_keys.cpp)
    return h;
}

}  // namespace planecast::dicom::detail
