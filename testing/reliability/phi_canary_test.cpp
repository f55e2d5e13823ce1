// SPDX-License-Identifier: Apache-2.0 — testing/reliability/phi_canary_test.cpp: issue 14
// point 5. A canary study (patient name, ID, birth date, accession, institution, physicians,
// operator, station, free-text comments, study date) through every app and output format:
// volume files and sidecars, scan tables and JSON, PNG/TIFF/EXR metadata, bench caches, report
// HTML/PDF, cohort summaries, the Python module, stdout and stderr: zero canary hits in the raw
// bytes and in their decoded text (gunzip, pdftotext, dcmdump, dcm2pdf, OIIO metadata).
// Derived DICOM: without --deidentify only the documented filing attributes (docs/dicom.md);
// with it the PS3.15 Basic Profile attributes, a new study UID and no canary.
#include <cctype>
#include <cstdio>
#include <map>
#include <set>

#include "crash_safety_fixture.hpp"
#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcfilefo.h>
#include <dcmtk/dcmdata/dcitem.h>

#include <planecast/imageio/image.hpp>

namespace {

using namespace reliability_test;

// testing-reliability/phi/TEST: one folder per test, as ctest runs them in parallel
fs::path kRoot;

// Every canary value (searched case-insensitively): whole words, so that base64 or compressed
// bytes cannot match by chance (three letters do, about once per 30 kB), plus the birth and
// study dates (the study time is left out: six digits can occur in a printed timing)
const std::vector<std::string> kCanaries{
    "zqxcanaryname",   "zqxid4711",         "zqxacc0815",   "zqxinstitut",       "zqxreferring",
    "zqxperforming",   "zqxreading",        "zqxoperator",  "zqxrequesting",     "zqxaddress",
    "zqxtown",         "zqxpatientaddress", "zqxothername", "zqxpatientcomment", "zqxhistory",
    "zqximagecomment", "zqxstation",        "19230817",     "20190923"};

bool have(const char* tool) {
    return std::system((std::string("command -v ") + tool + " > /dev/null 2>&1").c_str()) == 0;
}

// The free-text and physician attributes the phantom writer does not set, added to every file
void add_free_text_canaries(const fs::path& dir) {
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
        if (!e.is_regular_file()) continue;
        DcmFileFormat ff;
        ASSERT_TRUE(ff.loadFile(e.path().c_str()).good()) << e.path();
        DcmDataset& ds = *ff.getDataset();
        const std::pair<DcmTagKey, const char*> tags[] = {
            {DCM_ReferringPhysicianName, "ZQXREFERRING^DOC"},
            {DCM_PerformingPhysicianName, "ZQXPERFORMING^DOC"},
            {DCM_NameOfPhysiciansReadingStudy, "ZQXREADING^DOC"},
            {DCM_OperatorsName, "ZQXOPERATOR^OP"},
            {DCM_RequestingPhysician, "ZQXREQUESTING^DOC"},
            {DCM_InstitutionAddress, "ZQXADDRESS 1, ZQXTOWN"},
            {DCM_PatientAddress, "ZQXPATIENTADDRESS"},
            {DCM_OtherPatientNames, "ZQXOTHERNAME^ZQX"},
            {DCM_PatientComments, "ZQXPATIENTCOMMENT free text"},
            {DCM_AdditionalPatientHistory, "ZQXHISTORY free text"},
            {DCM_ImageComments, "ZQXIMAGECOMMENT free text"},
            {DCM_StationName, "ZQXSTATION"},
        };
        for (const auto& [tag, value] : tags) ds.putAndInsertString(tag, value);
        const OFCondition c = ff.saveFile(e.path().c_str(), ff.getDataset()->getOriginalXfer());
        ASSERT_TRUE(c.good()) << e.path() << ": " << c.text();
    }
}

std::string lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

std::string tool_text(const std::string& cmd) {
    const fs::path txt = kRoot / "decoded.txt";
    fs::remove(txt);
    if (std::system((cmd + " > '" + txt.string() + "' 2>/dev/null").c_str()) != 0) return {};
    return slurp(txt);
}

// Text of a file as a reader would see it beyond its raw bytes: decompressed, extracted
// (PDF text, DICOM elements, the PDF inside an Encapsulated PDF) and image metadata
std::string decoded_text(const fs::path& p, std::vector<std::string>* how) {
    const std::string ext = p.extension().string(), q = "'" + p.string() + "'";
    std::string out;
    if (ext == ".gz") {
        out += tool_text("gzip -dc " + q);
        how->push_back("gunzip");
    }
    if (ext == ".pdf") {
        out += tool_text("pdftotext " + q + " -");
        how->push_back("pdftotext");
    }
    if (ext == ".dcm") {
        out += tool_text("dcmdump +U8 " + q);
        how->push_back("dcmdump");
        const fs::path pdf = kRoot / "extracted.pdf";
        fs::remove(pdf);
        if (std::system(("dcm2pdf " + q + " '" + pdf.string() + "' > /dev/null 2>&1").c_str()) ==
            0) {
            out += tool_text("pdftotext '" + pdf.string() + "' -");
            how->push_back("dcm2pdf+pdftotext");
        }
    }
    if (ext == ".png" || ext == ".tif" || ext == ".tiff" || ext == ".exr") {
        // Every text attribute OpenImageIO reads back (PNG tEXt/zTXt/iTXt, TIFF tags, EXR)
        for (const auto& [key, value] : planecast::imageio::read_image(p).metadata)
            out += key + "=" + value + "\n";
        how->push_back("image metadata (OIIO)");
    }
    return out;
}

struct Search {
    int files = 0, hits = 0;
    std::size_t bytes = 0;
    std::set<std::string> decoders;
    void text(const std::string& where, const std::string& t) {
        const std::string l = lower(t);
        bytes += t.size();
        for (const auto& c : kCanaries)
            if (l.find(c) != std::string::npos) {
                ++hits;
                ADD_FAILURE() << "canary \"" << c << "\" in " << where;
            }
    }
    void tree(const fs::path& dir) {
        for (const auto& e : fs::recursive_directory_iterator(dir)) {
            text("the name " + e.path().string(), e.path().filename().string());
            if (!e.is_regular_file()) continue;
            ++files;
            text(e.path().string(), slurp(e.path()));
            std::vector<std::string> how;
            text(e.path().string() + " (decoded)", decoded_text(e.path(), &how));
            decoders.insert(how.begin(), how.end());
        }
    }
};

std::string get(DcmItem& ds, const DcmTagKey& tag) {
    OFString s;
    ds.findAndGetOFStringArray(tag, s);
    return s.c_str();
}

class PhiCanary : public ::testing::Test {
protected:
    void SetUp() override {
        kRoot = fs::path(PLANECAST_BINARY_DIR) / "testing-reliability" / "phi" /
                ::testing::UnitTest::GetInstance()->current_test_info()->name();
        fresh_dir(kRoot);
        fs::create_directories(kRoot / "out");
        write_small_study(kRoot / "cohort" / "study", kCanaryIdentity);
        add_free_text_canaries(kRoot / "cohort" / "study");
        DcmFileFormat ff;
        const fs::path first = *fs::directory_iterator(kRoot / "cohort" / "study");
        ASSERT_TRUE(ff.loadFile(first.c_str()).good());
        s_study_uid = get(*ff.getDataset(), DCM_StudyInstanceUID);
        // The canaries really are in the input (else the test could not fail)
        const std::string dump = lower(tool_text("dcmdump '" + first.string() + "'"));
        for (const char* c : {"zqxcanaryname", "zqxid4711", "19230817", "zqxacc0815", "zqxinstitut",
                              "zqxreferring", "zqxpatientcomment", "20190923"})
            ASSERT_NE(dump.find(c), std::string::npos) << c;
    }
    // Runs one app; its stdout and stderr join the searched text
    Outcome run(const std::string& what, const std::vector<std::string>& argv, int expect = 0) {
        const Outcome r = run_app(argv, kRoot / "logs" / what, tmp(), -1, 240);
        EXPECT_EQ(r.status, expect) << what << ": " << r.err;
        logs.text(what + " stdout", r.out);
        logs.text(what + " stderr", r.err);
        ++runs;
        return r;
    }
    // TMPDIR of the apps, searched too: short (Chromium's socket path must fit in 108 bytes)
    static fs::path tmp() {
        return fs::temp_directory_path() / ("pc14-" + std::to_string(::getpid()));
    }
    void TearDown() override { fs::remove_all(tmp()); }
    static std::string study() { return (kRoot / "cohort" / "study").string(); }
    static std::string out(const std::string& rel) { return (kRoot / "out" / rel).string(); }

    static std::string s_study_uid;
    Search logs;
    int runs = 0;
};
std::string PhiCanary::s_study_uid;

// The attributes a derived object may hold (docs/dicom.md, "Derived objects: what is copied")
const std::set<std::string> kDerivedAttributes{
    "SpecificCharacterSet", "SOPClassUID", "SOPInstanceUID", "PatientName", "PatientID",
    "PatientBirthDate", "PatientSex", "StudyInstanceUID", "StudyDate", "StudyTime",
    "ReferringPhysicianName", "StudyID", "AccessionNumber", "Manufacturer", "SoftwareVersions",
    "ConversionType", "Modality", "SeriesInstanceUID", "SeriesNumber", "SeriesDescription",
    "Laterality", "BodyPartExamined", "InstanceNumber", "PatientOrientation", "ImageType",
    "BurnedInAnnotation", "ImageComments", "SamplesPerPixel", "PhotometricInterpretation",
    "PlanarConfiguration", "Rows", "Columns", "BitsAllocated", "BitsStored", "HighBit",
    "PixelRepresentation", "PixelData", "ContentDate", "ContentTime", "AcquisitionDateTime",
    "DocumentTitle", "ConceptNameCodeSequence", "MIMETypeOfEncapsulatedDocument",
    "EncapsulatedDocumentLength", "EncapsulatedDocument",
    // --deidentify only
    "PatientIdentityRemoved", "DeidentificationMethod", "DeidentificationMethodCodeSequence"};

std::map<std::string, std::string> top_level(const fs::path& file) {
    DcmFileFormat ff;
    EXPECT_TRUE(ff.loadFile(file.c_str()).good()) << file;
    std::map<std::string, std::string> m;
    DcmDataset& ds = *ff.getDataset();
    for (unsigned long i = 0; i < ds.card(); ++i) {
        DcmElement* e = ds.getElement(i);
        OFString v;
        if (e->getVR() != EVR_OB && e->getVR() != EVR_OW && e->getVR() != EVR_SQ)
            e->getOFStringArray(v);
        m[DcmTag(e->getTag()).getTagName()] = v.c_str();
    }
    if (m.count("DeidentificationMethodCodeSequence")) {
        DcmItem* item = nullptr;
        if (ds.findAndGetSequenceItem(DCM_DeidentificationMethodCodeSequence, item, 0).good())
            m["DeidentificationMethodCodeSequence"] =
                get(*item, DCM_CodeValue) + "^" + get(*item, DCM_CodingSchemeDesignator);
    }
    return m;
}

TEST_F(PhiCanary, NoCanaryInAnyOutputOfAnyApp) {
    const std::string vol = out("import/vol.nrrd");
    fs::create_directories(kRoot / "out" / "import");
    fs::create_directories(kRoot / "out" / "resample");
    fs::create_directories(kRoot / "out" / "window");
    fs::create_directories(kRoot / "out" / "render");
    run("scan", {exe("scan"), study()});
    run("scan-json", {exe("scan"), study(), "--json"});
    for (const char* ext : {".nrrd", ".nii", ".nii.gz", ".mha"})
        run(std::string("import") + ext,
            {exe("import"), study(), "--out", out(std::string("import/vol") + ext)});
    for (const char* ext : {".nrrd", ".nii.gz", ".mha"})
        run(std::string("resample") + ext,
            {exe("resample"), vol, "--out", out(std::string("resample/iso") + ext), "--spacing",
             "iso", "--orient", "lps", "--sidecar",
             out(std::string("resample/iso") + ext + ".json"), "--json"});
    run("window-dicom",
        {exe("window"), study(), "--file-window", "0", "--out", out("window/dicom.png")});
    run("window-tiff16", {exe("window"), study(), "--preset", "brain", "--bits", "16", "--out",
                          out("window/brain16.tif")});
    run("window-montage", {exe("window"), vol, "--preset", "bone", "--montage", "4", "--view",
                           "coronal", "--out", out("window/montage.png")});
    std::ofstream(kRoot / "out" / "render" / "scene.json") << planecast::testing::scene_json(
        "../resample/iso.nrrd", 48, 48, {}, planecast::testing::kAnteriorCamera);
    const std::string scene = out("render/scene.json");
    run("render-png", {exe("render"), "--scene", scene, "--out", out("render/r.png"), "--json"});
    run("render-exr", {exe("render"), "--scene", scene, "--out", out("render/r.exr")});
    // The body-masked render (issue 30): the scene key "mask": "body"
    std::string masked_scene = planecast::testing::scene_json("../resample/iso.nrrd", 48, 48, {},
                                                              planecast::testing::kAnteriorCamera);
    masked_scene.insert(masked_scene.find('{') + 1, "\"mask\": \"body\", ");
    std::ofstream(kRoot / "out" / "render" / "masked.json") << masked_scene;
    run("render-masked", {exe("render"), "--scene", out("render/masked.json"), "--out",
                          out("render/masked.png"), "--json"});
    run("bench",
        {exe("bench"), "--scene", scene, "--out", out("bench"), "--steps", "4,2", "--threads", "1",
         "--repeat", "1", "--reference-divisor", "4", "--truth", "head"});
    const bool pdf = have("chromium") && have("pdftotext");
    std::vector<std::string> report{exe("report"),    study(), "--out",         out("report"),
                                    "--size",         "32",    "--planes",      "3",
                                    "--bench-size",   "32",    "--bench-steps", "4,2",
                                    "--bench-repeat", "1"};
    if (pdf) report.insert(report.end(), {"--dicom-out", out("report-dicom")});
    run("report", report);
    run("cohort-plan", {exe("cohort"), "plan", (kRoot / "cohort").string(), "--out", out("cohort"),
                        "--report-args", "--size 32 --planes 3 --no-bench"});
    run("cohort-run", {exe("cohort"), "run", out("cohort"), "--jobs", "1"});
    run("cohort-summary", {exe("cohort"), "summary", out("cohort")});
    // The Python module: the same steps, their printed values and written files
    const fs::path py = fs::path(PLANECAST_BINARY_DIR) / "python";
    bool python = fs::exists(py / "planecast");
    if (python) {
        fs::create_directories(kRoot / "out" / "python");
        std::ofstream(kRoot / "script.py")
            << "import planecast, sys\nd = sys.argv[1]; o = sys.argv[2]\n"
               "for s in planecast.scan(d): print(s.to_dict())\n"
               "print(planecast.scan.last_report)\n"
               "v = planecast.import_series(d)\nprint(v, v.metadata, v.warnings)\n"
               "v.write(o + '/vol.nii.gz'); v.write(o + '/vol.nrrd')\n"
               "r = planecast.resample(v, spacing='iso', orient='lps')\nprint(r.metadata)\n"
               "planecast.window(d, preset='brain', out=o + '/w.png')\n"
               "print(planecast.render(r, {'transfer_function': 'CT-Bone', 'image': "
               "{'width': 32, 'height': 32}}, out=o + '/r.png')[1])\n";
        run("python", {"/usr/bin/env", "PYTHONPATH=" + py.string(), "/usr/bin/python3",
                       (kRoot / "script.py").string(), study(), out("python")});
    }
    Search files;
    files.tree(kRoot / "out");
    files.tree(tmp());
    std::string decoders;
    for (const auto& d : files.decoders) decoders += (decoders.empty() ? "" : ", ") + d;
    std::printf(
        "phi canary: %d app runs (python %s, report PDF+DICOM %s), %d files searched "
        "(%zu bytes raw+decoded: %s), %zu bytes of stdout/stderr; canary hits %d\n",
        runs, python ? "yes" : "skipped: module not built", pdf ? "yes" : "no chromium",
        files.files, files.bytes, decoders.c_str(), logs.bytes, files.hits + logs.hits);
    EXPECT_EQ(files.hits + logs.hits, 0);
    EXPECT_GT(files.files, 40);
    // The quality-control outputs (issue 30) were among the files searched: the regions'
    // thumbnail, the masked render and report.json's "qc" object (dose, quality, calcium)
    EXPECT_TRUE(fs::exists(kRoot / "out" / "report" / "images" / "qc-regions.png"));
    EXPECT_TRUE(fs::exists(kRoot / "out" / "render" / "masked.png"));
    const std::string sidecar = slurp(kRoot / "out" / "report" / "report.json");
    EXPECT_NE(sidecar.find("\"ctdivol\""), std::string::npos);
    EXPECT_NE(sidecar.find("\"calcium\""), std::string::npos);
    if (pdf) {
        EXPECT_TRUE(files.decoders.count("pdftotext"));
        EXPECT_TRUE(files.decoders.count("dcm2pdf+pdftotext"));
        // Without --deidentify: only the documented attributes; from the source only the study
        // UID (filing) and BodyPartExamined
        int checked = 0;
        for (const auto& e : fs::directory_iterator(kRoot / "out" / "report-dicom")) {
            const auto attrs = top_level(e.path());
            for (const auto& [name, value] : attrs)
                EXPECT_TRUE(kDerivedAttributes.count(name)) << e.path() << ": " << name;
            EXPECT_EQ(attrs.at("StudyInstanceUID"), s_study_uid);
            EXPECT_EQ(attrs.at("PatientName").rfind("PSEUDONYM^PC-", 0), 0u);
            EXPECT_EQ(attrs.count("PatientIdentityRemoved"), 0u);
            EXPECT_EQ(attrs.at("AccessionNumber"), "");
            EXPECT_EQ(attrs.at("PatientBirthDate"), "");
            ++checked;
        }
        EXPECT_EQ(checked, 4);
    }
}

TEST_F(PhiCanary, DeidentifiedDicomOutputsFollowTheBasicProfile) {
    if (!have("chromium")) GTEST_SKIP() << "chromium is needed for the Encapsulated PDF";
    std::map<std::string, std::string> first_uids;
    for (int round = 0; round < 2; ++round) {
        const std::string o = out("deid-" + std::to_string(round)),
                          d = out("deid-dicom-" + std::to_string(round));
        run("report-deidentify", {exe("report"), study(), "--out", o, "--dicom-out", d,
                                  "--deidentify", "--size", "32", "--planes", "3", "--no-bench"});
        Search s;
        s.tree(d);
        EXPECT_EQ(s.hits, 0);
        std::set<std::string> study_uids, sop_uids;
        int n = 0;
        for (const auto& e : fs::directory_iterator(d)) {
            const auto a = top_level(e.path());
            for (const auto& [name, value] : a)
                EXPECT_TRUE(kDerivedAttributes.count(name)) << e.path() << ": " << name;
            EXPECT_EQ(a.at("PatientIdentityRemoved"), "YES") << e.path();
            EXPECT_NE(a.at("DeidentificationMethod").find("PS3.15"), std::string::npos);
            EXPECT_EQ(a.at("DeidentificationMethodCodeSequence"), "113100^DCM");
            EXPECT_NE(a.at("StudyInstanceUID"), s_study_uid) << "the study UID is replaced";
            EXPECT_EQ(a.at("StudyInstanceUID").rfind("2.25.", 0), 0u);
            EXPECT_EQ(a.count("BodyPartExamined") + a.count("SeriesDescription") +
                          a.count("ImageComments"),
                      0u);
            EXPECT_EQ(a.at("PatientName").rfind("PSEUDONYM^PC-", 0), 0u);
            for (const char* empty : {"PatientBirthDate", "PatientSex", "StudyDate", "StudyTime",
                                      "AccessionNumber", "ReferringPhysicianName"})
                EXPECT_EQ(a.at(empty), "") << empty;
            study_uids.insert(a.at("StudyInstanceUID"));
            sop_uids.insert(a.at("SOPInstanceUID"));
            const std::string name = e.path().filename().string();
            if (round == 0)
                first_uids[name] = a.at("StudyInstanceUID");
            else
                EXPECT_EQ(first_uids[name], a.at("StudyInstanceUID")) << "mapped consistently";
            ++n;
        }
        EXPECT_EQ(n, 4);
        EXPECT_EQ(study_uids.size(), 1u) << "every object of the study gets the same new UID";
        EXPECT_EQ(sop_uids.size(), 4u);
    }
    // --deidentify excludes --show-phi, and needs --dicom-out
    run("deidentify-show-phi",
        {exe("report"), study(), "--out", out("x"), "--dicom-out", out("y"), "--deidentify",
         "--show-phi"},
        2);
    run("deidentify-alone", {exe("report"), study(), "--out", out("x"), "--deidentify"}, 2);
    EXPECT_EQ(logs.hits, 0);
}

}  // namespace
