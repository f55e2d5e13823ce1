// SPDX-License-Identifier: Apache-2.0 — libs/dicom/src/write_derived_objects.cpp: Secondary
// Capture (PS3.3 A.8.1) of RGB renders and Encapsulated PDF (A.45.1), joined to the source study.
#include <algorithm>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcfilefo.h>
#include <dcmtk/dcmdata/dcuid.h>

#include <planecast/core/error.hpp>
#include <planecast/dicom/derived.hpp>
#include <planecast/dicom/uid.hpp>

namespace planecast::dicom {
namespace {

namespace fs = std::filesystem;
void put(DcmItem& ds, const DcmTagKey& tag, const std::string& value, const fs::path& file) {
    const OFCondition c = ds.putAndInsertString(tag, value.c_str());
    if (c.bad())
        throw Error(Errc::WriteFailed,
                    file.string() + ": cannot set " + DcmTag(tag).getTagName() + ": " + c.text());
}

void put_u16(DcmItem& ds, const DcmTagKey& tag, Uint16 value, const fs::path& file) {
    const OFCondition c = ds.putAndInsertUint16(tag, value);
    if (c.bad())
        throw Error(Errc::WriteFailed,
                    file.string() + ": cannot set " + DcmTag(tag).getTagName() + ": " + c.text());
}

// --deidentify: the study UID mapped consistently (same source study, same new UID), else kept
std::string study_uid(const SourceStudy& src, const DerivedOptions& o) {
    return o.deidentify ? uid_from_hash("planecast PS3.15 Basic Profile\n" + src.study_uid)
                        : src.study_uid;
}

// Patient module attributes of a de-identified object (PS3.3 C.7.1.1, PS3.15 E.1.1 item 6)
void put_deidentified(DcmItem& ds, const fs::path& file) {
    put(ds, DCM_PatientIdentityRemoved, "YES", file);
    put(ds, DCM_DeidentificationMethod, "PS3.15 Basic Profile (planecast --deidentify)", file);
    DcmItem* code = nullptr;
    const OFCondition c =
        ds.findOrCreateSequenceItem(DCM_DeidentificationMethodCodeSequence, code, -2);
    if (c.bad() || !code)
        throw Error(Errc::WriteFailed, file.string() + ": DeidentificationMethodCodeSequence");
    put(*code, DCM_CodeValue, "113100", file);
    put(*code, DCM_CodingSchemeDesignator, "DCM", file);
    put(*code, DCM_CodeMeaning, "Basic Application Confidentiality Profile", file);
}

// Patient, General Study, SOP Common and both equipment modules, shared by SC and PDF
void put_common(DcmItem& ds, const SourceStudy& src, const DerivedOptions& o, const char* sop_class,
                const std::string& sop_uid, const fs::path& file) {
    // SOP Common (C.12.1): the character set only when copied names may need it
    if ((o.copy_patient || (!o.deidentify && src.character_set == "ISO_IR 192")) &&
        !src.character_set.empty())
        put(ds, DCM_SpecificCharacterSet, src.character_set, file);
    put(ds, DCM_SOPClassUID, sop_class, file);
    put(ds, DCM_SOPInstanceUID, sop_uid, file);
    // Patient (C.7.1.1) and General Study (C.7.2.1): copied only on request (docs/report.md);
    // otherwise the pseudonym, and the type 2 attributes present but empty
    const bool copy = o.copy_patient;
    put(ds, DCM_PatientName, copy ? src.phi_patient_name : "PSEUDONYM^" + o.pseudonym, file);
    put(ds, DCM_PatientID, copy ? src.phi_patient_id : o.pseudonym, file);
    put(ds, DCM_PatientBirthDate, copy ? src.phi_birth_date : "", file);
    put(ds, DCM_PatientSex, copy ? src.phi_sex : "", file);
    put(ds, DCM_StudyInstanceUID, study_uid(src, o), file);
    put(ds, DCM_StudyDate, copy ? src.phi_study_date : "", file);
    put(ds, DCM_StudyTime, copy ? src.phi_study_time : "", file);
    put(ds, DCM_ReferringPhysicianName, copy ? src.phi_referring : "", file);
    put(ds, DCM_StudyID, copy ? src.phi_study_id : o.pseudonym.substr(0, 16), file);
    put(ds, DCM_AccessionNumber, copy ? src.phi_accession : "", file);
    // General Equipment (C.7.5.1) and SC Equipment (C.8.6.1): workstation-made (WSD)
    put(ds, DCM_Manufacturer, "planecast", file);
    put(ds, DCM_SoftwareVersions, o.software_version, file);
    put(ds, DCM_ConversionType, "WSD", file);
    if (o.deidentify) put_deidentified(ds, file);
}

void save(DcmFileFormat& ff, const fs::path& file) {
    const OFCondition c = ff.saveFile(file.c_str(), EXS_LittleEndianExplicit, EET_ExplicitLength,
                                      EGL_recalcGL, EPD_withoutPadding, 0, 0, EWM_createNewMeta);
    if (c.bad()) throw Error(Errc::WriteFailed, file.string() + ": " + c.text());
    // saveFile does not see a failed fwrite (full disk): read the file back (issue 14)
    DcmFileFormat back;
    if (back.loadFile(file.c_str()).bad() || back.getDataset()->card() != ff.getDataset()->card())
        throw Error(Errc::WriteFailed, file.string() +
                                           ": could not be written (the file does "
                                           "not read back; is the disk full?)");
}

std::string number_name(const char* prefix, int n) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%s_%04d.dcm", prefix, n);
    return buf;
}

// Secondary Capture Image (A.8.1) of one render, instance `number` of the series
void write_secondary_capture(const SourceStudy& src, const DerivedOptions& o, const RgbImage& im,
                             int number, const std::string& series_uid, const std::string& sop_uid,
                             const fs::path& file) {
    const bool describe = !o.deidentify;  // SeriesDescription, ImageComments: X in PS3.15
    DcmFileFormat ff;
    DcmDataset& ds = *ff.getDataset();
    put_common(ds, src, o, UID_SecondaryCaptureImageStorage, sop_uid, file);
    // General Series (C.7.3.1): OT, the modality of a workstation-made image
    put(ds, DCM_Modality, "OT", file);
    put(ds, DCM_SeriesInstanceUID, series_uid, file);
    put(ds, DCM_SeriesNumber, std::to_string(o.series_number), file);
    if (describe) put(ds, DCM_SeriesDescription, o.series_description, file);
    // Laterality is type 2C for paired parts; BodyPartExamined (not PHI) says which part
    if (src.body_part.empty() || o.deidentify)
        put(ds, DCM_Laterality, "", file);
    else
        put(ds, DCM_BodyPartExamined, src.body_part, file);
    // General Image (C.7.6.1): no patient orientation for a 3-D render (type 2C, empty)
    put(ds, DCM_InstanceNumber, std::to_string(number), file);
    put(ds, DCM_PatientOrientation, "", file);
    put(ds, DCM_ImageType, "DERIVED\\SECONDARY", file);
    put(ds, DCM_BurnedInAnnotation, "NO", file);
    if (describe && !im.comment.empty()) put(ds, DCM_ImageComments, im.comment, file);
    // Image Pixel (C.7.6.3): 8-bit RGB, colour-by-pixel
    put_u16(ds, DCM_SamplesPerPixel, 3, file);
    put(ds, DCM_PhotometricInterpretation, "RGB", file);
    put_u16(ds, DCM_PlanarConfiguration, 0, file);
    put_u16(ds, DCM_Rows, static_cast<Uint16>(im.height), file);
    put_u16(ds, DCM_Columns, static_cast<Uint16>(im.width), file);
    put_u16(ds, DCM_BitsAllocated, 8, file);
    put_u16(ds, DCM_BitsStored, 8, file);
    put_u16(ds, DCM_HighBit, 7, file);
    put_u16(ds, DCM_PixelRepresentation, 0, file);
    const OFCondition c = ds.putAndInsertUint8Array(DCM_PixelData, im.rgb.data(),
                                                    static_cast<unsigned long>(im.rgb.size()));
    if (c.bad()) throw Error(Errc::WriteFailed, file.string() + ": PixelData: " + c.text());
    save(ff, file);
}

// The PDF's bytes (never empty)
std::string read_pdf(const fs::path& pdf) {
    std::ifstream in(pdf, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in && !in.eof()) throw Error(Errc::InputMissing, pdf.string() + ": cannot read");
    if (bytes.empty()) throw Error(Errc::WriteFailed, pdf.string() + ": the PDF is empty");
    return bytes;
}

// Encapsulated PDF (A.45.1): its own series, modality DOC
void write_encapsulated_pdf(const SourceStudy& src, const DerivedOptions& o,
                            const std::string& bytes, const std::string& series_uid,
                            const std::string& sop_uid, const fs::path& file) {
    const bool describe = !o.deidentify;  // SeriesDescription: X in PS3.15
    DcmFileFormat ff;
    DcmDataset& ds = *ff.getDataset();
    put_common(ds, src, o, UID_EncapsulatedPDFStorage, sop_uid, file);
    // Encapsulated Document Series (C.24.1)
    put(ds, DCM_Modality, "DOC", file);
    put(ds, DCM_SeriesInstanceUID, series_uid, file);
    put(ds, DCM_SeriesNumber, std::to_string(o.series_number + 1), file);
    if (describe) put(ds, DCM_SeriesDescription, o.series_description, file);
    // Encapsulated Document (C.24.2)
    put(ds, DCM_InstanceNumber, "1", file);
    put(ds, DCM_ContentDate, "", file);
    put(ds, DCM_ContentTime, "", file);
    put(ds, DCM_AcquisitionDateTime, "", file);
    put(ds, DCM_BurnedInAnnotation, "NO", file);
    put(ds, DCM_DocumentTitle, o.document_title, file);
    {
        const OFCondition c = ds.insertEmptyElement(DCM_ConceptNameCodeSequence);
        if (c.bad()) throw Error(Errc::WriteFailed, file.string() + ": " + c.text());
    }
    put(ds, DCM_MIMETypeOfEncapsulatedDocument, "application/pdf", file);
    const OFCondition c1 =
        ds.putAndInsertUint32(DCM_EncapsulatedDocumentLength, static_cast<Uint32>(bytes.size()));
    if (c1.bad()) throw Error(Errc::WriteFailed, file.string() + ": " + c1.text());
    // OB of even length: a trailing NUL pads an odd-length PDF (PS3.3 C.24.2.1)
    std::string padded = bytes;
    if (padded.size() % 2 != 0) padded.push_back('\0');
    const OFCondition c2 = ds.putAndInsertUint8Array(DCM_EncapsulatedDocument,
                                                     reinterpret_cast<const Uint8*>(padded.data()),
                                                     static_cast<unsigned long>(padded.size()));
    if (c2.bad()) throw Error(Errc::WriteFailed, file.string() + ": " + c2.text());
    save(ff, file);
}

}  // namespace

DerivedSummary write_derived_series(const SourceStudy& src, std::span<const RgbImage> images,
                                    const fs::path& pdf, const DerivedOptions& o,
                                    const fs::path& dir) {
    if (o.deidentify && o.copy_patient)
        throw Error(Errc::Usage, "--deidentify and --show-phi exclude each other");
    DerivedSummary out;
    // De-identified: no source series description enters the UIDs either
    const std::string base = study_uid(src, o) + "\n" +
                             (o.deidentify ? std::string() : src.series_description) + "\n" +
                             o.series_description + "\n";
    out.sc_series_uid = uid_from_hash(base + "sc-series");

    // Secondary Capture Image (A.8.1): one file per render
    for (std::size_t i = 0; i < images.size(); ++i) {
        const RgbImage& im = images[i];
        const std::string name = number_name("SC", static_cast<int>(i + 1));
        const fs::path file = dir / name;
        if (im.width <= 0 || im.height <= 0 || im.width > 65535 || im.height > 65535 ||
            im.rgb.size() != static_cast<std::size_t>(im.width) * im.height * 3)
            throw Error(Errc::Internal, file.string() + ": image size does not match its pixels");
        std::string content(im.rgb.begin(), im.rgb.end());
        const std::string sop_uid =
            uid_from_hash(base + "sc " + std::to_string(i) + "\n" + im.comment + "\n" + content);
        write_secondary_capture(src, o, im, static_cast<int>(i + 1), out.sc_series_uid, sop_uid,
                                file);
        out.files.push_back(name);
    }

    // Encapsulated PDF (A.45.1): its own series, modality DOC
    if (!pdf.empty()) {
        const std::string bytes = read_pdf(pdf);
        const std::string name = number_name("DOC", 1);
        const fs::path file = dir / name;
        out.pdf_series_uid = uid_from_hash(base + "pdf-series");
        write_encapsulated_pdf(src, o, bytes, out.pdf_series_uid,
                               uid_from_hash(base + "pdf\n" + bytes), file);
        out.files.push_back(name);
    }
    return out;
}

}  // namespace planecast::dicom
