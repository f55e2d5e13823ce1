// SPDX-License-Identifier: Apache-2.0 — net/test/slow/orthanc_test.cpp: end to end against a
// real Orthanc (issue 15, acceptance 1–3). The fixture runs the Orthanc binary with a generated
// configuration: temporary storage, ephemeral ports on 127.0.0.1, the test AETs in
// DicomModalities, the DICOMweb plugin; it uploads the shared CT series over REST.
#include <algorithm>
#include <cstdio>
#include <functional>
#include <map>

#include "../net_test_util.hpp"
#include <curl/curl.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <planecast/core/error.hpp>
#include <planecast/net/net.hpp>

namespace net = planecast::net;
using namespace planecast::net::test;

namespace {

struct Http {
    long status = 0;
    std::string body;
};

Http http(const std::string& method, const std::string& url, const std::string& body = {}) {
    Http r;
    CURL* h = curl_easy_init();
    curl_easy_setopt(h, CURLOPT_URL, url.c_str());
    curl_easy_setopt(h, CURLOPT_CUSTOMREQUEST, method.c_str());
    curl_easy_setopt(h, CURLOPT_TIMEOUT, 30L);
    curl_easy_setopt(h, CURLOPT_NOSIGNAL, 1L);
    if (method == "POST") {
        curl_easy_setopt(h, CURLOPT_POSTFIELDS, body.data());
        curl_easy_setopt(h, CURLOPT_POSTFIELDSIZE, static_cast<long>(body.size()));
    }
    curl_easy_setopt(h, CURLOPT_WRITEDATA, &r.body);
    curl_easy_setopt(
        h, CURLOPT_WRITEFUNCTION, +[](char* p, std::size_t, std::size_t n, void* u) {
            static_cast<std::string*>(u)->append(p, n);
            return n;
        });
    if (curl_easy_perform(h) == CURLE_OK) curl_easy_getinfo(h, CURLINFO_RESPONSE_CODE, &r.status);
    curl_easy_cleanup(h);
    return r;
}

std::string tag(const fs::path& file, const DcmTagKey& key) {
    DcmFileFormat ff;
    if (ff.loadFile(file.c_str()).bad()) return {};
    OFString v;
    ff.getDataset()->findAndGetOFString(key, v);
    return v.c_str();
}

// The data set outside the file meta group, as explicit-little-endian bytes without group
// lengths: equal bytes mean every element is equal whatever transfer syntax carried it.
std::string dataset_bytes(const fs::path& file, const fs::path& scratch) {
    DcmFileFormat ff;
    if (ff.loadFile(file.c_str()).bad()) return "unreadable " + file.string();
    DcmDataset* ds = ff.getDataset();
    ds->chooseRepresentation(EXS_LittleEndianExplicit, nullptr);
    ds->saveFile(scratch.c_str(), EXS_LittleEndianExplicit, EET_ExplicitLength, EGL_withoutGL);
    return slurp(scratch);
}

class Orthanc : public ::testing::Test {
protected:
    static inline fs::path dir;
    static inline int dicom_port = 0, http_port = 0, move_port = 0, listen_port = 0;
    static inline std::unique_ptr<Child> server;
    static inline std::vector<fs::path> uploaded;
    static inline std::string study;
    static inline std::string phi_name, phi_id;

    static void SetUpTestSuite() {
        dir = temp_dir("orthanc");
        dicom_port = free_port();
        http_port = free_port();
        move_port = free_port();
        listen_port = free_port();
        nlohmann::json cfg = {
            {"Name", "planecast-test"},
            {"StorageDirectory", (dir / "db").string()},
            {"IndexDirectory", (dir / "db").string()},
            {"DicomAet", "ORTHANC"},
            {"DicomPort", dicom_port},
            {"HttpPort", http_port},
            {"HttpBindAddress", "127.0.0.1"},
            {"RemoteAccessAllowed", false},
            {"AuthenticationEnabled", false},
            {"DicomCheckCalledAet", false},
            {"Plugins", {"/usr/share/orthanc/plugins/libOrthancDicomWeb.so"}},
            {"DicomWeb", {{"Enable", true}, {"Root", "/dicom-web/"}}},
            {"DicomModalities",
             {{"fetch", {"FETCHSCU", "127.0.0.1", move_port}},
              {"listen", {"LISTEN", "127.0.0.1", listen_port}}}},
        };
        std::ofstream(dir / "orthanc.json") << cfg.dump(2);
        start_server();
        for (const auto& e : fs::directory_iterator(fs::path(PLANECAST_SHARED_DIR) / "dicom" /
                                                    "ct_philips_head_tilt_minus18p5")) {
            const Http r = http("POST", base() + "/instances", slurp(e.path()));
            ASSERT_EQ(r.status, 200) << e.path() << ": " << r.body;
            uploaded.push_back(e.path());
        }
        study = tag(uploaded.front(), DCM_StudyInstanceUID);
        phi_name = tag(uploaded.front(), DCM_PatientName);
        phi_id = tag(uploaded.front(), DCM_PatientID);
    }
    static void TearDownTestSuite() {
        if (server) {
            server->signal(SIGTERM);
            if (server->wait_for(20) < 0) ADD_FAILURE() << "Orthanc did not stop on SIGTERM";
            server.reset();
            std::error_code ec;
            fs::remove_all(dir / "db", ec);  // the archive this fixture created
        }
    }
    // Orthanc on the fixture's configuration and storage (again after a kill: the same archive)
    static void start_server() {
        server = std::make_unique<Child>(
            std::vector<std::string>{"/usr/sbin/Orthanc", (dir / "orthanc.json").string()},
            dir / "orthanc");
        ASSERT_TRUE(wait_until([] { return http("GET", base() + "/system").status == 200; }, 60))
            << slurp(dir / "orthanc.err");
    }
    static std::string base() { return "http://127.0.0.1:" + std::to_string(http_port); }
    static std::string pacs() { return "ORTHANC@127.0.0.1:" + std::to_string(dicom_port); }

    static void expect_no_phi(const std::string& text) {
        for (const auto& phi : {phi_name, phi_id})
            if (!phi.empty()) {
                EXPECT_EQ(text.find(phi), std::string::npos) << phi << " in: " << text;
            }
    }
    // Every uploaded instance is under out/<study>/<series>/<sop>.dcm with the same data set.
    static void expect_identical(const fs::path& out) {
        std::size_t n = 0;
        for (const auto& src : uploaded) {
            const fs::path got = net::instance_path(out, study, tag(src, DCM_SeriesInstanceUID),
                                                    tag(src, DCM_SOPInstanceUID));
            ASSERT_TRUE(fs::exists(got)) << got;
            const std::string want = dataset_bytes(src, dir / "a.scratch");
            EXPECT_GT(want.size(), 512u * 512u * 2u);  // the pixel data is part of the comparison
            EXPECT_EQ(want, dataset_bytes(got, dir / "b.scratch")) << src << " vs " << got;
            ++n;
        }
        EXPECT_EQ(n, 28u);
    }
    static int fetch(const std::vector<std::string>& extra, const std::string& name) {
        std::vector<std::string> argv = {app("planecast-fetch").string(), "--study", study, "--out",
                                         (dir / name).string(),           "--json"};
        argv.insert(argv.end(), extra.begin(), extra.end());
        return run(argv, dir / name, 120);
    }
};

// Orthanc killed (SIGKILL) while planecast-fetch retrieves the series: no partial instance, a
// non-zero exit with one line naming what arrived, and a rerun against the restarted archive
// completes, skipping what is on disk (issue 25 point 5)
void kill_during_fetch(const std::vector<std::string>& args, const std::string& name,
                       const fs::path& dir, std::unique_ptr<Child>& server,
                       const std::string& study, std::function<void()> restart,
                       std::function<int()> rerun) {
    const fs::path out = dir / name;
    std::vector<std::string> argv = {
        app("planecast-fetch").string(), "--study", study, "--out", out.string(), "--json"};
    argv.insert(argv.end(), args.begin(), args.end());
    // Half the study on disk already (a first run, then every second instance removed)
    ASSERT_EQ(rerun(), 0) << slurp(dir / (name + ".err"));
    std::size_t before = 0, n = 0;
    for (const auto& f : files_under(out))
        if (n++ % 2 == 0) fs::remove(f);
    before = files_under(out).size();
    Child fetch(argv, dir / name);
    // Kill the archive at the first temporary on disk: an instance of the rest is arriving
    // (C-GET and WADO-RS alike put a series' instances in place only once all arrived)
    const bool started = wait_until(
        [&] {
            for (const auto& f : files_under(out))
                if (f.filename().string().front() == '.') return true;
            return false;
        },
        60);
    server->signal(SIGKILL);
    server->wait();
    const int rc = fetch.wait_for(120);
    const std::string err = slurp(dir / (name + ".err"));
    std::printf(
        "[ fault ] %s: Orthanc killed mid-retrieval: exit %d, %zu of 28 instances on disk (%zu "
        "before): %s",
        name.c_str(), rc, files_under(out).size(), before, err.c_str());
    ASSERT_TRUE(started) << err;
    EXPECT_NE(rc, 0) << "a retrieval cut short exited 0: " << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_NE(
        err.find("arrived whole and were kept (" + std::to_string(before) + " already on disk)"),
        std::string::npos)
        << err;
    // Every file left is a whole instance under its final name: no temporary, no torso
    std::size_t kept = 0;
    for (const auto& f : files_under(out)) {
        EXPECT_EQ(f.extension(), ".dcm") << f;
        DcmFileFormat ff;
        EXPECT_TRUE(ff.loadFile(f.c_str()).good()) << f;
        ++kept;
    }
    restart();
    ASSERT_EQ(rerun(), 0) << slurp(dir / (name + ".err"));
    const auto j = nlohmann::json::parse(slurp(dir / (name + ".out")));
    EXPECT_GE(kept, before);
    EXPECT_EQ(j["instances_skipped"].get<std::size_t>(), kept);
    EXPECT_EQ(j["instances_received"].get<std::size_t>() + kept, 28u);
}

// First of the suite: the archive holds the 28 uploaded CT instances only (later tests add
// objects); it is restarted on the same storage afterwards
TEST_F(Orthanc, KilledDuringCGetOrWadoRsLeavesNoPartialInstanceAndARerunCompletes) {
    const std::map<std::string, std::vector<std::string>> methods = {
        {"fault-get",
         {"--from", pacs(), "--aet", "FETCHSCU", "--timeout", "5", "--modality", "CT"}},
        {"fault-dicomweb",
         {"--dicomweb", base() + "/dicom-web", "--timeout", "5", "--modality", "CT"}},
    };
    for (const auto& [name, args] : methods) {
        SCOPED_TRACE(name);
        kill_during_fetch(
            args, name, dir, server, study, [] { start_server(); },
            [&, n = name, a = args] { return fetch(a, n); });
        expect_identical(dir / name);
    }
}

TEST_F(Orthanc, FetchByStudyUidGivesIdenticalDataSetsWithGetMoveAndDicomweb) {
    const std::map<std::string, std::vector<std::string>> methods = {
        {"get", {"--from", pacs(), "--aet", "FETCHSCU"}},
        {"move",
         {"--from", pacs(), "--aet", "FETCHSCU", "--method", "move", "--port",
          std::to_string(move_port)}},
        {"dicomweb", {"--dicomweb", base() + "/dicom-web"}},
    };
    for (const auto& [name, args] : methods) {
        SCOPED_TRACE(name);
        ASSERT_EQ(fetch(args, name), 0) << slurp(dir / (name + ".err"));
        const auto j = nlohmann::json::parse(slurp(dir / (name + ".out")));
        EXPECT_EQ(j["instances_received"], 28);
        EXPECT_EQ(j["failures"], 0);
        expect_identical(dir / name);
        const std::string err = slurp(dir / (name + ".err"));
        EXPECT_NE(err.find("28 of 28 instances"), std::string::npos) << err;
        expect_no_phi(err + slurp(dir / (name + ".out")));
        // a rerun skips every instance already present
        ASSERT_EQ(fetch(args, name), 0) << slurp(dir / (name + ".err"));
        const auto again = nlohmann::json::parse(slurp(dir / (name + ".out")));
        EXPECT_EQ(again["instances_received"], 0);
        EXPECT_EQ(again["instances_skipped"], 28);
    }
}

TEST_F(Orthanc, MoveToPlanecastListenDeliversTheStudyAndOnStudyReports) {
    const fs::path out = dir / "listen";
    const std::string on_study = app("planecast-report").string() +
                                 " {study_dir} --out {study_dir}.report --no-bench --size 64 "
                                 "--planes 2 --threads 2";
    Child listen(
        {app("planecast-listen").string(), "--aet", "LISTEN", "--port", std::to_string(listen_port),
         "--out", out.string(), "--allow", "ORTHANC", "--idle", "1", "--on-study", on_study},
        dir / "listen");
    ASSERT_TRUE(wait_until(
        [] { return slurp(dir / "listen.err").find("listening on") != std::string::npos; }, 20));
    const int rc = run({"/usr/bin/movescu", "-aet", "FETCHSCU", "-aec", "ORTHANC", "-aem", "LISTEN",
                        "-S", "-k", "QueryRetrieveLevel=STUDY", "-k", "StudyInstanceUID=" + study,
                        "127.0.0.1", std::to_string(dicom_port)},
                       dir / "movescu", 120);
    ASSERT_EQ(rc, 0) << slurp(dir / "movescu.err");
    EXPECT_EQ(files_under(out / study).size(), 28u);
    const fs::path html = out / (study + ".report") / "report.html";
    EXPECT_TRUE(wait_until([&] { return fs::exists(html); }, 120)) << slurp(dir / "listen.err");
    listen.signal(SIGTERM);
    EXPECT_EQ(listen.wait_for(60), 0);
    expect_identical(out);
    expect_no_phi(slurp(dir / "listen.err") + slurp(dir / "listen.out"));
}

TEST_F(Orthanc, ReportFromFetchedFolderSentBackLandsInTheSameStudy) {
    const fs::path fetched = dir / "for-report";
    ASSERT_EQ(fetch({"--from", pacs(), "--aet", "FETCHSCU"}, "for-report"), 0);
    const int rc = run({app("planecast-report").string(), (fetched / study).string(), "--out",
                        (dir / "report").string(), "--dicom-out", (dir / "report-dicom").string(),
                        "--no-bench", "--size", "64", "--planes", "2", "--threads", "2", "--send",
                        pacs(), "--send-aet", "FETCHSCU"},
                       dir / "report", 240);
    ASSERT_EQ(rc, 0) << slurp(dir / "report.err");
    const auto sent = files_under(dir / "report-dicom").size();
    ASSERT_GE(sent, 2u);
    EXPECT_NE(slurp(dir / "report.out").find("sent " + std::to_string(sent) + " DICOM files"),
              std::string::npos);
    expect_no_phi(slurp(dir / "report.out") + slurp(dir / "report.err"));
    const nlohmann::json q = {
        {"Level", "Series"}, {"Expand", true}, {"Query", {{"StudyInstanceUID", study}}}};
    const Http r = http("POST", base() + "/tools/find", q.dump());
    ASSERT_EQ(r.status, 200) << r.body;
    std::map<std::string, std::size_t> by_modality;
    for (const auto& s : nlohmann::json::parse(r.body))
        by_modality[s["MainDicomTags"].value("Modality", "")] += s["Instances"].size();
    EXPECT_EQ(by_modality["CT"], 28u);
    EXPECT_EQ(by_modality["OT"] + by_modality["DOC"], sent);  // SC renders + the PDF
    EXPECT_EQ(by_modality["DOC"], 1u);
}

TEST_F(Orthanc, StowRsStoresInstancesAndRefusalsThrow) {
    const fs::path in = dir / "stow-in";
    fs::create_directories(in);
    std::vector<fs::path> files;
    for (int i = 1; i <= 3; ++i)
        files.push_back(write_instance(in, "1.2.826.0.1.3680043.2.1125.77",
                                       "1.2.826.0.1.3680043.2.1125.77.1",
                                       "1.2.826.0.1.3680043.2.1125.77.1." + std::to_string(i)));
    EXPECT_EQ(net::stow_files(base() + "/dicom-web", files).sent, 3);
    const nlohmann::json q = {{"Level", "Instance"},
                              {"Query", {{"StudyInstanceUID", "1.2.826.0.1.3680043.2.1125.77"}}}};
    const Http r = http("POST", base() + "/tools/find", q.dump());
    ASSERT_EQ(r.status, 200) << r.body;
    EXPECT_EQ(nlohmann::json::parse(r.body).size(), 3u);
    try {
        net::stow_files(base() + "/nothing-here", files);
        ADD_FAILURE() << "STOW-RS to a missing service succeeded";
    } catch (const planecast::Error& e) {
        EXPECT_EQ(e.code(), planecast::Errc::WriteFailed);
        EXPECT_NE(std::string(e.what()).find("HTTP 404"), std::string::npos) << e.what();
    }
}

TEST_F(Orthanc, ArchiveAnsweringWithAnErrorGivesOneLine) {
    // an AET Orthanc does not list in DicomModalities: Orthanc refuses C-FIND
    const int rc = fetch({"--from", pacs(), "--aet", "STRANGER"}, "stranger");
    EXPECT_NE(rc, 0);
    const std::string err = slurp(dir / "stranger.err");
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    // a study the archive does not have
    const int rc2 = run({app("planecast-fetch").string(), "--from", pacs(), "--aet", "FETCHSCU",
                         "--study", "1.2.3.4.5.6.7", "--out", (dir / "none").string()},
                        dir / "none", 60);
    EXPECT_EQ(rc2, 7);
    const std::string err2 = slurp(dir / "none.err");
    EXPECT_EQ(std::count(err2.begin(), err2.end(), '\n'), 1) << err2;
    EXPECT_NE(err2.find("no study"), std::string::npos) << err2;
    // DICOMweb at a path that is not a DICOMweb service
    const int rc3 = run({app("planecast-fetch").string(), "--dicomweb", base() + "/nothing-here",
                         "--study", study, "--out", (dir / "web404").string()},
                        dir / "web404", 60);
    EXPECT_EQ(rc3, 3);
    const std::string err3 = slurp(dir / "web404.err");
    EXPECT_EQ(std::count(err3.begin(), err3.end(), '\n'), 1) << err3;
    EXPECT_NE(err3.find("HTTP 404"), std::string::npos) << err3;
}

}  // namespace
