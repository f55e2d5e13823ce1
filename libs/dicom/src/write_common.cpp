// SPDX-License-Identifier: Apache-2.0 — libs/dicom/src/write_common.cpp: UIDs, DS formatting,
// the modules every phantom object carries, pixel rendering and saving with any syntax.
#include "write_common.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <numbers>

#include <dcmtk/dcmdata/dcpxitem.h>
#include <dcmtk/dcmdata/dcrleerg.h>
#include <dcmtk/dcmdata/dcrlerp.h>
#include <dcmtk/dcmjpeg/djencode.h>
#include <dcmtk/dcmjpeg/djrplol.h>
#include <dcmtk/dcmjpls/djencode.h>
#include <dcmtk/dcmjpls/djrparam.h>
#include <dcmtk/oflog/oflog.h>
#include <dcmtk/ofstd/ofstd.h>

#include <planecast/core/error.hpp>
#include <planecast/dicom/uid.hpp>
#include <planecast/dicom/write.hpp>

namespace planecast::dicom {
namespace {

std::uint64_t splitmix64(std::uint64_t z) noexcept {
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

// A standard normal deviate for pixel `n` of the stream `key` (Box–Muller, counter based, so
// the value does not depend on which thread renders which slice).
double gaussian(std::uint64_t key, std::uint64_t n) noexcept {
    const std::uint64_t a = splitmix64(key ^ splitmix64(2 * n));
    const std::uint64_t b = splitmix64(key ^ splitmix64(2 * n + 1));
    const double u1 = (double(a >> 11) + 1.0) * 0x1.0p-53;  // (0, 1]
    const double u2 = double(b >> 11) * 0x1.0p-53;          // [0, 1)
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

// The JPEG-LS encoder leaves the pad byte of an odd-length fragment uninitialised (seen as
// "FF D9 xx"); PS3.5 A.4 asks for a trailing NULL. Zero it so output is byte-reproducible.
void zero_fragment_padding(DcmDataset& ds, E_TransferSyntax xfer,
                           const DcmRepresentationParameter* params) {
    DcmElement* element = nullptr;
    if (ds.findAndGetElement(DCM_PixelData, element).bad() || element == nullptr) return;
    DcmPixelSequence* seq = nullptr;
    if (static_cast<DcmPixelData*>(element)
            ->getEncapsulatedRepresentation(xfer, params, seq)
            .bad() ||
        seq == nullptr)
        return;
    for (unsigned long i = 1; i < seq->card(); ++i) {  // item 0 is the offset table
        DcmPixelItem* item = nullptr;
        Uint8* bytes = nullptr;
        if (seq->getItem(item, i).bad() || item->getUint8Array(bytes).bad() || bytes == nullptr)
            continue;
        const Uint32 n = item->getLength();
        if (n >= 3 && bytes[n - 3] == 0xff && bytes[n - 2] == 0xd9) bytes[n - 1] = 0;
    }
}

}  // namespace

std::string derive_uid(const phantom::Scene& scene, std::string_view purpose) {
    std::string key = scene.canonical_json;
    key.append("\nseed=").append(std::to_string(scene.seed)).append("\n").append(purpose);
    return uid_from_hash(key);
}

std::string format_ds(double v) {
    if (v == 0.0 || !std::isfinite(v)) return "0";  // never "-0"
    char buf[32];
    for (int precision = 15; precision > 0; --precision) {
        std::snprintf(buf, sizeof buf, "%.*g", precision, v);
        if (std::string_view(buf).size() <= 16) return buf;
    }
    return "0";
}

std::int32_t stored_value(const phantom::Storage& s, double hu) noexcept {
    const double lo = s.is_signed ? -std::ldexp(1.0, s.bits_stored - 1) : 0.0;
    const double hi = s.is_signed ? std::ldexp(1.0, s.bits_stored - 1) - 1.0
                                  : std::ldexp(1.0, s.bits_stored) - 1.0;
    return static_cast<std::int32_t>(std::clamp(std::round((hu - s.intercept) / s.slope), lo, hi));
}

namespace detail {

std::string ds_list(std::initializer_list<double> values) {
    std::string out;
    for (double v : values) {
        if (!out.empty()) out.push_back('\\');
        out += format_ds(v);
    }
    return out;
}

Plane make_plane(core::Vec3 position, core::Vec3 row, core::Vec3 col, double row_spacing,
                 double col_spacing, int rows, int columns) {
    Plane p;
    p.position_ds = ds_list({position.x, position.y, position.z});
    p.orientation_ds = ds_list({row.x, row.y, row.z, col.x, col.y, col.z});
    p.spacing_ds = ds_list({row_spacing, col_spacing});
    // Parse back with DCMTK's own conversion: the doubles any DCMTK reader will get.
    auto back = [](double v) { return OFStandard::atof(format_ds(v).c_str()); };
    p.position = {back(position.x), back(position.y), back(position.z)};
    p.row = {back(row.x), back(row.y), back(row.z)};
    p.col = {back(col.x), back(col.y), back(col.z)};
    p.row_spacing = back(row_spacing);
    p.col_spacing = back(col_spacing);
    p.rows = rows;
    p.columns = columns;
    return p;
}

void require(const OFCondition& c, const std::filesystem::path& file, const char* what) {
    if (c.bad()) throw Error(Errc::WriteFailed, file.string() + ": " + what + ": " + c.text());
}

void put(DcmItem& item, const DcmTagKey& tag, const std::string& value) {
    const OFCondition c = item.putAndInsertString(tag, value.c_str());
    if (c.bad())
        throw Error(Errc::Internal,
                    std::string("cannot set ") + DcmTag(tag).getTagName() + ": " + c.text());
}

void put_u16(DcmItem& item, const DcmTagKey& tag, std::uint16_t value) {
    const OFCondition c = item.putAndInsertUint16(tag, value);
    if (c.bad())
        throw Error(Errc::Internal,
                    std::string("cannot set ") + DcmTag(tag).getTagName() + ": " + c.text());
}

bool needs_utf8(const phantom::Identity& id) {
    for (const std::string* s : {&id.patient_name, &id.patient_id, &id.sex, &id.birth_date,
                                 &id.study_date, &id.study_time, &id.accession, &id.institution,
                                 &id.study_description, &id.study_id, &id.series_description})
        for (unsigned char c : *s)
            if (c >= 0x80) return true;
    return false;
}

void put_common(DcmItem& ds, const phantom::Scene& scene, const SeriesIds& series,
                const char* sop_class_uid, const std::string& sop_instance_uid) {
    const phantom::Identity& id = scene.identity;
    // SOP Common (PS3.3 C.12.1)
    // ISO_IR 100 (Latin-1) unless a text holds non-ASCII bytes: scene text is UTF-8, so that
    // text is labelled ISO_IR 192 (UTF-8), never as Latin-1 (issue 18)
    put(ds, DCM_SpecificCharacterSet, needs_utf8(id) ? "ISO_IR 192" : "ISO_IR 100");
    put(ds, DCM_SOPClassUID, sop_class_uid);
    put(ds, DCM_SOPInstanceUID, sop_instance_uid);
    put(ds, DCM_InstanceCreationDate, id.study_date);
    put(ds, DCM_InstanceCreationTime, id.study_time);
    // Patient (C.7.1.1)
    put(ds, DCM_PatientName, id.patient_name);
    put(ds, DCM_PatientID, id.patient_id);
    put(ds, DCM_PatientBirthDate, id.birth_date);
    put(ds, DCM_PatientSex, id.sex);
    // General Study (C.7.2.1)
    put(ds, DCM_StudyInstanceUID, derive_uid(scene, "study"));
    put(ds, DCM_StudyDate, id.study_date);
    put(ds, DCM_StudyTime, id.study_time);
    put(ds, DCM_ReferringPhysicianName, "");
    put(ds, DCM_StudyID, id.study_id);
    put(ds, DCM_AccessionNumber, id.accession);
    if (!id.study_description.empty()) put(ds, DCM_StudyDescription, id.study_description);
    // General Series (C.7.3.1)
    put(ds, DCM_SeriesInstanceUID, series.uid);
    put(ds, DCM_SeriesNumber, std::to_string(series.number));
    put(ds, DCM_SeriesDate, id.study_date);
    put(ds, DCM_SeriesTime, id.study_time);
    put(ds, DCM_SeriesDescription, series.description);
    // General Equipment (C.7.5.1)
    put(ds, DCM_Manufacturer, "planecast");
    put(ds, DCM_InstitutionName, id.institution);
    put(ds, DCM_ManufacturerModelName, "planecast-phantom");
    put(ds, DCM_DeviceSerialNumber, "0");
    put(ds, DCM_SoftwareVersions, "planecast 0.1");
}

void put_pixel_description(DcmItem& ds, const phantom::Storage& s, int rows, int columns) {
    put_u16(ds, DCM_SamplesPerPixel, 1);
    put(ds, DCM_PhotometricInterpretation, "MONOCHROME2");
    put_u16(ds, DCM_Rows, static_cast<std::uint16_t>(rows));
    put_u16(ds, DCM_Columns, static_cast<std::uint16_t>(columns));
    put_u16(ds, DCM_BitsAllocated, 16);
    put_u16(ds, DCM_BitsStored, static_cast<std::uint16_t>(s.bits_stored));
    put_u16(ds, DCM_HighBit, static_cast<std::uint16_t>(s.bits_stored - 1));
    put_u16(ds, DCM_PixelRepresentation, s.is_signed ? 1 : 0);
}

void render_plane(const phantom::Scene& scene, const Plane& plane, double thickness_mm,
                  std::uint64_t noise_key, std::span<std::uint16_t> out) {
    const phantom::Acquisition& acq = scene.acquisition;
    const phantom::Storage& st = scene.storage;
    const core::Vec3 normal = core::normalized(cross(plane.row, plane.col));
    const double r2 = 0.25 * acq.padding_fov_mm * acq.padding_fov_mm;
    const double ci = 0.5 * (plane.columns - 1), cj = 0.5 * (plane.rows - 1);
    // Stored bits only: a negative value keeps its two's complement in the 16 allocated bits.
    const auto padding = static_cast<std::uint16_t>(static_cast<std::int32_t>(acq.padding_value));
    std::vector<core::Vec3> points;
    std::vector<std::size_t> index;
    std::vector<double> hu;
    for (int j = 0; j < plane.rows; ++j) {
        // Pixel centres of one row (PS3.3 C.7.6.2.1.1); padding outside the circular FOV
        points.clear();
        index.clear();
        const double dy = (j - cj) * plane.row_spacing;
        for (int i = 0; i < plane.columns; ++i) {
            const std::size_t n = static_cast<std::size_t>(j) * plane.columns + i;
            if (acq.padding_fov_mm > 0.0) {
                const double dx = (i - ci) * plane.col_spacing;
                if (dx * dx + dy * dy > r2) {
                    out[n] = padding;
                    continue;
                }
            }
            points.push_back(plane.position + plane.row * (i * plane.col_spacing) +
                             plane.col * (j * plane.row_spacing));
            index.push_back(n);
        }
        // The phantom (or its slab mean), then noise and quantisation
        hu.resize(points.size());
        if (acq.partial_volume_points > 0)
            phantom::hu_slab(scene.anatomy, points, normal, thickness_mm, acq.partial_volume_points,
                             hu);
        else
            phantom::hu_at(scene.anatomy, points, hu);
        for (std::size_t m = 0; m < points.size(); ++m) {
            double v = hu[m];
            if (acq.noise_sd_hu > 0.0) v += acq.noise_sd_hu * gaussian(noise_key, index[m]);
            out[index[m]] = static_cast<std::uint16_t>(stored_value(st, v) & 0xffff);
        }
    }
}

void register_codecs() {
    static std::once_flag once;
    std::call_once(once, [] {
        // Lossless only, and never a new SOP Instance UID on compression (EUC_never).
        DJEncoderRegistration::registerCodecs(ECC_lossyYCbCr, EUC_never);
        DJLSEncoderRegistration::registerCodecs(0, 0, 0, 0, OFTrue, 0, OFTrue, EJLSUC_never);
        DcmRLEEncoderRegistration::registerCodecs(OFFalse);
        // The JPEG-LS encoder opens a DicomImage, which logs an INFO line per image.
        OFLog::getLogger("dcmtk.dcmimgle").setLogLevel(OFLogger::WARN_LOG_LEVEL);
    });
}

void save(DcmFileFormat& file, phantom::TransferSyntax syntax, const std::filesystem::path& path) {
    DcmDataset* ds = file.getDataset();
    E_TransferSyntax xfer = EXS_LittleEndianExplicit;
    switch (syntax) {
        case phantom::TransferSyntax::ImplicitLittle:
            xfer = EXS_LittleEndianImplicit;
            break;
        case phantom::TransferSyntax::ExplicitLittle:
            xfer = EXS_LittleEndianExplicit;
            break;
        case phantom::TransferSyntax::ExplicitBig:
            xfer = EXS_BigEndianExplicit;
            break;
        case phantom::TransferSyntax::Deflated:
            xfer = EXS_DeflatedLittleEndianExplicit;
            break;
        case phantom::TransferSyntax::JpegLossless: {
            register_codecs();
            const DJ_RPLossless params(1, 0);  // process 14, selection value 1, no transform
            xfer = EXS_JPEGProcess14SV1;
            require(ds->chooseRepresentation(xfer, &params), path, "JPEG lossless encoding");
            zero_fragment_padding(*ds, xfer, &params);
            break;
        }
        case phantom::TransferSyntax::JpegLsLossless: {
            register_codecs();
            const DJLSRepresentationParameter params(0, OFTrue);
            xfer = EXS_JPEGLSLossless;
            require(ds->chooseRepresentation(xfer, &params), path, "JPEG-LS encoding");
            zero_fragment_padding(*ds, xfer, &params);
            break;
        }
        case phantom::TransferSyntax::Rle: {
            register_codecs();
            const DcmRLERepresentationParameter params;
            xfer = EXS_RLELossless;
            require(ds->chooseRepresentation(xfer, &params), path, "RLE encoding");
            break;
        }
    }
    if (!ds->canWriteXfer(xfer))
        throw Error(Errc::WriteFailed, path.string() + ": cannot encode in transfer syntax " +
                                           DcmXfer(xfer).getXferName());
    require(file.saveFile(path.c_str(), xfer, EET_ExplicitLength, EGL_recalcGL, EPD_noChange, 0, 0,
                          EWM_fileformat),
            path, "cannot write");
    // DCMTK's file stream does not report a failed fwrite (a full disk leaves an empty or cut
    // file and saveFile succeeds): read it back, every element there (issue 14)
    DcmFileFormat back;
    if (back.loadFile(path.c_str()).bad() || back.getDataset()->card() != ds->card())
        throw Error(Errc::WriteFailed, path.string() +
                                           ": could not be written (the file does "
                                           "not read back; is the disk full?)");
}

}  // namespace detail
}  // namespace planecast::dicom
