// SPDX-License-Identifier: Apache-2.0 — planecast/dicom/dose.hpp: a CT series' dose and exposure
// values from its image headers and from a Radiation Dose SR in the folder (issue 30,
// docs/report.md "Dose"). Absent values stay absent; nothing is estimated.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <planecast/dicom/series.hpp>

namespace planecast::dicom {

/// One irradiation event of a CT Radiation Dose SR (TID 10013 CT Irradiation Event Data).
struct SrAcquisition {
    std::string irradiation_event_uid;      ///< (113769) Irradiation Event UID
    std::string acquisition_type;           ///< (113820) code meaning, e.g. "Spiral Acquisition"
    std::optional<double> ctdivol_mgy;      ///< (113830) Mean CTDIvol
    std::optional<double> dlp_mgycm;        ///< (113838) DLP
    std::string phantom;                    ///< (113835) CTDIw Phantom Type, code meaning
    std::string phantom_code;               ///< its code value (113690 head, 113691 body)
    std::optional<double> kvp;              ///< (113733) KVP
    std::optional<double> scan_length_mm;   ///< (113825) Scanning Length
    std::optional<double> exposure_time_s;  ///< (113824) Exposure Time
    std::optional<double> tube_current_ma;  ///< (113734) X-Ray Tube Current
};

/// The dose-relevant content of one Radiation Dose SR file.
struct DoseSr {
    std::filesystem::path file;
    std::string study_uid;
    std::optional<double> total_dlp_mgycm;  ///< (113813) CT Dose Length Product Total
    std::vector<SrAcquisition> acquisitions;
};

/// Radiation Dose SR files (X-Ray / Enhanced X-Ray Radiation Dose SR storage) under `folder`
/// (recursive) whose StudyInstanceUID is `study_uid` (any study when empty). Unreadable files
/// are not dose reports and are passed over.
std::vector<std::filesystem::path> find_dose_srs(const std::filesystem::path& folder,
                                                 const std::string& study_uid);

/// Reads one Radiation Dose SR; throws Error{BadDicom} naming the file when it is not one.
DoseSr read_dose_sr(const std::filesystem::path& file);

/// One reported value: what, its unit, and where it came from ("header", "RDSR", "derived"),
/// or absent (source empty) with `note` saying why.
struct DoseValue {
    std::optional<double> value;
    std::string unit, source, note;
};
struct DoseText {
    std::string value, source, note;
};

/// The series' dose and exposure summary. The SR wins where both carry a value; every value
/// says its source. `notes` lists disagreements and ambiguities (one line each, no PHI).
struct DoseSummary {
    DoseValue ctdivol;              ///< mGy
    DoseValue dlp;                  ///< mGy·cm (this acquisition's; study total separately)
    DoseValue dlp_total;            ///< mGy·cm, the SR's accumulated total
    DoseText phantom;               ///< "head 16 cm" / "body 32 cm" (+ code meaning)
    DoseValue kvp;                  ///< kV
    DoseValue mas;                  ///< mAs (per rotation/image as the header states it)
    DoseText modulation;            ///< ExposureModulationType
    DoseValue scan_length;          ///< mm, the SR's irradiated Scanning Length
    DoseValue reconstructed_range;  ///< mm, derived: span of slice positions + SliceThickness
    int dose_sr_files = 0;
    std::vector<std::string> notes;
};

/// Combines the series' header values with the matching SR acquisition: the one whose
/// Irradiation Event UID the header names, else the only non-localizer acquisition.
DoseSummary summarize_dose(const SeriesInfo& series, const std::vector<DoseSr>& srs);

/// "head 16 cm" for 113690 (IEC Head Dosimetry Phantom), "body 32 cm" for 113691 (IEC Body),
/// else the code meaning as given (DICOM CID 4052).
std::string phantom_label(const std::string& code_value, const std::string& code_meaning);

}  // namespace planecast::dicom
