// SPDX-License-Identifier: Apache-2.0 — libs/dicom/src/read_keys.cpp: the tags that tell images
// at one position apart (time, cardiac phase, Enhanced dimension index, diffusion, echo,
// magnitude/phase, GE epi_pepolar polarity), per frame, for the scan's time points (issue 31).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "read_internal.hpp"
#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcfilefo.h>
#include <dcmtk/dcmdata/dcvrat.h>

namespace planecast::dicom::detail {
namespace {

std::optional<double> number(DcmItem& item, const DcmTagKey& tag, bool deep = false,
                             unsigned long pos = 0) {
    Float64 v = 0.0;
    if (item.findAndGetFloat64(tag, v, pos, deep).good() && std::isfinite(v)) return v;
    Float32 f = 0.0f;  // FL (NominalPercentageOfCardiacPhase, Philips private values)
    if (item.findAndGetFloat32(tag, f, pos, deep).good() && std::isfinite(f)) return f;
    Sint32 s = 0;
    if (item.findAndGetSint32(tag, s, pos, deep).good()) return s;
    Uint32 u = 0;
    if (item.findAndGetUint32(tag, u, pos, deep).good()) return u;
    Uint16 u16 = 0;
    if (item.findAndGetUint16(tag, u16, pos, deep).good()) return u16;
    return std::nullopt;
}

std::string text(DcmItem& item, const DcmTagKey& tag, bool deep = false) {
    OFString s;
    if (!item.findAndGetOFStringArray(tag, s, deep).good()) return {};
    std::string out(s.c_str());
    while (!out.empty() && (out.back() == ' ' || out.back() == '\0')) out.pop_back();
    return out;
}

// HHMMSS.frac (TM) or YYYYMMDDHHMMSS.frac (DT) → seconds of the day (the date is dropped: a
// series crossing midnight is not handled)
std::optional<double> seconds_of_day(std::string t) {
    if (t.size() >= 14 && t.find('.') != 8 && t.size() != 6) t = t.substr(8);  // DT
    const auto plus = t.find_first_of("+-");
    if (plus != std::string::npos) t = t.substr(0, plus);
    if (t.size() < 2 || t.find_first_not_of("0123456789.:") != std::string::npos) return {};
    std::string digits;
    for (char c : t)
        if (c != ':') digits += c;
    const auto dot = digits.find('.');
    const std::string whole = digits.substr(0, dot);
    const double hh = std::atof(whole.substr(0, 2).c_str());
    const double mm = whole.size() >= 4 ? std::atof(whole.substr(2, 2).c_str()) : 0.0;
    double ss = whole.size() >= 6 ? std::atof(whole.substr(4, 2).c_str()) : 0.0;
    if (dot != std::string::npos) ss += std::atof(digits.c_str() + dot);  // ".25" is 0.25
    return hh * 3600.0 + mm * 60.0 + ss;
}

// "MAGNITUDE"/"PHASE"/... from a classic ImageType (value 3 or any "P"/"M" value, as Philips
// and Siemens write it) — "" when it names none
std::string complex_of_image_type(const std::string& image_type) {
    std::size_t start = 0;
    int index = 0;
    std::string found;
    while (start <= image_type.size()) {
        const auto end = image_type.find('\\', start);
        const std::string v = image_type.substr(start, end - start);
        if (index >= 2) {
            if (v == "P" || v == "PHASE" || v == "PHASE MAP") return "PHASE";
            if (v == "R" || v == "REAL") return "REAL";
            if (v == "I" || v == "IMAGINARY") return "IMAGINARY";
            if (v == "M" || v == "MAGNITUDE") found = "MAGNITUDE";
        }
        if (end == std::string::npos) break;
        start = end + 1;
        ++index;
    }
    return found;
}

// Tags shared by a classic file and an Enhanced per-frame item (searched into `item`'s own
// sequences when `deep`)
void read_common(DcmItem& item, bool deep, ImageKeys& k) {
    if (auto v = number(item, DCM_TemporalPositionIndex, deep)) k.temporal_position_index = v;
    if (auto v = number(item, DCM_TemporalPositionIdentifier, deep))
        k.temporal_position_identifier = v;
    if (auto v = number(item, DCM_TriggerTime, deep)) k.trigger_time_ms = v;
    if (auto v = number(item, DCM_NominalCardiacTriggerDelayTime, deep)) k.trigger_time_ms = v;
    if (auto v = number(item, DCM_NominalPercentageOfCardiacPhase, deep))
        k.cardiac_phase_percent = v;
    if (auto v = number(item, DcmTagKey(0x2001, 0x1008), deep)) k.cardiac_phase_number = v;
    if (auto v = number(item, DCM_DiffusionBValue, deep)) k.b_value = v;
    if (auto g0 = number(item, DCM_DiffusionGradientOrientation, deep, 0))
        if (auto g1 = number(item, DCM_DiffusionGradientOrientation, deep, 1))
            if (auto g2 = number(item, DCM_DiffusionGradientOrientation, deep, 2))
                k.gradient = core::Vec3{*g0, *g1, *g2};
    if (auto v = number(item, DCM_EchoNumbers, deep)) k.echo = v;
    const std::string acq = text(item, DCM_AcquisitionTime, deep);
    if (!acq.empty()) k.acquisition_time_s = seconds_of_day(acq);
    const std::string frame_acq = text(item, DCM_FrameAcquisitionDateTime, deep);
    if (!frame_acq.empty()) k.acquisition_time_s = seconds_of_day(frame_acq);
    const std::string content = text(item, DCM_ContentTime, deep);
    if (!content.empty()) k.content_time_s = seconds_of_day(content);
}

// Enhanced: which DimensionIndexValues entries are spatial (stack, in-stack position, IPP)
std::vector<bool> spatial_dimensions(DcmDataset& ds) {
    std::vector<bool> spatial;
    DcmSequenceOfItems* seq = nullptr;
    if (!ds.findAndGetSequence(DCM_DimensionIndexSequence, seq).good() || !seq) return spatial;
    for (unsigned long i = 0; i < seq->card(); ++i) {
        DcmItem* it = seq->getItem(i);
        DcmElement* e = nullptr;
        DcmTagKey p;
        bool s = false;
        if (it && it->findAndGetElement(DCM_DimensionIndexPointer, e).good() && e &&
            e->ident() == EVR_AT && static_cast<DcmAttributeTag*>(e)->getTagVal(p, 0).good())
            s = p == DCM_StackID || p == DCM_InStackPositionNumber || p == DCM_ImagePositionPatient;
        spatial.push_back(s);
    }
    return spatial;
}

// Canon/Toshiba classic DWI: ImageComments "b=1500(0.000,-0.445,0.895)" (as dcm2niix reads it)
void canon_diffusion(DcmDataset& ds, ImageKeys& k) {
    const std::string c = text(ds, DCM_ImageComments);
    if (c.rfind("b=", 0) != 0) return;
    double b = 0, x = 0, y = 0, z = 0;
    if (std::sscanf(c.c_str(), "b=%lf(%lf,%lf,%lf)", &b, &x, &y, &z) == 4) {
        k.b_value = b;
        k.gradient = core::Vec3{x, y, z};
    } else if (std::sscanf(c.c_str(), "b=%lf", &b) == 1) {
        k.b_value = b;
    }
}

}  // namespace

void read_image_keys(DcmDataset& ds, FileHeader& h) {
    ImageKeys base;
    read_common(ds, false, base);
    if (!base.gradient) canon_diffusion(ds, base);
    if (auto v = number(ds, DCM_InstanceNumber)) base.instance_number = std::llround(*v);
    base.complex = complex_of_image_type(h.meta.image_type);
    // GE ABCD epi_pepolar (PulseSequenceName 0019,109C): UserData12 (0019,10B3) says which
    // volumes were acquired with reversed polarity: 1 all, 2 the odd ones (1, 3, ...; reversed
    // first), 3 the even ones; checked against dcm2niix's series 1000 + n on
    // mr_ge_epi_pepolar_reversed (the TemporalPositionIdentifier is the volume number)
    const std::string sequence = text(ds, DcmTagKey(0x0019, 0x109C));
    const bool pepolar = sequence.find("epi_pepolar") != std::string::npos;
    const auto user12 = number(ds, DcmTagKey(0x0019, 0x10B3));
    for (auto& f : h.frame_headers) f.keys = base;
    DcmSequenceOfItems* per_frame = nullptr;
    if (ds.findAndGetSequence(DCM_PerFrameFunctionalGroupsSequence, per_frame).good() &&
        per_frame) {
        const std::vector<bool> spatial = spatial_dimensions(ds);
        const auto n = std::min<unsigned long>(per_frame->card(), h.frame_headers.size());
        for (unsigned long i = 0; i < n; ++i) {
            DcmItem* item = per_frame->getItem(i);
            if (!item) continue;
            ImageKeys& k = h.frame_headers[i].keys;
            read_common(*item, true, k);
            if (auto e = number(*item, DCM_EffectiveEchoTime, true)) k.echo = e;
            const std::string c = text(*item, DCM_ComplexImageComponent, true);
            if (!c.empty()) k.complex = c == "MIXED" ? std::string() : c;
            for (unsigned long d = 0; d < spatial.size(); ++d)
                if (auto v = number(*item, DCM_DimensionIndexValues, true, d); v && !spatial[d])
                    k.dimension_index.push_back(std::llround(*v));
        }
    }
    if (pepolar && user12)
        for (auto& f : h.frame_headers) {
            const auto t = f.keys.temporal_position_identifier;
            const bool odd = t && std::llround(*t) % 2 == 1;
            const auto mode = std::llround(*user12);
            f.keys.ge_pepolar_reversed =
                mode == 1 || (t && mode == 2 && odd) || (t && mode == 3 && !odd);
        }
}

}  // namespace planecast::dicom::detail
