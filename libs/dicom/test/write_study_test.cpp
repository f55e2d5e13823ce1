// SPDX-License-Identifier: Apache-2.0 — libs/dicom/test/write_study_test.cpp: the phantom writer
// produces files that read back (with DCMTK) to exactly the analytic phantom, in every syntax.
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <string>

#include "write_readback.hpp"
#include <gtest/gtest.h>
#include <unistd.h>

#include <planecast/core/error.hpp>
#include <planecast/dicom/write.hpp>
#include <planecast/phantom/scene.hpp>

namespace {

namespace fs = std::filesystem;
using planecast::dicom::write_study;
using planecast::phantom::Scene;
using planecast::test::read_images;

// A fresh, empty folder under the system temp dir, removed at the end of the test.
class TempDir {
public:
    explicit TempDir(const std::string& name)
        : m_path(fs::temp_directory_path() /
                 ("planecast_write_test_" + name + "_" + std::to_string(::getpid()))) {
        fs::remove_all(m_path);
        fs::create_directories(m_path);
    }
    ~TempDir() { fs::remove_all(m_path); }
    const fs::path& path() const { return m_path; }

private:
    fs::path m_path;
};

Scene scene(const std::string& body, const std::string& name = "t") {
    return planecast::phantom::parse_scene(
        R"({"phantom": "heart", "geometry": {"extent": [16, 12, 3], "spacing": [6, 7, 5]}, )" +
            body + "}",
        name + ".json", name);
}

std::string file_bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

std::string transfer_syntax_of(const fs::path& p) {
    DcmFileFormat ff;
    EXPECT_TRUE(ff.loadFile(p.c_str()).good());
    OFString ts;
    ff.getMetaInfo()->findAndGetOFString(DCM_TransferSyntaxUID, ts);
    return ts.c_str();
}

// Writes `s`, reads every image back and checks it against the phantom; returns the images.
std::vector<planecast::test::ReadImage> write_and_check(const Scene& s, const fs::path& dir) {
    const auto summary = write_study(s, dir, 2);
    std::vector<planecast::test::ReadImage> all;
    for (const auto& f : summary.files)
        for (auto& img : read_images(dir / f.name)) {
            if (img.image_type.find("LOCALIZER") == std::string::npos) {
                EXPECT_EQ(planecast::test::check_against_phantom(s, img), 0) << f.name;
            }
            all.push_back(std::move(img));
        }
    return all;
}

TEST(WriteStudy, ReproducesThePhantomInEveryTransferSyntax) {
    const std::map<std::string, std::string> uids{{"implicit-le", "1.2.840.10008.1.2"},
                                                  {"explicit-le", "1.2.840.10008.1.2.1"},
                                                  {"explicit-be", "1.2.840.10008.1.2.2"},
                                                  {"deflate", "1.2.840.10008.1.2.1.99"},
                                                  {"jpeg-lossless", "1.2.840.10008.1.2.4.70"},
                                                  {"jpeg-ls-lossless", "1.2.840.10008.1.2.4.80"},
                                                  {"rle", "1.2.840.10008.1.2.5"}};
    for (const auto& [name, uid] : uids) {
        SCOPED_TRACE(name);
        TempDir dir(name);
        const Scene s =
            scene(R"("storage": {"rescale_intercept": 0, "transfer_syntax": ")" + name + "\"}");
        const auto images = write_and_check(s, dir.path());
        ASSERT_EQ(images.size(), 3u);
        EXPECT_EQ(transfer_syntax_of(dir.path() / images.front().file), uid);
        // Signed storage with negative values (lung is -850 HU, intercept 0).
        EXPECT_EQ(*std::min_element(images[0].stored.begin(), images[0].stored.end()), -850);
    }
}

TEST(WriteStudy, StoresUnsigned12BitRescaledValuesAndPadding) {
    TempDir dir("u12");
    const Scene s = scene(R"("storage": {"signed": false, "bits_stored": 12,
        "rescale_slope": 0.5, "rescale_intercept": -1024},
        "acquisition": {"padding": {"fov_mm": 60, "value": 4095}})");
    const auto images = write_and_check(s, dir.path());
    ASSERT_EQ(images.size(), 3u);
    for (const auto& img : images) {
        EXPECT_FALSE(img.is_signed);
        EXPECT_EQ(img.bits_stored, 12);
        EXPECT_TRUE(img.has_padding);
        EXPECT_EQ(img.padding, 4095);
        EXPECT_EQ(img.stored.front(), 4095);  // a corner lies outside the 60 mm FOV
        EXPECT_DOUBLE_EQ(img.slope, 0.5);
    }
}

TEST(WriteStudy, AppliesPartialVolumeAndSeededNoise) {
    TempDir pv("pv");
    write_and_check(
        scene(R"("acquisition": {"slice_thickness_mm": 6, "partial_volume_points": 4})"),
        pv.path());
    // Noise: the difference to the noise-free phantom has the declared spread, mean ~0.
    TempDir clean("clean"), noisy("noisy"), again("again");
    const std::string geo = R"("geometry": {"extent": [64, 64, 2], "spacing": [2, 2, 5]}, )";
    auto make = [&](const std::string& acq) {
        return planecast::phantom::parse_scene(
            R"({"phantom": "heart", "seed": 9, )" + geo + acq + "}", "n.json", "n");
    };
    write_study(make(R"("storage": {})"), clean.path());
    write_study(make(R"("acquisition": {"noise_sd_hu": 20})"), noisy.path());
    write_study(make(R"("acquisition": {"noise_sd_hu": 20})"), again.path());
    double sum = 0, sum2 = 0;
    int n = 0;
    for (const char* f : {"CT001_00001.dcm", "CT001_00002.dcm"}) {
        const auto a = read_images(clean.path() / f), b = read_images(noisy.path() / f);
        for (std::size_t i = 0; i < a[0].stored.size(); ++i) {
            const double d = b[0].stored[i] - a[0].stored[i];
            sum += d;
            sum2 += d * d;
            ++n;
        }
        EXPECT_EQ(file_bytes(noisy.path() / f), file_bytes(again.path() / f));
    }
    EXPECT_NEAR(sum / n, 0.0, 1.5);
    EXPECT_NEAR(std::sqrt(sum2 / n), 20.0, 1.0);
}

TEST(WriteStudy, SameSceneAndSeedGiveByteIdenticalFiles) {
    TempDir a("a"), b("b"), c("c");
    const Scene s = scene(R"("seed": 4, "extras": {"localizer": true, "structured_report": true},
                             "storage": {"transfer_syntax": "jpeg-ls-lossless"})");
    const auto wa = write_study(s, a.path(), 2);
    const auto wb = write_study(s, b.path(), 1);
    ASSERT_EQ(wa.files.size(), wb.files.size());
    for (std::size_t i = 0; i < wa.files.size(); ++i) {
        EXPECT_EQ(wa.files[i].name, wb.files[i].name);
        EXPECT_EQ(file_bytes(a.path() / wa.files[i].name), file_bytes(b.path() / wb.files[i].name))
            << wa.files[i].name;
    }
    // Another seed: other UIDs, so other bytes.
    Scene other = s;
    other.seed = 5;
    const auto wc = write_study(other, c.path());
    EXPECT_NE(file_bytes(a.path() / wa.files[0].name), file_bytes(c.path() / wc.files[0].name));
}

TEST(WriteStudy, WritesOneEnhancedFileWithPerFramePositions) {
    TempDir dir("enh");
    const Scene s = scene(R"("enhanced": true, "acquisition": {"file_order": "reversed"})");
    const auto summary = write_study(s, dir.path());
    ASSERT_EQ(summary.files.size(), 1u);
    const auto frames = read_images(dir.path() / summary.files[0].name);
    ASSERT_EQ(frames.size(), 3u);
    EXPECT_EQ(frames[0].sop_class, UID_EnhancedCTImageStorage);
    const auto plan = planecast::phantom::plan_slices(s);
    for (const auto& f : frames) {
        EXPECT_EQ(planecast::test::check_against_phantom(s, f), 0);
        // Frame n holds the slice with instance n: reversed, so frame 0 is the top slice.
        const auto& want = plan[plan.size() - 1 - std::size_t(f.frame)].position;
        EXPECT_NEAR(norm(f.position - want), 0.0, 1e-6);
    }
}

TEST(WriteStudy, MixedFolderHoldsLocalizerSecondSeriesAndReport) {
    TempDir dir("mixed");
    const Scene s = scene(R"("extras": {"localizer": true, "second_series": true,
                                        "structured_report": true})");
    const auto summary = write_study(s, dir.path());
    EXPECT_EQ(summary.series.size(), 4u);
    std::set<std::string> series_uids, sop_uids, types;
    int sr = 0;
    for (const auto& f : summary.files) {
        const auto images = read_images(dir.path() / f.name);
        if (images.empty()) {
            DcmFileFormat ff;
            ASSERT_TRUE(ff.loadFile((dir.path() / f.name).c_str()).good());
            OFString cls;
            ff.getDataset()->findAndGetOFString(DCM_SOPClassUID, cls);
            EXPECT_EQ(cls, UID_BasicTextSRStorage);
            ++sr;
            continue;
        }
        for (const auto& img : images) {
            series_uids.insert(img.series_uid);
            sop_uids.insert(img.sop_uid);
            types.insert(img.image_type);
        }
    }
    EXPECT_EQ(sr, 1);
    EXPECT_EQ(series_uids.size(), 3u);                     // axial, thick, localizer
    EXPECT_EQ(sop_uids.size(), summary.files.size() - 1);  // every image its own UID
    EXPECT_TRUE(types.count("ORIGINAL\\PRIMARY\\LOCALIZER"));
    EXPECT_TRUE(types.count("ORIGINAL\\PRIMARY\\AXIAL"));
}

TEST(WriteStudy, IdentityAndDatesComeFromTheScene) {
    TempDir dir("id");
    const Scene s = scene(R"("patient": {"name": "CANARY^NAME", "id": "CANARY-ID"},
                             "study": {"date": "20011231", "accession": "CANARY-ACC"})");
    const auto summary = write_study(s, dir.path());
    DcmFileFormat ff;
    ASSERT_TRUE(ff.loadFile((dir.path() / summary.files[0].name).c_str()).good());
    DcmDataset& ds = *ff.getDataset();
    EXPECT_EQ(planecast::test::get_str(ds, DCM_PatientName), "CANARY^NAME");
    EXPECT_EQ(planecast::test::get_str(ds, DCM_PatientID), "CANARY-ID");
    EXPECT_EQ(planecast::test::get_str(ds, DCM_AccessionNumber), "CANARY-ACC");
    EXPECT_EQ(planecast::test::get_str(ds, DCM_StudyDate), "20011231");
    EXPECT_EQ(planecast::test::get_str(ds, DCM_ContentDate), "20011231");
    EXPECT_EQ(planecast::test::get_str(ds, DCM_StudyInstanceUID),
              planecast::dicom::derive_uid(s, "study"));
}

TEST(WriteStudy, TiltedSeriesRecordsTheTilt) {
    TempDir dir("tilt");
    const Scene s = scene(R"("acquisition": {"tilt_deg": 20})");
    const auto summary = write_study(s, dir.path());
    DcmFileFormat ff;
    ASSERT_TRUE(ff.loadFile((dir.path() / summary.files[0].name).c_str()).good());
    EXPECT_DOUBLE_EQ(planecast::test::get_f64(*ff.getDataset(), DCM_GantryDetectorTilt), 20.0);
    write_and_check(s, TempDir("tilt2").path());
}

TEST(WriteStudy, MissingOutputFolderIsWriteFailed) {
    try {
        write_study(scene("\"seed\": 1"), "/nonexistent/planecast/out");
        FAIL();
    } catch (const planecast::Error& e) {
        EXPECT_EQ(e.code(), planecast::Errc::WriteFailed);
    }
}

TEST(DeriveUid, IsAValidDeterministicUid) {
    const Scene a = scene("\"seed\": 1"), b = scene("\"seed\": 2");
    const std::string u = planecast::dicom::derive_uid(a, "study");
    EXPECT_EQ(u.rfind("2.25.", 0), 0u);
    EXPECT_LE(u.size(), 64u);
    EXPECT_EQ(u.find_first_not_of("0123456789.", 0), std::string::npos);
    EXPECT_NE(u[5], '0');
    EXPECT_EQ(u, planecast::dicom::derive_uid(a, "study"));
    EXPECT_NE(u, planecast::dicom::derive_uid(b, "study"));
    EXPECT_NE(u, planecast::dicom::derive_uid(a, "series:1"));
}

TEST(FormatDs, FitsSixteenCharactersAndRoundTrips) {
    for (double v : {0.0, -0.0, 1.0, -123.046875, 0.318, 1.0 / 3.0, -1e-7, 123456789.123456,
                     -0.3173047220000001}) {
        const std::string s = planecast::dicom::format_ds(v);
        EXPECT_LE(s.size(), 16u) << s;
        EXPECT_NEAR(std::stod(s), v, 1e-9 * std::max(1.0, std::abs(v))) << s;
    }
    EXPECT_EQ(planecast::dicom::format_ds(-0.0), "0");
}

TEST(StoredValue, RoundsAndClampsToTheStorage) {
    planecast::phantom::Storage s;
    s.is_signed = false;
    s.bits_stored = 12;
    s.intercept = -1024;
    EXPECT_EQ(planecast::dicom::stored_value(s, 40.4), 1064);
    EXPECT_EQ(planecast::dicom::stored_value(s, -3000), 0);
    EXPECT_EQ(planecast::dicom::stored_value(s, 5000), 4095);
}

}  // namespace

// Issue 18 point 15: UTF-8 text in the scene is labelled ISO_IR 192 (never Latin-1), and an
// impossible date is refused before anything is written.
TEST(Issue18, P15_PhantomWritesUtf8AsIsoIr192AndRefusesInvalidDates) {
    TempDir dir("utf8");
    const std::string name = "\xC3\x98lsen^Zo\xC3\xAB";  // Ølsen^Zoë in UTF-8
    const Scene s = scene(R"("patient": {"name": ")" + name + R"("})");
    const auto summary = write_study(s, dir.path());
    DcmFileFormat ff;
    ASSERT_TRUE(ff.loadFile((dir.path() / summary.files[0].name).c_str()).good());
    DcmDataset& ds = *ff.getDataset();
    EXPECT_EQ(planecast::test::get_str(ds, DCM_SpecificCharacterSet), "ISO_IR 192");
    EXPECT_EQ(planecast::test::get_str(ds, DCM_PatientName), name);
    // Plain ASCII keeps Latin-1 (ISO_IR 100), as before
    TempDir plain("ascii");
    const auto s2 = write_study(scene(R"("patient": {"name": "PLAIN^NAME"})"), plain.path());
    DcmFileFormat f2;
    ASSERT_TRUE(f2.loadFile((plain.path() / s2.files[0].name).c_str()).good());
    EXPECT_EQ(planecast::test::get_str(*f2.getDataset(), DCM_SpecificCharacterSet), "ISO_IR 100");
    for (const char* bad :
         {R"("study": {"date": "2024-13-45"})", R"("study": {"date": "20241345"})",
          R"("patient": {"birth_date": "20230229"})"}) {
        try {
            (void)scene(bad);
            ADD_FAILURE() << bad << " accepted";
        } catch (const planecast::Error& e) {
            EXPECT_EQ(e.code(), planecast::Errc::BadInput) << e.what();
            EXPECT_NE(std::string(e.what()).find("not a valid date"), std::string::npos)
                << e.what();
        }
    }
    EXPECT_NO_THROW((void)scene(R"("patient": {"birth_date": "20240229"})"));
}
