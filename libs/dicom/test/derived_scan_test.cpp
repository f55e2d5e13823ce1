// SPDX-License-Identifier: Apache-2.0 — libs/dicom/test/derived_scan_test.cpp: Secondary Capture
// renders and an Encapsulated PDF written into a phantom study are read back by scan() as two
// non-importable series of the same study, after the image series, and refused by import.
#include <algorithm>
#include <fstream>
#include <string>

#include "synthetic_fixture.hpp"
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <planecast/dicom/derived.hpp>
#include <planecast/dicom/report_json.hpp>
#include <planecast/dicom/series.hpp>
#include <planecast/dicom/write.hpp>
#include <planecast/phantom/scene.hpp>

namespace {

namespace fs = std::filesystem;
using namespace planecast;
using namespace planecast::dicom;

// A 16 x 12 x 3 head phantom with canary identity, plus 2 SC renders and a PDF in `dir`
void write_study_with_derived(const fs::path& dir) {
    const auto scene = phantom::parse_scene(
        R"({"phantom": "head", "geometry": {"extent": [16, 12, 3], "spacing": [6, 7, 5]},
            "patient": {"name": "ZQXSCANNAME^X", "id": "ZQXSCANID", "birth_date": "19230817"}})",
        "derived.json", "derived");
    const auto study = write_study(scene, dir);
    ASSERT_FALSE(study.files.empty());
    const SourceStudy source = read_source_study(dir / study.files.front().name);
    std::vector<RgbImage> images;
    for (int i = 0; i < 2; ++i) {
        RgbImage im{8, 6, std::vector<std::uint8_t>(8 * 6 * 3, static_cast<std::uint8_t>(40 * i)),
                    "render"};
        images.push_back(std::move(im));
    }
    const fs::path pdf = dir.parent_path() / (dir.filename().string() + ".pdf");
    std::ofstream(pdf, std::ios::binary) << "%PDF-1.4\n%%EOF\n";
    DerivedOptions opt;
    opt.pseudonym = "PC-TEST";
    write_derived_series(source, images, pdf, opt, dir);
    fs::remove(pdf);
}

const SeriesInfo* of_kind(const std::vector<SeriesInfo>& all, SeriesKind k) {
    auto it =
        std::find_if(all.begin(), all.end(), [&](const SeriesInfo& s) { return s.kind == k; });
    return it == all.end() ? nullptr : &*it;
}

TEST(DerivedScan, RendersAndPdfAreListedAsNonImportableSeriesOfTheSameStudy) {
    test::TempDir t;
    const fs::path dir = t.path() / "study";
    fs::create_directories(dir);
    write_study_with_derived(dir);
    ScanReport report;
    const auto all = scan(dir, report);
    EXPECT_TRUE(report.skipped.empty()) << report.skipped.front().reason;  // nothing left out

    ASSERT_EQ(all.size(), 3u);
    const SeriesInfo& ct = all[0];  // image stacks first: their indices do not move
    EXPECT_EQ(ct.kind, SeriesKind::ImageStack);
    EXPECT_TRUE(ct.importable());
    EXPECT_EQ(ct.slices.size(), 3u);
    EXPECT_FALSE(ct.study_uid.empty());

    const SeriesInfo* sc = of_kind(all, SeriesKind::ColourImages);
    const SeriesInfo* doc = of_kind(all, SeriesKind::Documents);
    ASSERT_NE(sc, nullptr);
    ASSERT_NE(doc, nullptr);
    for (const SeriesInfo* s : {sc, doc}) {
        SCOPED_TRACE(to_string(s->kind));
        EXPECT_GT(s->index, ct.index);
        EXPECT_FALSE(s->importable());
        EXPECT_TRUE(s->slices.empty());
        EXPECT_EQ(s->study_uid, ct.study_uid);
        EXPECT_NE(s->series_uid, ct.series_uid);
        EXPECT_EQ(static_cast<std::size_t>(s->files), s->instance_files.size());
        // Import refuses with one line naming a file of the series
        try {
            import_series(*s);
            ADD_FAILURE() << "import should refuse " << to_string(s->kind);
        } catch (const Error& e) {
            EXPECT_EQ(e.code(), Errc::Unsupported);
            const std::string what = e.what();
            EXPECT_NE(what.find(s->instance_files.front().filename().string()), std::string::npos)
                << what;
            EXPECT_EQ(what.find('\n'), std::string::npos) << what;
        }
    }
    EXPECT_NE(sc->series_uid, doc->series_uid);
    EXPECT_EQ(sc->files, 2);
    EXPECT_EQ(sc->meta.modality, "OT");
    EXPECT_EQ(sc->sop_class_name, "Secondary Capture Image Storage");
    EXPECT_NE(sc->unsupported.find("colour Secondary Capture image (RGB"), std::string::npos)
        << sc->unsupported;
    EXPECT_EQ(sc->columns, 8);
    EXPECT_EQ(sc->rows, 6);
    EXPECT_EQ(doc->files, 1);
    EXPECT_EQ(doc->meta.modality, "DOC");
    EXPECT_EQ(doc->sop_class_name, "Encapsulated PDF Storage");
    EXPECT_EQ(doc->unsupported, "Encapsulated PDF document, not an image volume");

    // Both outputs say so, and neither carries the patient identity
    const auto j = nlohmann::json::parse(scan_json(all, report));
    ASSERT_EQ(j["series"].size(), 3u);
    EXPECT_TRUE(j["series"][0]["importable"].get<bool>());
    EXPECT_FALSE(j["series"][0].contains("reason"));
    for (std::size_t i = 1; i < 3; ++i) {
        const auto& e = j["series"][i];
        EXPECT_FALSE(e["importable"].get<bool>());
        EXPECT_FALSE(e["reason"].get<std::string>().empty());
        EXPECT_EQ(e["study_uid"], ct.study_uid);
        EXPECT_NE(e["series_uid"], ct.series_uid);
    }
    const std::string table = scan_table(all, report);
    EXPECT_NE(table.find("not importable: colour Secondary Capture image"), std::string::npos)
        << table;
    EXPECT_NE(table.find("not importable: Encapsulated PDF document"), std::string::npos) << table;
    EXPECT_NE(table.find("(the study of series 0)"), std::string::npos) << table;
    for (const std::string& text : {j.dump(), table})
        for (const char* canary : {"ZQXSCANNAME", "ZQXSCANID", "19230817", "PSEUDONYM"})
            EXPECT_EQ(text.find(canary), std::string::npos) << canary;
}

}  // namespace
