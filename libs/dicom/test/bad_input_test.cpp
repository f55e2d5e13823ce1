// SPDX-License-Identifier: Apache-2.0 — libs/dicom/test/bad_input_test.cpp: bad files never crash
// or hang; each gives one line naming the file; a series with one bad slice still lists the others.
#include <fstream>
#include <random>

#include "synthetic_fixture.hpp"
#include <dcmtk/dcmdata/dcpixel.h>
#include <dcmtk/dcmdata/dcpixseq.h>
#include <dcmtk/dcmdata/dcpxitem.h>
#include <gtest/gtest.h>

#include <planecast/dicom/series.hpp>

namespace {

namespace fs = std::filesystem;
using namespace planecast;
using namespace planecast::dicom;
using test::Slice;
using test::TempDir;

void write_good_stack(const fs::path& dir, int n) { test::write_stack(dir, n, {}, "good"); }

const SkippedFile* skipped(const ScanReport& r, const std::string& name) {
    for (const auto& s : r.skipped)
        if (s.file.filename() == name) return &s;
    return nullptr;
}

void expect_one_line_naming(const std::string& text, const std::string& name) {
    EXPECT_NE(text.find(name), std::string::npos) << text;
    EXPECT_EQ(text.find('\n'), std::string::npos) << text;
}

TEST(BadInput, ZeroByteAndRandomFilesAreSkippedWithReasons) {
    TempDir t;
    write_good_stack(t.path(), 3);
    std::ofstream(t.path() / "empty.dcm").close();
    std::mt19937 rng(7);
    std::ofstream f(t.path() / "random.dcm", std::ios::binary);
    for (int i = 0; i < 5000; ++i) f.put(static_cast<char>(rng() & 0xff));
    f.close();
    ScanReport r;
    const auto series = scan(t.path(), r);
    ASSERT_EQ(series.size(), 1u);
    EXPECT_EQ(series[0].slices.size(), 3u);
    for (const char* name : {"empty.dcm", "random.dcm"}) {
        const auto* s = skipped(r, name);
        ASSERT_NE(s, nullptr) << name;
        expect_one_line_naming(s->reason, name);
    }
}

TEST(BadInput, TruncatedSliceIsReportedAndTheOthersListed) {
    TempDir t;
    write_good_stack(t.path(), 4);
    Slice s;
    s.z = 4;
    test::write_slice(t.path() / "cut.dcm", s);
    fs::resize_file(t.path() / "cut.dcm", fs::file_size(t.path() / "cut.dcm") - 40);
    ScanReport r;
    const auto series = scan(t.path(), r);
    ASSERT_EQ(series.size(), 1u);
    EXPECT_EQ(series[0].slices.size(), 4u);
    const auto* bad = skipped(r, "cut.dcm");
    ASSERT_NE(bad, nullptr);
    expect_one_line_naming(bad->reason, "cut.dcm");
    bool named = false;
    for (const auto& w : series[0].warnings)
        named = named ||
                (w.kind == WarningKind::BadSlice && w.message.find("cut.dcm") != std::string::npos);
    EXPECT_TRUE(named) << "the series names its bad slice";
    // Issue 18: the import refuses the series naming the bad slice, as for a corrupt RLE slice
    try {
        (void)import_series(series[0]);
        ADD_FAILURE() << "a series with a truncated slice imported";
    } catch (const planecast::Error& e) {
        EXPECT_EQ(e.code(), Errc::BadDicom);
        expect_one_line_naming(e.what(), "cut.dcm");
    }
}

TEST(BadInput, ShortPixelDataIsRefusedNamingTheFile) {
    TempDir t;
    Slice s;
    s.pixels.assign(10, 5);  // 8 × 6 needed
    test::write_slice(t.path() / "short.dcm", s);
    ScanReport r;
    EXPECT_TRUE(scan(t.path(), r).empty());
    const auto* bad = skipped(r, "short.dcm");
    ASSERT_NE(bad, nullptr);
    EXPECT_EQ(bad->code, Errc::BadDicom);
    expect_one_line_naming(bad->reason, "short.dcm");
    EXPECT_NE(bad->reason.find("PixelData"), std::string::npos);
}

TEST(BadInput, MissingRequiredTagsAreNamed) {
    TempDir t;
    const std::pair<const char*, DcmTagKey> cases[] = {
        {"Rows", DCM_Rows},
        {"Columns", DCM_Columns},
        {"PixelSpacing", DCM_PixelSpacing},
        {"ImagePositionPatient", DCM_ImagePositionPatient}};
    for (const auto& [what, tag] : cases) {
        Slice s;
        const DcmTagKey key = tag;
        s.edit = [key](DcmDataset& ds) { delete ds.remove(key); };
        test::write_slice(t.path() / (std::string("no") + what + ".dcm"), s);
    }
    ScanReport r;
    EXPECT_TRUE(scan(t.path(), r).empty());
    for (const auto& [what, tag] : cases) {
        const auto* bad = skipped(r, std::string("no") + what + ".dcm");
        ASSERT_NE(bad, nullptr) << what;
        expect_one_line_naming(bad->reason, std::string("no") + what + ".dcm");
        const std::string expect =
            std::string(what) == "Rows" || std::string(what) == "Columns" ? "Rows/Columns" : what;
        EXPECT_NE(bad->reason.find(expect), std::string::npos) << bad->reason;
    }
}

TEST(BadInput, AbsurdDimensionsAreRefusedBeforeAllocating) {
    TempDir t;
    Slice s;
    s.edit = [](DcmDataset& ds) {
        ds.putAndInsertUint16(DCM_Rows, 65535);
        ds.putAndInsertUint16(DCM_Columns, 65535);
        ds.putAndInsertString(DCM_NumberOfFrames, "5000");
    };
    test::write_slice(t.path() / "huge.dcm", s);
    ScanReport r;
    EXPECT_TRUE(scan(t.path(), r).empty());
    const auto* bad = skipped(r, "huge.dcm");
    ASSERT_NE(bad, nullptr);
    EXPECT_EQ(bad->code, Errc::LimitExceeded);
    expect_one_line_naming(bad->reason, "huge.dcm");
}

TEST(BadInput, UnsupportedTransferSyntaxIsNamedOnImport) {
    TempDir t;
    Slice s;
    s.edit = [](DcmDataset& ds) {
        // Encapsulated MPEG-2 pixel data: valid DICOM that no decoder here handles
        auto* seq = new DcmPixelSequence(DCM_PixelSequenceTag);
        seq->insert(new DcmPixelItem(DCM_PixelItemTag));  // empty basic offset table
        auto* frag = new DcmPixelItem(DCM_PixelItemTag);
        const Uint8 junk[8] = {0, 0, 1, 0xb3, 1, 2, 3, 4};
        frag->putUint8Array(junk, 8);
        seq->insert(frag);
        DcmPixelData* pd = nullptr;
        DcmElement* el = nullptr;
        ds.findAndGetElement(DCM_PixelData, el);
        pd = dynamic_cast<DcmPixelData*>(el);
        ASSERT_NE(pd, nullptr);
        pd->putOriginalRepresentation(EXS_MPEG2MainProfileAtMainLevel, nullptr, seq);
    };
    s.syntax = EXS_MPEG2MainProfileAtMainLevel;
    test::write_slice(t.path() / "mpeg.dcm", s);
    ScanReport r;
    const auto series = scan(t.path(), r);
    ASSERT_EQ(series.size(), 1u);
    try {
        import_series(series[0]);
        FAIL() << "import should refuse MPEG-2";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), Errc::Unsupported);
        expect_one_line_naming(e.what(), "mpeg.dcm");
        EXPECT_NE(std::string(e.what()).find("MPEG2"), std::string::npos) << e.what();
    }
}

TEST(BadInput, MissingOrUnlistableFolderIsOneLine) {
    ScanReport r;
    try {
        scan("/nonexistent/planecast/folder", r);
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), Errc::InputMissing);
        expect_one_line_naming(e.what(), "/nonexistent/planecast/folder");
    }
    if (::geteuid() == 0) GTEST_SKIP() << "running as root: permissions are not enforced";
    TempDir t;
    const fs::path locked = t.path() / "locked";
    fs::create_directories(locked);
    fs::permissions(locked, fs::perms::none);
    try {
        scan(locked, r);
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), Errc::InputMissing);
        expect_one_line_naming(e.what(), "locked");
    }
    fs::permissions(locked, fs::perms::owner_all);
}

}  // namespace
