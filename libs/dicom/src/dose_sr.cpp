// SPDX-License-Identifier: Apache-2.0 — libs/dicom/src/dose_sr.cpp: CT Radiation Dose SR
// content (TID 10011 / 10013) and the series' dose summary: header values, SR values, which won.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "read_internal.hpp"
#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcfilefo.h>
#include <dcmtk/dcmdata/dcitem.h>
#include <dcmtk/dcmdata/dcsequen.h>
#include <dcmtk/dcmdata/dcuid.h>

#include <planecast/core/error.hpp>
#include <planecast/dicom/dose.hpp>

namespace planecast::dicom {
namespace {

namespace fs = std::filesystem;

std::string str(DcmItem& item, const DcmTagKey& tag) {
    OFString s;
    if (!item.findAndGetOFStringArray(tag, s).good()) return {};
    std::string out(s.c_str());
    while (!out.empty() && (out.back() == ' ' || out.back() == '\0')) out.pop_back();
    return out;
}

// The code value of the first item of a code sequence ("" when absent)
std::string code_of(DcmItem& item, const DcmTagKey& seq, std::string* meaning = nullptr) {
    DcmItem* c = nullptr;
    if (!item.findAndGetSequenceItem(seq, c, 0).good() || !c) return {};
    if (meaning) *meaning = str(*c, DCM_CodeMeaning);
    return str(*c, DCM_CodeValue);
}

// A NUM content item's value converted to `unit` (mm, mGy.cm, s ...): nullopt for other units
std::optional<double> numeric(DcmItem& item, const std::string& unit) {
    DcmItem* mv = nullptr;
    if (!item.findAndGetSequenceItem(DCM_MeasuredValueSequence, mv, 0).good() || !mv) return {};
    Float64 v = 0.0;
    if (!mv->findAndGetFloat64(DCM_NumericValue, v).good() || !std::isfinite(v)) return {};
    const std::string u = code_of(*mv, DCM_MeasurementUnitsCodeSequence);
    if (u == unit) return v;
    if (unit == "mm" && u == "cm") return v * 10.0;
    if (unit == "mGy.cm" && (u == "mGy*cm" || u == "mGycm")) return v;
    if (unit == "s" && u == "ms") return v / 1000.0;
    return std::nullopt;
}

// Fills `a` (and `total`) from the content items under `container`, recursively
void walk(DcmItem& container, SrAcquisition* a, DoseSr& sr) {
    DcmSequenceOfItems* seq = nullptr;
    if (!container.findAndGetSequence(DCM_ContentSequence, seq).good() || !seq) return;
    for (unsigned long i = 0; i < seq->card(); ++i) {
        DcmItem* it = seq->getItem(i);
        if (!it) continue;
        const std::string type = str(*it, DCM_ValueType);
        const std::string name = code_of(*it, DCM_ConceptNameCodeSequence);
        if (type == "CONTAINER" && name == "113819") {  // CT Acquisition
            sr.acquisitions.emplace_back();
            walk(*it, &sr.acquisitions.back(), sr);
            continue;
        }
        if (type == "CONTAINER") {
            walk(*it, a, sr);
            continue;
        }
        if (name == "113813" && type == "NUM") sr.total_dlp_mgycm = numeric(*it, "mGy.cm");
        if (!a) continue;
        if (name == "113830") a->ctdivol_mgy = numeric(*it, "mGy");
        if (name == "113838") a->dlp_mgycm = numeric(*it, "mGy.cm");
        if (name == "113733") a->kvp = numeric(*it, "kV");
        if (name == "113825") a->scan_length_mm = numeric(*it, "mm");
        if (name == "113824") a->exposure_time_s = numeric(*it, "s");
        if (name == "113734") a->tube_current_ma = numeric(*it, "mA");
        if (name == "113769") a->irradiation_event_uid = str(*it, DCM_UID);
        if (name == "113835") a->phantom_code = code_of(*it, DCM_ConceptCodeSequence, &a->phantom);
        if (name == "113820") code_of(*it, DCM_ConceptCodeSequence, &a->acquisition_type);
    }
}

bool is_dose_sr_class(const std::string& uid) {
    return uid == UID_XRayRadiationDoseSRStorage || uid == UID_EnhancedXRayRadiationDoseSRStorage;
}

std::string fmt(double v) {
    std::ostringstream o;
    o.precision(10);
    o << v;
    return o.str();
}

DoseValue from_header(std::optional<double> v, const char* unit, const char* tag) {
    DoseValue d;
    d.unit = unit;
    d.value = v;
    if (v)
        d.source = "header";
    else
        d.note = std::string("absent: no ") + tag + " in the header";
    return d;
}

// The SR value wins; a differing header value is noted
void prefer_sr(DoseValue& d, std::optional<double> sr, const char* what,
               std::vector<std::string>& notes) {
    if (!sr) return;
    if (d.value && std::abs(*d.value - *sr) > 1e-6 * std::max(1.0, std::abs(*sr)))
        notes.push_back(std::string(what) + ": header " + fmt(*d.value) + " " + d.unit + ", RDSR " +
                        fmt(*sr) + " " + d.unit + " (the RDSR value is reported)");
    d.value = sr;
    d.source = "RDSR";
    d.note.clear();
}

// The SR acquisition of this series: by Irradiation Event UID, else the one non-localizer
const SrAcquisition* match(const SeriesInfo& s, const std::vector<DoseSr>& srs,
                           std::vector<std::string>& notes) {
    const std::string& uid = s.meta.irradiation_event_uid;
    std::vector<const SrAcquisition*> candidates;
    for (const auto& sr : srs)
        for (const auto& a : sr.acquisitions) {
            if (!uid.empty() && a.irradiation_event_uid == uid) return &a;
            if (a.acquisition_type != "Constant Angle Acquisition") candidates.push_back(&a);
        }
    if (candidates.size() == 1) {
        notes.push_back("RDSR acquisition chosen as the only non-localizer irradiation event" +
                        std::string(uid.empty() ? " (the header names no IrradiationEventUID)"
                                                : " (no event matches the header's UID)"));
        return candidates.front();
    }
    if (!srs.empty())
        notes.push_back("RDSR: " + std::to_string(candidates.size()) +
                        " candidate acquisitions and none matches this series' "
                        "IrradiationEventUID: per-acquisition SR values not used");
    return nullptr;
}

// Per-slice values of the classic CT files (parsing stops before group 0020): a modulated
// series' Exposure (and CTDIvol) differ from file to file
struct PerSlice {
    std::vector<double> ctdivol, mas;
};
PerSlice per_slice(const SeriesInfo& s) {
    PerSlice p;
    std::vector<fs::path> files;
    for (const auto& sl : s.slices)
        if (files.empty() || files.back() != sl.file) files.push_back(sl.file);
    if (files.size() < 2) return p;
    for (const auto& f : files) {
        DcmFileFormat ff;
        if (ff.loadFileUntilTag(f.string().c_str(), EXS_Unknown, EGL_noChange, 4096, ERM_autoDetect,
                                DCM_SeriesInstanceUID)
                .bad())
            continue;
        DcmDataset& ds = *ff.getDataset();
        Float64 v = 0.0;
        if (ds.findAndGetFloat64(DCM_CTDIvol, v).good() && std::isfinite(v)) p.ctdivol.push_back(v);
        Sint32 n = 0;
        if (ds.findAndGetSint32(DCM_Exposure, n).good()) p.mas.push_back(n);
    }
    return p;
}

// A value that varies over the slices: the mean, with the range noted
void use_series_mean(DoseValue& d, const std::vector<double>& v, std::size_t slices,
                     const char* what, std::vector<std::string>& notes) {
    if (v.empty() || !d.value) return;
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    if (*lo == *hi) return;
    double sum = 0.0;
    for (double x : v) sum += x;
    d.value = sum / static_cast<double>(v.size());
    d.source = "header";
    notes.push_back(std::string(what) + " varies over the series' files (" + fmt(*lo) + " to " +
                    fmt(*hi) + " " + d.unit + ", " + std::to_string(v.size()) + " of " +
                    std::to_string(slices) + " files): the mean is reported");
}

}  // namespace

std::string phantom_label(const std::string& code, const std::string& meaning) {
    if (code == "113690") return "head 16 cm (" + meaning + ")";
    if (code == "113691") return "body 32 cm (" + meaning + ")";
    return meaning.empty() ? code : meaning;
}

std::vector<fs::path> find_dose_srs(const fs::path& folder, const std::string& study_uid) {
    std::vector<fs::path> out;
    std::error_code ec;
    if (!fs::is_directory(folder, ec)) return out;
    detail::quiet_dcmtk_log();
    for (fs::recursive_directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
        if (!it->is_regular_file(ec)) continue;
        DcmFileFormat ff;  // the header only: parsing stops before SeriesInstanceUID
        if (ff.loadFileUntilTag(it->path().string().c_str(), EXS_Unknown, EGL_noChange, 4096,
                                ERM_autoDetect, DCM_SeriesInstanceUID)
                .bad())
            continue;
        DcmDataset& ds = *ff.getDataset();
        if (!is_dose_sr_class(str(ds, DCM_SOPClassUID))) continue;
        if (!study_uid.empty() && str(ds, DCM_StudyInstanceUID) != study_uid) continue;
        out.push_back(it->path());
    }
    std::sort(out.begin(), out.end());
    return out;
}

DoseSr read_dose_sr(const fs::path& file) {
    detail::quiet_dcmtk_log();
    DcmFileFormat ff;
    if (ff.loadFile(file.string().c_str()).bad())
        throw Error(Errc::BadDicom, file.string() + ": not readable as DICOM");
    DcmDataset& ds = *ff.getDataset();
    if (!is_dose_sr_class(str(ds, DCM_SOPClassUID)))
        throw Error(Errc::BadDicom, file.string() + ": not a Radiation Dose SR");
    DoseSr sr;
    sr.file = file;
    sr.study_uid = str(ds, DCM_StudyInstanceUID);
    walk(ds, nullptr, sr);
    return sr;
}

DoseSummary summarize_dose(const SeriesInfo& s, const std::vector<DoseSr>& srs) {
    const SeriesMetadata& m = s.meta;
    DoseSummary d;
    d.dose_sr_files = static_cast<int>(srs.size());
    d.ctdivol = from_header(m.ctdivol_mgy, "mGy", "CTDIvol (0018,9345)");
    d.dlp = from_header(std::nullopt, "mGy·cm", "");
    d.dlp.note = "absent: DLP is not a CT image attribute; only a Radiation Dose SR carries it";
    d.dlp_total = d.dlp;
    d.kvp = from_header(m.kvp, "kV", "KVP (0018,0060)");
    d.mas = from_header(m.exposure_mas, "mAs", "Exposure (0018,1152)");
    d.scan_length = from_header(std::nullopt, "mm", "");
    d.scan_length.note =
        "absent: the irradiated scan length is carried only by a Radiation Dose SR";
    const PerSlice ps = per_slice(s);
    use_series_mean(d.ctdivol, ps.ctdivol, s.slices.size(), "CTDIvol", d.notes);
    use_series_mean(d.mas, ps.mas, s.slices.size(), "Exposure (mAs)", d.notes);
    if (!m.ctdi_phantom_code.empty() || !m.ctdi_phantom.empty())
        d.phantom = {phantom_label(m.ctdi_phantom_code, m.ctdi_phantom), "header", ""};
    else
        d.phantom.note = "absent: no CTDIPhantomTypeCodeSequence (0018,9346) in the header";
    if (!m.exposure_modulation.empty())
        d.modulation = {m.exposure_modulation, "header", ""};
    else
        d.modulation.note = "absent: no ExposureModulationType (0018,9323) in the header";
    // Derived, labelled so: the reconstructed range along the slice normal
    d.reconstructed_range.unit = "mm";
    if (s.slices.size() >= 2) {
        const core::Vec3 span = s.slices.back().position - s.slices.front().position;
        const core::Vec3 c =
            core::cross(s.geometry.direction.column(0), s.geometry.direction.column(1));
        const double len = core::norm(c);
        d.reconstructed_range.value = std::abs(core::dot(span, c)) / (len > 0.0 ? len : 1.0) +
                                      m.slice_thickness_mm.value_or(0.0);
        d.reconstructed_range.source = "derived";
        d.reconstructed_range.note =
            "span of the slice positions along the normal + SliceThickness (not the irradiated "
            "length)";
    } else {
        d.reconstructed_range.note = "absent: fewer than two slices";
    }
    for (const auto& sr : srs)
        if (sr.total_dlp_mgycm) {
            prefer_sr(d.dlp_total, sr.total_dlp_mgycm, "DLP total", d.notes);
            break;
        }
    if (const SrAcquisition* a = match(s, srs, d.notes)) {
        prefer_sr(d.ctdivol, a->ctdivol_mgy, "CTDIvol", d.notes);
        prefer_sr(d.dlp, a->dlp_mgycm, "DLP", d.notes);
        prefer_sr(d.kvp, a->kvp, "kVp", d.notes);
        prefer_sr(d.scan_length, a->scan_length_mm, "scan length", d.notes);
        if (!a->phantom_code.empty() || !a->phantom.empty())
            d.phantom = {phantom_label(a->phantom_code, a->phantom), "RDSR", ""};
    }
    return d;
}

}  // namespace planecast::dicom
