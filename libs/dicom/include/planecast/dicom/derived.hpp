// SPDX-License-Identifier: Apache-2.0 — planecast/dicom/derived.hpp: derived objects that go
// back to the PACS beside the scan: Secondary Capture of RGB renders and Encapsulated PDF.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace planecast::dicom {

/// Study-level attributes of one source file that SeriesMetadata leaves out on purpose.
/// The `phi_*` fields are the Patient and General Study identity (PHI): they are copied into
/// derived objects only when DerivedOptions::copy_patient asks for it, never shown otherwise.
struct SourceStudy {
    std::string study_uid, frame_of_reference_uid, sop_class_uid;
    std::string study_description, series_description, protocol_name, body_part, modality;
    /// SpecificCharacterSet of the copied names: the source's, or "ISO_IR 192" when its text
    /// was converted to UTF-8 (every string here is UTF-8).
    std::string character_set;
    std::string text_problem;  ///< non-empty: some text was not convertible (U+FFFD shown)
    std::string phi_patient_name, phi_patient_id, phi_birth_date, phi_sex;
    std::string phi_study_date, phi_study_time, phi_accession, phi_study_id, phi_referring;
};

/// Reads the header of `file` (pixel data not loaded). Throws Error{BadDicom} naming the file.
SourceStudy read_source_study(const std::filesystem::path& file);

/// One 8-bit RGB image, row-major, top row first, 3 bytes per pixel.
struct RgbImage {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgb;
    std::string comment;  ///< ImageComments, e.g. "volume render, trilinear sampler" (no PHI)
};

struct DerivedOptions {
    /// true: Patient module, StudyDate/Time, AccessionNumber, StudyID and ReferringPhysician
    /// copied from the source; false: PatientName "PSEUDONYM^<pseudonym>", PatientID and
    /// StudyID = `pseudonym`, birth date, sex, dates, accession and referring physician empty.
    /// StudyInstanceUID is kept in both cases, so the objects join the source study.
    bool copy_patient = false;
    /// DICOM PS3.15 Annex E Basic Application Level Confidentiality Profile (docs/dicom.md):
    /// as copy_patient = false, and in addition StudyInstanceUID replaced by a new UID mapped
    /// consistently from the source's ("2.25." hash, the same for every object of one study),
    /// series and instance UIDs derived from that one, no BodyPartExamined, SeriesDescription
    /// or ImageComments, PatientIdentityRemoved YES, DeidentificationMethod and its code
    /// sequence (113100 Basic Application Confidentiality Profile). Excludes copy_patient.
    bool deidentify = false;
    std::string pseudonym = "PLANECAST";
    std::string series_description = "planecast report";
    int series_number = 9900;  ///< SC series; the PDF series is series_number + 1
    std::string software_version = "planecast";
    std::string document_title = "planecast research report";
};

struct DerivedSummary {
    std::string sc_series_uid, pdf_series_uid;  ///< pdf_series_uid empty without a PDF
    std::vector<std::string> files;             ///< names written into the folder
};

/// Writes images[i] as SC_NNNN.dcm (Secondary Capture Image Storage, SC Equipment module,
/// ConversionType WSD, RGB) and, when `pdf` is non-empty, DOC_0001.dcm (Encapsulated PDF
/// Storage) into the existing folder `dir`, Explicit VR Little Endian. UIDs are "2.25." hashes
/// of the study, source series and content (deterministic). Throws Error{WriteFailed}.
DerivedSummary write_derived_series(const SourceStudy& source, std::span<const RgbImage> images,
                                    const std::filesystem::path& pdf, const DerivedOptions& options,
                                    const std::filesystem::path& dir);

/// "3.6.7" (OFFIS_DCMTK_VERSION_STRING of the DCMTK this library was built with).
std::string dcmtk_version();

}  // namespace planecast::dicom
