// SPDX-License-Identifier: Apache-2.0 — libs/dicom/test/dose_test.cpp: the dose summary of every
// CT series in ../shared/dicom equals its header, read here by DCMTK directly (issue 30); a
// Radiation Dose SR written by the test wins over the header and says so.
#include <cmath>
#include <set>
#include <string>

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcfilefo.h>
#include <dcmtk/dcmdata/dcitem.h>
#include <dcmtk/dcmdata/dcuid.h>
#include <gtest/gtest.h>

#include <planecast/dicom/dose.hpp>
#include <planecast/dicom/series.hpp>

namespace {

namespace fs = std::filesystem;
using namespace planecast::dicom;

fs::path shared(const std::string& name) { return fs::path(PLANECAST_SHARED_DIR) / "dicom" / name; }

// The header value as DCMTK reads it from the file itself (searched into sequences)
std::optional<double> tag_value(const fs::path& file, const DcmTagKey& tag) {
    DcmFileFormat ff;
    EXPECT_TRUE(ff.loadFile(file.string().c_str()).good()) << file;
    Float64 v = 0.0;
    if (ff.getDataset()->findAndGetFloat64(tag, v, 0, true).good()) return v;
    Sint32 n = 0;  // IS values
    if (ff.getDataset()->findAndGetSint32(tag, n, 0, true).good()) return n;
    return std::nullopt;
}
std::string tag_text(const fs::path& file, const DcmTagKey& tag) {
    DcmFileFormat ff;
    EXPECT_TRUE(ff.loadFile(file.string().c_str()).good()) << file;
    OFString s;
    if (ff.getDataset()->findAndGetOFStringArray(tag, s, true).good()) {
        std::string out = s.c_str();
        while (!out.empty() && out.back() == ' ') out.pop_back();
        return out;
    }
    return {};
}

void expect_value(const DoseValue& d, std::optional<double> truth, const std::string& what) {
    ASSERT_EQ(d.value.has_value(), truth.has_value()) << what << ": " << d.note;
    if (!truth) {
        EXPECT_TRUE(d.source.empty()) << what;
        EXPECT_NE(d.note.find("absent"), std::string::npos) << what;
        return;
    }
    EXPECT_EQ(*d.value, *truth) << what;
    EXPECT_EQ(d.source, "header") << what;
}

TEST(Dose, EveryCtSeriesOfSharedDicomEqualsItsHeader) {
    int checked = 0;
    for (const char* folder :
         {"ct_philips_head_tilt_minus18p5", "ct_philips_head_study_mixed_localizer",
          "ct_tcia_pancreas_reversed_missing_slice", "ct_enhanced_multiframe_nema_ct0012"}) {
        ScanReport report;
        for (const SeriesInfo& s : scan(shared(folder), report)) {
            if (!s.importable() || s.meta.modality != "CT") continue;
            const fs::path f = s.slices.front().file;
            const DoseSummary d = summarize_dose(s, {});
            // A value that differs between the files is their mean (the range is noted)
            const auto series_value = [&](const DcmTagKey& tag) -> std::optional<double> {
                std::set<fs::path> files;
                for (const auto& sl : s.slices) files.insert(sl.file);
                double sum = 0.0;
                int n = 0;
                for (const auto& file : files)
                    if (auto v = tag_value(file, tag)) sum += *v, ++n;
                if (n == 0) return std::nullopt;
                return sum / n;
            };
            const auto near = [](const DoseValue& dv, std::optional<double> truth,
                                 const std::string& what) {
                ASSERT_EQ(dv.value.has_value(), truth.has_value()) << what;
                if (truth) {
                    EXPECT_NEAR(*dv.value, *truth, 1e-9 * std::abs(*truth)) << what;
                }
            };
            near(d.ctdivol, series_value(DCM_CTDIvol), f.string() + " CTDIvol");
            expect_value(d.kvp, tag_value(f, DCM_KVP), f.string() + " KVP");
            auto mas = series_value(DCM_Exposure);
            if (!mas) mas = tag_value(f, DCM_ExposureInmAs);
            near(d.mas, mas, f.string() + " Exposure");
            EXPECT_EQ(d.modulation.value, tag_text(f, DCM_ExposureModulationType)) << f;
            EXPECT_EQ(d.ctdivol.unit, "mGy");
            EXPECT_FALSE(d.dlp.value) << "DLP is never taken from an image header";
            EXPECT_FALSE(d.scan_length.value);
            ASSERT_EQ(d.reconstructed_range.value.has_value(), s.slices.size() >= 2) << f;
            if (s.slices.size() >= 2) {
                EXPECT_EQ(d.reconstructed_range.source, "derived");
            }
            ++checked;
        }
    }
    EXPECT_GE(checked, 4);
}

TEST(Dose, PhilipsHeadHeaderValues) {
    ScanReport report;
    const auto all = scan(shared("ct_philips_head_tilt_minus18p5"), report);
    ASSERT_EQ(all.size(), 1u);
    const DoseSummary d = summarize_dose(all[0], {});
    // dcmdump I10: (0018,9345) FD 45.200000000000003, (0018,1152) IS [300], (0018,9323) NONE
    EXPECT_EQ(d.ctdivol.value,
              tag_value(shared("ct_philips_head_tilt_minus18p5/I10"), DCM_CTDIvol));
    EXPECT_EQ(d.mas.value, 300.0);
    EXPECT_EQ(d.modulation.value, "NONE");
    EXPECT_TRUE(d.phantom.value.empty());
    EXPECT_NE(d.phantom.note.find("absent"), std::string::npos);
}

// --- A CT Radiation Dose SR built here (TID 10011): one scout and one spiral acquisition ---

DcmItem* add(DcmItem& parent, const char* type, const char* code, const char* meaning) {
    DcmItem* it = nullptr;
    parent.findOrCreateSequenceItem(DCM_ContentSequence, it, -2);
    it->putAndInsertString(DCM_RelationshipType, "CONTAINS");
    it->putAndInsertString(DCM_ValueType, type);
    DcmItem* c = nullptr;
    it->findOrCreateSequenceItem(DCM_ConceptNameCodeSequence, c, 0);
    c->putAndInsertString(DCM_CodeValue, code);
    c->putAndInsertString(DCM_CodingSchemeDesignator, "DCM");
    c->putAndInsertString(DCM_CodeMeaning, meaning);
    if (std::string(type) == "CONTAINER")
        it->putAndInsertString(DCM_ContinuityOfContent, "SEPARATE");
    return it;
}
void num(DcmItem& parent, const char* code, const char* value, const char* unit) {
    DcmItem* it = add(parent, "NUM", code, code);
    DcmItem* mv = nullptr;
    it->findOrCreateSequenceItem(DCM_MeasuredValueSequence, mv, 0);
    mv->putAndInsertString(DCM_NumericValue, value);
    DcmItem* u = nullptr;
    mv->findOrCreateSequenceItem(DCM_MeasurementUnitsCodeSequence, u, 0);
    u->putAndInsertString(DCM_CodeValue, unit);
    u->putAndInsertString(DCM_CodingSchemeDesignator, "UCUM");
    u->putAndInsertString(DCM_CodeMeaning, unit);
}
void code(DcmItem& parent, const char* name, const char* value, const char* meaning) {
    DcmItem* it = add(parent, "CODE", name, name);
    DcmItem* c = nullptr;
    it->findOrCreateSequenceItem(DCM_ConceptCodeSequence, c, 0);
    c->putAndInsertString(DCM_CodeValue, value);
    c->putAndInsertString(DCM_CodingSchemeDesignator, "DCM");
    c->putAndInsertString(DCM_CodeMeaning, meaning);
}
void acquisition(DcmItem& root, const char* type, const char* ctdi, const char* dlp,
                 const char* length_cm) {
    DcmItem* a = add(root, "CONTAINER", "113819", "CT Acquisition");
    code(*a, "113820", "0", type);
    DcmItem* p = add(*a, "CONTAINER", "113822", "CT Acquisition Parameters");
    num(*p, "113825", length_cm, "cm");
    DcmItem* x = add(*p, "CONTAINER", "113831", "CT X-Ray Source Parameters");
    num(*x, "113733", "120", "kV");
    DcmItem* d = add(*a, "CONTAINER", "113829", "CT Dose");
    num(*d, "113830", ctdi, "mGy");
    code(*d, "113835", "113690", "IEC Head Dosimetry Phantom");
    num(*d, "113838", dlp, "mGy.cm");
}
void write_sr(const fs::path& file, const std::string& study_uid) {
    DcmFileFormat ff;
    DcmDataset& ds = *ff.getDataset();
    ds.putAndInsertString(DCM_SOPClassUID, UID_XRayRadiationDoseSRStorage);
    char uid[100];
    ds.putAndInsertString(DCM_SOPInstanceUID, dcmGenerateUniqueIdentifier(uid));
    ds.putAndInsertString(DCM_StudyInstanceUID, study_uid.c_str());
    ds.putAndInsertString(DCM_SeriesInstanceUID, dcmGenerateUniqueIdentifier(uid));
    ds.putAndInsertString(DCM_Modality, "SR");
    ds.putAndInsertString(DCM_ValueType, "CONTAINER");
    DcmItem* acc = add(ds, "CONTAINER", "113811", "CT Accumulated Dose Data");
    num(*acc, "113813", "812.5", "mGy.cm");
    acquisition(ds, "Constant Angle Acquisition", "0.12", "1.3", "25");
    acquisition(ds, "Spiral Acquisition", "45.7", "640.25", "14.0");
    ASSERT_TRUE(ff.saveFile(file.string().c_str(), EXS_LittleEndianExplicit).good());
}

TEST(Dose, RadiationDoseSrWinsAndSaysSo) {
    ScanReport report;
    const auto all = scan(shared("ct_philips_head_tilt_minus18p5"), report);
    ASSERT_EQ(all.size(), 1u);
    const fs::path dir = fs::path(PLANECAST_BINARY_DIR) / "test-output" / "dose_sr";
    fs::remove_all(dir);
    fs::create_directories(dir / "other");
    write_sr(dir / "rdsr.dcm", all[0].study_uid);
    write_sr(dir / "other" / "rdsr-other-study.dcm", "1.2.3.4.5");
    const auto files = find_dose_srs(dir, all[0].study_uid);
    ASSERT_EQ(files.size(), 1u);
    EXPECT_EQ(files[0].filename(), "rdsr.dcm");
    const DoseSr sr = read_dose_sr(files[0]);
    ASSERT_EQ(sr.acquisitions.size(), 2u);
    const DoseSummary d = summarize_dose(all[0], {sr});
    EXPECT_EQ(d.ctdivol.value, 45.7);
    EXPECT_EQ(d.ctdivol.source, "RDSR");
    EXPECT_EQ(d.dlp.value, 640.25);
    EXPECT_EQ(d.dlp.source, "RDSR");
    EXPECT_EQ(d.dlp_total.value, 812.5);
    EXPECT_EQ(d.scan_length.value, 140.0);  // 14.0 cm
    EXPECT_EQ(d.phantom.value, "head 16 cm (IEC Head Dosimetry Phantom)");
    EXPECT_EQ(d.phantom.source, "RDSR");
    EXPECT_EQ(d.mas.source, "header");  // the SR has no mAs: the header's stays
    bool noted = false;
    for (const auto& n : d.notes) noted = noted || n.find("CTDIvol: header 45.2") == 0;
    EXPECT_TRUE(noted) << "the header/RDSR disagreement is noted";
    EXPECT_THROW(read_dose_sr(shared("ct_philips_head_tilt_minus18p5/I10")), planecast::Error);
}

}  // namespace
