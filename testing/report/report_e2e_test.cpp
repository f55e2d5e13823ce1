// SPDX-License-Identifier: Apache-2.0 — testing/report/report_e2e_test.cpp: planecast-report end
// to end (issue 8): report for head and heart phantoms, loaded in headless Chromium with no
// network; no PHI anywhere; DICOM outputs valid and read back (dcmdump, planecast-scan: own
// non-importable series of the source study); bad input.
#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include <planecast/dicom/series.hpp>
#include <planecast/dicom/write.hpp>
#include <planecast/phantom/scene.hpp>
#include <planecast/testing/canaries.hpp>
#include <planecast/testing/chromium.hpp>
#include <planecast/testing/process.hpp>

namespace fs = std::filesystem;

namespace {

const fs::path kBin = fs::path(PLANECAST_BINARY_DIR) / "bin";
const fs::path kScenes = fs::path(PLANECAST_SOURCE_DIR) / "data-synthetic" / "scenes";

// The canaries, the apps run as processes, files read
using planecast::testing::have;
using planecast::testing::kCanaries;
using planecast::testing::run;
constexpr auto& slurp = planecast::testing::bytes_of;

fs::path fresh_dir(const std::string& name) {
    const fs::path d = fs::path(PLANECAST_BINARY_DIR) / "testing-report" / name;
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

// Writes a phantom study from a scene file (optionally with extra JSON keys merged in)
fs::path write_phantom(const std::string& scene_name, const fs::path& dir,
                       const std::string& extra_keys = {}) {
    std::string text = slurp(kScenes / (scene_name + ".json"));
    if (!extra_keys.empty()) {
        const auto brace = text.rfind('}');
        text = text.substr(0, brace) + ", " + extra_keys + "\n}\n";
    }
    const auto scene = planecast::phantom::parse_scene(text, scene_name, scene_name);
    const fs::path study = dir / "study";
    fs::create_directories(study);
    planecast::dicom::write_study(scene, study, 0);
    return study;
}

std::string report_cmd(const fs::path& study, const fs::path& out, const std::string& extra) {
    return (kBin / "planecast-report").string() + " '" + study.string() + "' --out '" +
           out.string() + "' --size 96 --bench-size 48 --bench-steps 1,0.5 --bench-repeat 1 " +
           extra;
}

// Every file under `dir` (names and contents) and the log must be free of the canaries
void expect_no_canary(const fs::path& dir, const std::string& log) {
    for (const auto& c : kCanaries) EXPECT_EQ(log.find(c), std::string::npos) << c << " in log";
    planecast::testing::expect_no_canary(dir);
}

// Loads the report in headless Chromium with every host unresolvable; checks images and network
void check_in_chromium(const fs::path& out) {
    const std::string html = slurp(out / "report.html");
    // No network reference: every src is a data URI and no URL scheme appears in markup
    EXPECT_EQ(html.find("http://"), std::string::npos);
    EXPECT_EQ(html.find("https://"), std::string::npos);
    const std::regex src_re("src=\"([^\"]{0,32})");
    std::size_t images = 0;
    for (auto it = std::sregex_iterator(html.begin(), html.end(), src_re);
         it != std::sregex_iterator(); ++it, ++images)
        EXPECT_EQ((*it)[1].str().rfind("data:image/png;base64,", 0), 0u) << (*it)[1].str();
    EXPECT_GE(images, 10u);
    if (!have("chromium")) GTEST_SKIP() << "chromium is not installed: load check skipped";
    const fs::path dom_log = out.parent_path() / "chromium-dom.log";
    const std::string dom_cmd = planecast::testing::offline_chromium(5000) + "--dump-dom " +
                                planecast::testing::file_url(out / "report.html") + " 2> " +
                                planecast::testing::q(out.parent_path() / "chromium-dom.err");
    ASSERT_EQ(run(dom_cmd, dom_log), 0);
    const std::string dom = slurp(dom_log);
    const std::string want =
        "data-images-loaded=\"" + std::to_string(images) + "/" + std::to_string(images) + "\"";
    EXPECT_NE(dom.find(want), std::string::npos) << "expected " << want;
    EXPECT_EQ(dom.find("data-loaded=\"0\""), std::string::npos);
    const std::string err = slurp(out.parent_path() / "chromium-dom.err");
    EXPECT_EQ(err.find("ERR_NAME_NOT_RESOLVED"), std::string::npos) << "a request left: " << err;
    EXPECT_EQ(err.find("net::ERR_"), std::string::npos) << err;
    // A screenshot of the page, for people to look at (testing-report/*/screenshot.png)
    planecast::testing::expect_screenshot(5000, out / "report.html", "1280,4000",
                                          out.parent_path() / "screenshot.png",
                                          out.parent_path() / "chromium-shot.log");
}

}  // namespace

TEST(ReportEndToEnd, HeadPhantomReportLoadsInChromiumWithoutNetwork) {
    const fs::path dir = fresh_dir("head");
    const fs::path study = write_phantom("head-small", dir);
    ASSERT_EQ(run(report_cmd(study, dir / "out", ""), dir / "log.txt"), 0)
        << slurp(dir / "log.txt");
    const std::string html = slurp(dir / "out" / "report.html");
    EXPECT_NE(html.find("Research use only — not for diagnosis"), std::string::npos);
    EXPECT_NE(html.find("BodyPartExamined"), std::string::npos);  // the tag that decided
    for (const char* p : {"brain", "subdural", "stroke", "bone"})
        EXPECT_TRUE(
            fs::exists(dir / "out" / "images" / (std::string("window-") + p + "-axial.png")))
            << p;
    EXPECT_TRUE(fs::exists(dir / "out" / "images" / "render-difference.png"));
    EXPECT_NE(html.find("Accuracy against time"), std::string::npos);
    check_in_chromium(dir / "out");
}

TEST(ReportEndToEnd, HeartPhantomUsesHeartPresetsAndPrintsPdf) {
    const fs::path dir = fresh_dir("heart");
    const fs::path study = write_phantom("heart-small", dir);
    const bool pdf = have("chromium");
    ASSERT_EQ(run(report_cmd(study, dir / "out", pdf ? "--pdf" : ""), dir / "log.txt"), 0)
        << slurp(dir / "log.txt");
    for (const char* p : {"cardiac", "coronary-cta", "mediastinum", "lung"})
        EXPECT_TRUE(
            fs::exists(dir / "out" / "images" / (std::string("window-") + p + "-sagittal.png")))
            << p;
    check_in_chromium(dir / "out");
    if (pdf) {
        const std::string head = slurp(dir / "out" / "report.pdf").substr(0, 5);
        EXPECT_EQ(head, "%PDF-");
    }
}

TEST(ReportEndToEnd, CanaryPhiAppearsNowhereAndDicomOutputsAreValid) {
    if (!have("chromium")) GTEST_SKIP() << "chromium is not installed (needed for --dicom-out)";
    const fs::path dir = fresh_dir("phi");
    const std::string identity =
        "\"patient\": {\"name\": \"ZQXCANARYNAME^ZQX\", \"id\": \"ZQXID4711\", "
        "\"birth_date\": \"19230817\"}, \"study\": {\"accession\": \"ZQXACC0815\", "
        "\"institution\": \"ZQXINSTITUT\", \"date\": \"20190923\", \"time\": \"235959\"}";
    const fs::path study = write_phantom("head-small", dir, identity);
    // The source really carries the canaries (otherwise the test proves nothing)
    const std::string first = slurp(*fs::directory_iterator(study));
    for (const auto& c : kCanaries) ASSERT_NE(first.find(c), std::string::npos) << c;

    const fs::path out = dir / "out", dcm = dir / "dcm";
    ASSERT_EQ(
        run(report_cmd(study, out, "--pdf --dicom-out '" + dcm.string() + "'"), dir / "log.txt"), 0)
        << slurp(dir / "log.txt");
    expect_no_canary(out, slurp(dir / "log.txt"));
    expect_no_canary(dcm, "");
    if (have("pdftotext")) {
        ASSERT_EQ(run("pdftotext '" + (out / "report.pdf").string() + "' -", dir / "pdf.txt"), 0);
        const std::string text = slurp(dir / "pdf.txt");
        EXPECT_NE(text.find("Research use only"), std::string::npos);
        for (const auto& c : kCanaries) EXPECT_EQ(text.find(c), std::string::npos) << c;
    }

    // dciodvfy: no "Error" line for any output; dcmdump reads each back
    std::size_t sc = 0, doc = 0;
    for (const auto& e : fs::directory_iterator(dcm)) {
        const std::string name = e.path().filename().string();
        sc += name.rfind("SC_", 0) == 0;
        doc += name.rfind("DOC_", 0) == 0;
        if (have("dciodvfy")) {
            run("dciodvfy '" + e.path().string() + "'", dir / "dciodvfy.txt");
            const std::string v = slurp(dir / "dciodvfy.txt");
            EXPECT_EQ(v.find("Error"), std::string::npos) << name << ":\n" << v;
        }
        if (have("dcmdump")) {
            EXPECT_EQ(run("dcmdump '" + e.path().string() + "'", dir / "dcmdump.txt"), 0) << name;
            const std::string dump = slurp(dir / "dcmdump.txt");
            EXPECT_NE(dump.find("WSD"), std::string::npos) << name;  // SC Equipment module
            for (const auto& c : kCanaries) EXPECT_EQ(dump.find(c), std::string::npos) << c;
        }
    }
    EXPECT_EQ(sc, 3u);
    EXPECT_EQ(doc, 1u);

    // Read back by the scan: the three SC renders and the PDF are two series of their own,
    // listed after the image series as not importable, nothing skipped. dcmdump shows the
    // study UID is the source's and the series UIDs are new.
    namespace dicom = planecast::dicom;
    dicom::ScanReport src_report, out_report;
    const auto src_series = dicom::scan(study, src_report);
    const auto out_series = dicom::scan(dcm, out_report);
    ASSERT_FALSE(src_series.empty());
    EXPECT_EQ(out_report.files_seen, 4);
    EXPECT_TRUE(out_report.skipped.empty());  // nothing unreadable, nothing left out
    ASSERT_EQ(out_series.size(), 2u);
    EXPECT_EQ(out_series[0].kind, dicom::SeriesKind::ColourImages);
    EXPECT_EQ(out_series[0].files, 3);
    EXPECT_EQ(out_series[1].kind, dicom::SeriesKind::Documents);
    EXPECT_EQ(out_series[1].files, 1);
    for (const auto& s : out_series) {
        EXPECT_FALSE(s.importable());
        EXPECT_EQ(s.study_uid, src_series[0].study_uid);
        EXPECT_NE(s.series_uid, src_series[0].series_uid);
    }
    auto tag = [&](const fs::path& file, const char* key) {
        run("dcmdump +P " + std::string(key) + " '" + file.string() + "'", dir / "tag.txt");
        return slurp(dir / "tag.txt");
    };
    const fs::path src_file = src_series[0].slices[0].file;
    for (const char* f : {"SC_0001.dcm", "DOC_0001.dcm"}) {
        const std::string study_uid = tag(dcm / f, "StudyInstanceUID");
        ASSERT_NE(study_uid.find("StudyInstanceUID"), std::string::npos);
        EXPECT_EQ(study_uid, tag(src_file, "StudyInstanceUID")) << f;
        EXPECT_NE(study_uid.find(src_series[0].study_uid), std::string::npos) << f;
        EXPECT_NE(tag(dcm / f, "SeriesInstanceUID"), tag(src_file, "SeriesInstanceUID")) << f;
    }
    EXPECT_NE(tag(dcm / "SC_0001.dcm", "SeriesInstanceUID"),
              tag(dcm / "DOC_0001.dcm", "SeriesInstanceUID"));

    // planecast-scan on the source study plus the outputs: the SC series and the PDF series
    // are separate, non-importable series of the CT's study, in the JSON and in the table
    const fs::path both = dir / "study-and-outputs";
    fs::create_directories(both);
    fs::copy(study, both / "study", fs::copy_options::recursive);
    fs::copy(dcm, both / "dcm", fs::copy_options::recursive);
    const std::string scan_exe = (kBin / "planecast-scan").string();
    ASSERT_EQ(run(scan_exe + " --json '" + both.string() + "'", dir / "scan.json"), 0)
        << slurp(dir / "scan.json");
    const auto j = nlohmann::json::parse(slurp(dir / "scan.json"));
    ASSERT_EQ(j["series"].size(), src_series.size() + 2);
    EXPECT_TRUE(j["skipped"].empty()) << j["skipped"].dump();
    const auto& ct = j["series"][0];
    EXPECT_EQ(ct["metadata"]["modality"], "CT");
    EXPECT_TRUE(ct["importable"].get<bool>());
    const std::string study_uid = ct["study_uid"].get<std::string>();
    EXPECT_EQ(study_uid, src_series[0].study_uid);
    std::size_t sc_series = 0, doc_series = 0;
    std::vector<std::string> series_uids;
    for (const auto& e : j["series"]) {
        series_uids.push_back(e["series_uid"].get<std::string>());
        EXPECT_EQ(e["study_uid"], study_uid) << e.dump();
        const std::string kind = e["kind"].get<std::string>();
        if (kind == "image_stack") continue;
        EXPECT_FALSE(e["importable"].get<bool>()) << e.dump();
        EXPECT_GT(e["index"].get<int>(), ct["index"].get<int>());
        const std::string reason = e["reason"].get<std::string>();
        if (kind == "colour_images") {
            ++sc_series;
            EXPECT_EQ(e["metadata"]["modality"], "OT");
            EXPECT_EQ(e["sop_class"], "Secondary Capture Image Storage");
            EXPECT_EQ(e["files"], 3);
            EXPECT_NE(reason.find("colour Secondary Capture image (RGB"), std::string::npos)
                << reason;
        } else if (kind == "documents") {
            ++doc_series;
            EXPECT_EQ(e["metadata"]["modality"], "DOC");
            EXPECT_EQ(e["sop_class"], "Encapsulated PDF Storage");
            EXPECT_EQ(e["files"], 1);
            EXPECT_EQ(reason, "Encapsulated PDF document, not an image volume");
        } else {
            ADD_FAILURE() << "unexpected kind " << kind;
        }
    }
    EXPECT_EQ(sc_series, 1u);
    EXPECT_EQ(doc_series, 1u);
    std::sort(series_uids.begin(), series_uids.end());
    EXPECT_EQ(std::unique(series_uids.begin(), series_uids.end()), series_uids.end());
    ASSERT_EQ(run(scan_exe + " '" + both.string() + "'", dir / "scan.txt"), 0);
    const std::string table = slurp(dir / "scan.txt");
    EXPECT_NE(table.find("not importable: colour Secondary Capture image"), std::string::npos)
        << table;
    EXPECT_NE(table.find("not importable: Encapsulated PDF document"), std::string::npos) << table;
    EXPECT_NE(table.find("(the study of series 0)"), std::string::npos) << table;
    for (const auto& c : kCanaries) {
        EXPECT_EQ(table.find(c), std::string::npos) << c << " in the scan table";
        EXPECT_EQ(j.dump().find(c), std::string::npos) << c << " in the scan JSON";
    }
    // Import picks the CT on its own and refuses the renders with one line (Unsupported)
    const std::string import_exe = (kBin / "planecast-import").string();
    EXPECT_EQ(
        run(import_exe + " '" + both.string() + "' --out '" + (dir / "ct.nrrd").string() + "'",
            dir / "import-ct.txt"),
        0)
        << slurp(dir / "import-ct.txt");
    const std::string sc_index = std::to_string(src_series.size());
    EXPECT_EQ(run(import_exe + " '" + both.string() + "' --series " + sc_index + " --out '" +
                      (dir / "sc.nrrd").string() + "'",
                  dir / "import-sc.txt"),
              5);
    const std::string refusal = slurp(dir / "import-sc.txt");
    EXPECT_NE(refusal.find("not importable as a volume"), std::string::npos) << refusal;
    EXPECT_EQ(std::count(refusal.begin(), refusal.end(), '\n'), 1) << refusal;
    EXPECT_FALSE(fs::exists(dir / "sc.nrrd"));
    // The report's picker reports the CT and lists the outputs as not importable
    ASSERT_EQ(run(report_cmd(both, dir / "out-both", "--no-bench"), dir / "log-both.txt"), 0)
        << slurp(dir / "log-both.txt");
    const std::string html_both = slurp(dir / "out-both" / "report.html");
    EXPECT_NE(html_both.find("<b>reported</b>"), std::string::npos);
    EXPECT_NE(html_both.find("colour Secondary Capture image"), std::string::npos);
    EXPECT_NE(html_both.find("Encapsulated PDF document"), std::string::npos);
    // Asked to report the renders: a report that says why not, and Unsupported (exit 5)
    EXPECT_EQ(run(report_cmd(both, dir / "out-sc", "--no-bench --series " + sc_index),
                  dir / "log-sc.txt"),
              5)
        << slurp(dir / "log-sc.txt");
    EXPECT_NE(slurp(dir / "out-sc" / "report.html").find("is not importable as a volume"),
              std::string::npos);

    // With --show-phi the DICOM outputs carry the source patient module, as documented
    const fs::path dcm_phi = dir / "dcm-phi";
    ASSERT_EQ(run(report_cmd(study, dir / "out-phi",
                             "--no-bench --show-phi --dicom-out '" + dcm_phi.string() + "'"),
                  dir / "log-phi.txt"),
              0)
        << slurp(dir / "log-phi.txt");
    const std::string sc_phi = slurp(dcm_phi / "SC_0001.dcm");
    EXPECT_NE(sc_phi.find("ZQXCANARYNAME"), std::string::npos);
    EXPECT_NE(sc_phi.find("ZQXID4711"), std::string::npos);
}

TEST(ReportEndToEnd, BadInputGivesACompleteReportThatSaysSoOrAClearError) {
    const fs::path dir = fresh_dir("bad");
    // Missing folder: a clear error, nothing written
    EXPECT_EQ(run(report_cmd(dir / "missing", dir / "out-missing", ""), dir / "log0.txt"), 3);
    EXPECT_FALSE(fs::exists(dir / "out-missing"));
    // Empty folder: a report that says so, and a non-zero exit
    fs::create_directories(dir / "empty");
    EXPECT_EQ(run(report_cmd(dir / "empty", dir / "out-empty", ""), dir / "log1.txt"), 3);
    EXPECT_NE(slurp(dir / "out-empty" / "report.html").find("holds no files"), std::string::npos);
    EXPECT_NE(slurp(dir / "log1.txt").find("says so"), std::string::npos);
    // No image series: only a non-DICOM file and nothing usable
    fs::create_directories(dir / "noimage");
    std::ofstream(dir / "noimage" / "notes.txt") << "not DICOM\n";
    EXPECT_EQ(run(report_cmd(dir / "noimage", dir / "out-noimage", ""), dir / "log2.txt"), 4);
    EXPECT_NE(slurp(dir / "out-noimage" / "report.html").find("no usable image series"),
              std::string::npos);
    // A series that cannot be represented: one slice moved 7.8 mm off the stack axis. The scan
    // marks it not importable (issue 18 point 7), so the folder holds no usable series: exit 4
    if (have("dcmodify")) {
        const fs::path study = write_phantom("heart-small", dir / "offaxis");
        std::vector<fs::path> files;
        for (const auto& e : fs::directory_iterator(study)) files.push_back(e.path());
        std::sort(files.begin(), files.end());
        ASSERT_GT(files.size(), 10u);
        ASSERT_EQ(
            run("dcmodify -nb -m '(0020,0032)=-73.1\\-81.0\\-2.0' '" + files[9].string() + "'",
                dir / "dcmodify.txt"),
            0);
        EXPECT_EQ(run(report_cmd(study, dir / "out-offaxis", ""), dir / "log3.txt"), 4)
            << slurp(dir / "log3.txt");
        const std::string html = slurp(dir / "out-offaxis" / "report.html");
        EXPECT_NE(html.find("No images could be produced"), std::string::npos);
        EXPECT_NE(html.find("off the stack"), std::string::npos);
        EXPECT_NE(html.find("Series</h2>"), std::string::npos);  // the scan part is there
        EXPECT_FALSE(fs::exists(dir / "out-offaxis" / "images"));
    }
    // Never a half-written report: no temporary siblings left behind
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

TEST(ReportEndToEnd, EveryCtSeriesOfTheSharedSetGetsAReport) {
    const fs::path shared = fs::path(PLANECAST_SHARED_DIR) / "dicom";
    if (!fs::is_directory(shared)) GTEST_SKIP() << shared << " is absent";
    int done = 0;
    for (const auto& e : fs::directory_iterator(shared)) {
        const std::string name = e.path().filename().string();
        if (!e.is_directory() || name.rfind("ct_", 0) != 0) continue;
        const fs::path dir = fresh_dir("shared-" + name);
        ASSERT_EQ(run(report_cmd(e.path(), dir / "out", ""), dir / "log.txt"), 0)
            << name << ":\n"
            << slurp(dir / "log.txt");
        EXPECT_TRUE(fs::exists(dir / "out" / "images" / "render-plane.png")) << name;
        // Issue 30: the QC section's kVp is the reported series' header value, every dose value
        // states a unit and a source or why it is absent, and the regions' thumbnail is written
        const auto j = nlohmann::json::parse(slurp(dir / "out" / "report.json"));
        planecast::dicom::ScanReport sr;
        const auto all = planecast::dicom::scan(e.path(), sr);
        const auto& chosen = all.at(j["series"]["index"].get<std::size_t>());
        ASSERT_TRUE(j["qc"].is_object()) << name;
        if (chosen.meta.kvp) {
            EXPECT_EQ(j["qc"]["dose"]["kvp"]["value"].get<double>(), *chosen.meta.kvp) << name;
        }
        for (const char* q : {"ctdivol", "dlp", "kvp", "mas", "scan_length"}) {
            const auto& v = j["qc"]["dose"][q];
            EXPECT_FALSE(v["unit"].get<std::string>().empty()) << name << " " << q;
            EXPECT_TRUE(v["value"].is_null() ? v["note"].get<std::string>().find("absent") == 0
                                             : !v["source"].get<std::string>().empty())
                << name << " " << q;
        }
        EXPECT_TRUE(fs::exists(dir / "out" / "images" / "qc-regions.png")) << name;
        check_in_chromium(dir / "out");
        ++done;
    }
    EXPECT_GE(done, 1);
}

// Issue 11 point 6: a report covers exactly one study. Two phantom studies (two patients) in one
// folder are refused with one line per study unless --study picks one; the scan table groups.
TEST(ReportEndToEnd, TwoStudiesInOneFolderAreRefusedUnlessStudyPicksOne) {
    const fs::path dir = fresh_dir("two-studies");
    const fs::path folder = dir / "folder";
    const fs::path a = write_phantom("heart-small", dir / "a");
    const fs::path b = write_phantom("head-small", dir / "b",
                                     R"("patient": {"name": "OTHER^PATIENT", "id": "OTHER-ID"})");
    fs::create_directories(folder);
    fs::rename(a, folder / "a");
    fs::rename(b, folder / "b");

    ASSERT_EQ(run(report_cmd(folder, dir / "out", "--no-bench"), dir / "refused.txt"), 2);
    const std::string refused = slurp(dir / "refused.txt");
    std::printf("[ studies  ] refused:\n%s", refused.c_str());
    EXPECT_NE(refused.find("holds 2 studies; a report covers one: choose it with --study KEY|UID"),
              std::string::npos)
        << refused;
    const std::regex line_re("\n  (PC-[0-9a-f]{12}): 1 series, CT");
    std::vector<std::string> keys;
    for (auto it = std::sregex_iterator(refused.begin(), refused.end(), line_re);
         it != std::sregex_iterator(); ++it)
        keys.push_back((*it)[1].str());
    ASSERT_EQ(keys.size(), 2u) << refused;
    EXPECT_FALSE(fs::exists(dir / "out"));

    // --study KEY: that study only (its series in the table, its key on the page)
    for (const auto& key : keys) {
        const fs::path out = dir / ("out-" + key);
        ASSERT_EQ(run(report_cmd(folder, out, "--no-bench --study " + key),
                      dir / ("log-" + key + ".txt")),
                  0)
            << slurp(dir / ("log-" + key + ".txt"));
        const std::string html = slurp(out / "report.html");
        EXPECT_NE(html.find(key), std::string::npos) << key;
        for (const auto& other : keys)
            if (other != key) {
                EXPECT_EQ(html.find(other), std::string::npos) << other << " shown";
            }
        EXPECT_EQ(html.find("OTHER^PATIENT"), std::string::npos);
    }
    EXPECT_EQ(run(report_cmd(folder, dir / "out-none", "--no-bench --study PC-000000000000"),
                  dir / "none.txt"),
              2);
    EXPECT_NE(slurp(dir / "none.txt").find("--study PC-000000000000: no such study here"),
              std::string::npos);

    // planecast-scan's table: one heading line per study, each with its series under it
    ASSERT_EQ(
        run((kBin / "planecast-scan").string() + " '" + folder.string() + "'", dir / "scan.txt"),
        0);
    const std::string table = slurp(dir / "scan.txt");
    std::printf("[ studies  ] planecast-scan:\n%s", table.c_str());
    const std::regex heading("\nstudy [0-9.]+: 1 series\n");
    EXPECT_EQ(std::distance(std::sregex_iterator(table.begin(), table.end(), heading),
                            std::sregex_iterator()),
              2)
        << table;
}
