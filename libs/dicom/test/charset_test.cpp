// SPDX-License-Identifier: Apache-2.0 — libs/dicom/test/charset_test.cpp: every DICOM text value
// reaches outputs as UTF-8 converted per SpecificCharacterSet (issue 11 point 7). Phantom studies
// written by planecast's writer, then given a character set and text pre-encoded in it (Latin-1,
// GB18030, ISO 2022 IR 87, UTF-8); what cannot be converted is replaced visibly and warned about.
#include <cstdio>
#include <string>

#include "synthetic_fixture.hpp"
#include <dcmtk/dcmdata/dctk.h>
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

const char* const kReplacement = "\xEF\xBF\xBD";

struct Case {
    const char* name;
    const char* charset;  // SpecificCharacterSet as stored
    const char* encoded;  // SeriesDescription bytes in that character set
    const char* utf8;     // what every output must show ("" = not convertible here)
};

const Case kCases[] = {
    {"latin1", "ISO_IR 100",
     "Sch\xE4"
     "del K\xF6"
     "ln",
     "Sch\xC3\xA4"
     "del K\xC3\xB6"
     "ln"},
    {"gb18030", "GB18030",
     "\xCD\xB7\xB2\xBF Sch\x81\x30\x8A\x31"
     "del",
     "\xE5\xA4\xB4\xE9\x83\xA8 Sch\xC3\xA4"
     "del"},
    {"utf8", "ISO_IR 192",
     "Sch\xC3\xA4"
     "del \xE5\xA4\xB4\xE9\x83\xA8",
     "Sch\xC3\xA4"
     "del \xE5\xA4\xB4\xE9\x83\xA8"},
    // Japanese through ISO 2022 escapes: DCMTK's iconv build does not convert it (issue 11)
    {"iso2022_ir87", "\\ISO 2022 IR 87", "CT \x1B$BF,It\x1B(B", "CT \xE9\xA0\xAD\xE9\x83\xA8"},
};

bool valid_utf8(const std::string& s) {
    try {
        (void)nlohmann::json(s).dump();
        return true;
    } catch (const nlohmann::json::exception&) {
        return false;
    }
}

// A 4-slice phantom study whose files then carry `c`'s character set and text.
void write_case(const fs::path& dir, const Case& c) {
    const auto scene = phantom::parse_scene(
        R"({"phantom": "head", "geometry": {"extent": [16, 16, 4], "spacing": [12, 12, 10]},
            "storage": {"rescale_intercept": -1024}})",
        "charset", std::string("charset-") + c.name);
    write_study(scene, dir, 2);
    for (const auto& e : fs::directory_iterator(dir)) {
        DcmFileFormat f;
        ASSERT_TRUE(f.loadFile(e.path().c_str()).good());
        ASSERT_TRUE(f.loadAllDataIntoMemory().good());  // saved over the file it came from
        DcmDataset& ds = *f.getDataset();
        ASSERT_TRUE(ds.putAndInsertString(DCM_SpecificCharacterSet, c.charset).good());
        ASSERT_TRUE(ds.putAndInsertString(DCM_SeriesDescription, c.encoded).good());
        ASSERT_TRUE(ds.putAndInsertString(DCM_StudyDescription, c.encoded).good());
        ASSERT_TRUE(ds.putAndInsertString(DCM_Manufacturer, c.encoded).good());
        ASSERT_TRUE(f.saveFile(e.path().c_str(), EXS_LittleEndianExplicit).good());
    }
}

const Warning* find(const std::vector<Warning>& ws, WarningKind k) {
    for (const auto& w : ws)
        if (w.kind == k) return &w;
    return nullptr;
}

class Charset : public ::testing::TestWithParam<Case> {};

}  // namespace

TEST_P(Charset, TextIsUtf8InScanImportSidecarAndSourceStudy) {
    const Case& c = GetParam();
    test::TempDir dir;
    write_case(dir.path(), c);
    ScanReport report;
    const auto all = scan(dir.path(), report);
    ASSERT_EQ(all.size(), 1u);
    const SeriesInfo& s = all.front();
    const std::string desc = s.meta.description;
    const Warning* w = find(s.warnings, WarningKind::TextNotConverted);
    std::printf("[ charset  ] %s (%s): description \"%s\", manufacturer \"%s\"%s%s\n", c.name,
                c.charset, desc.c_str(), s.meta.manufacturer.c_str(), w ? "; warning: " : "",
                w ? w->message.c_str() : "");
    EXPECT_TRUE(valid_utf8(desc));
    if (desc == c.utf8) {
        EXPECT_EQ(w, nullptr);
    } else {
        // Not convertible here: printable ASCII kept, the rest visibly replaced, and warned
        EXPECT_EQ(std::string(c.name), "iso2022_ir87") << desc;
        EXPECT_EQ(desc.rfind("CT ", 0), 0u) << desc;
        EXPECT_NE(desc.find(kReplacement), std::string::npos) << desc;
        ASSERT_NE(w, nullptr);
        EXPECT_NE(w->message.find("ISO 2022 IR 87"), std::string::npos) << w->message;
    }
    EXPECT_EQ(s.meta.manufacturer, desc);

    // Every JSON output parses and holds the converted text (no type_error.316)
    const auto scan_j = nlohmann::json::parse(scan_json(all, report));
    EXPECT_EQ(scan_j["series"][0]["metadata"]["series_description"], desc);
    const auto im = import_series(s);
    const auto side = nlohmann::json::parse(sidecar_json(im));
    EXPECT_EQ(side["metadata"]["series_description"], desc);
    EXPECT_TRUE(valid_utf8(scan_table(all, report)));

    // The report's source-study text (study description) likewise; derived objects say UTF-8
    const SourceStudy src = read_source_study(s.slices.front().file);
    EXPECT_EQ(src.study_description, desc);
    EXPECT_TRUE(valid_utf8(src.phi_patient_name));
    EXPECT_EQ(src.character_set, "ISO_IR 192");  // every copied name is UTF-8 now
}

TEST(CharsetFallback, InvalidUtf8AndUndeclaredBytesAreReplacedAndWarned) {
    for (const Case c : {Case{"bad_utf8", "ISO_IR 192",
                              "ab\xFF\xFE"
                              "cd",
                              ""},
                         Case{"undeclared", "",
                              "K\xF6"
                              "ln",
                              ""}}) {
        test::TempDir dir;
        write_case(dir.path(), c);
        ScanReport report;
        const auto all = scan(dir.path(), report);
        ASSERT_EQ(all.size(), 1u);
        const std::string desc = all.front().meta.description;
        std::printf("[ charset  ] %s: description \"%s\"\n", c.name, desc.c_str());
        EXPECT_TRUE(valid_utf8(desc));
        EXPECT_NE(desc.find(kReplacement), std::string::npos);
        EXPECT_NE(find(all.front().warnings, WarningKind::TextNotConverted), nullptr);
    }
}

INSTANTIATE_TEST_SUITE_P(Sets, Charset, ::testing::ValuesIn(kCases),
                         [](const auto& param_info) { return std::string(param_info.param.name); });
