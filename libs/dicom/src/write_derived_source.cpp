// SPDX-License-Identifier: Apache-2.0 — libs/dicom/src/write_derived_source.cpp: the study-level
// attributes a derived object needs from its source file, and the DCMTK version string.
#include <string>

#include "read_internal.hpp"
#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcfilefo.h>
#include <dcmtk/dcmdata/dcuid.h>

#include <planecast/core/error.hpp>
#include <planecast/dicom/derived.hpp>

namespace planecast::dicom {
namespace {

std::string get(DcmItem& item, const DcmTagKey& tag) {
    OFString s;
    if (item.findAndGetOFStringArray(tag, s).bad()) return {};
    std::string out(s.c_str());
    while (!out.empty() && (out.back() == ' ' || out.back() == '\0')) out.pop_back();
    return out;
}

}  // namespace

SourceStudy read_source_study(const std::filesystem::path& file) {
    // Header only: elements longer than 4 KiB (pixel data) stay on disk; DCMTK's own log stays
    // quiet (the error names the file; planecast-cohort reads whole folders of headers)
    detail::quiet_dcmtk_log();
    DcmFileFormat ff;
    const OFCondition c =
        ff.loadFile(file.c_str(), EXS_Unknown, EGL_noChange, 4096, ERM_autoDetect);
    if (c.bad()) throw Error(Errc::BadDicom, file.string() + ": " + c.text());
    DcmDataset& ds = *ff.getDataset();
    SourceStudy s;
    s.study_uid = get(ds, DCM_StudyInstanceUID);
    s.frame_of_reference_uid = get(ds, DCM_FrameOfReferenceUID);
    s.sop_class_uid = get(ds, DCM_SOPClassUID);
    s.study_description = get(ds, DCM_StudyDescription);
    s.series_description = get(ds, DCM_SeriesDescription);
    s.protocol_name = get(ds, DCM_ProtocolName);
    s.body_part = get(ds, DCM_BodyPartExamined);
    s.modality = get(ds, DCM_Modality);
    s.character_set = get(ds, DCM_SpecificCharacterSet);
    s.phi_patient_name = get(ds, DCM_PatientName);
    s.phi_patient_id = get(ds, DCM_PatientID);
    s.phi_birth_date = get(ds, DCM_PatientBirthDate);
    s.phi_sex = get(ds, DCM_PatientSex);
    s.phi_study_date = get(ds, DCM_StudyDate);
    s.phi_study_time = get(ds, DCM_StudyTime);
    s.phi_accession = get(ds, DCM_AccessionNumber);
    s.phi_study_id = get(ds, DCM_StudyID);
    s.phi_referring = get(ds, DCM_ReferringPhysicianName);
    if (s.study_uid.empty())
        throw Error(Errc::BadDicom, file.string() + ": no StudyInstanceUID (0020,000D)");
    return s;
}

std::string dcmtk_version() { return OFFIS_DCMTK_VERSION_STRING; }

}  // namespace planecast::dicom
