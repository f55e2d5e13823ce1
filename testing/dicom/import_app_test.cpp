// SPDX-License-Identifier: Apache-2.0 — testing/dicom/import_app_test.cpp: planecast-import writes
// atomically (a failure leaves no partial or temporary file) and the apps exit with documented
// codes.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>

#include "dicom_apps.hpp"
#include <dcmtk/dcmdata/dcrleerg.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

namespace {

namespace fs = std::filesystem;
using namespace planecast::dicom::test;  // Slice, TempDir, write_stack, entries, kImport
using namespace planecast::testing;      // run, q, cmd, bytes_of

TEST(ImportApp, WritesVolumeAndSidecarWithoutLeftovers) {
    TempDir in, out;
    write_stack(in.path(), 3);
    const Outcome r = run(cmd({kImport, q(in.path()), "--out", q(out.path() / "v.nrrd")}));
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_TRUE(fs::exists(out.path() / "v.nrrd"));
    EXPECT_TRUE(fs::exists(out.path() / "v.json"));
    EXPECT_EQ(entries(out.path()), 2u) << "no temporary file left";
    std::ifstream f(out.path() / "v.json");
    std::stringstream text;
    text << f.rdbuf();
    EXPECT_EQ(text.str().find("Secret"), std::string::npos) << "no PHI in the sidecar";
    EXPECT_EQ(text.str().find("PHI-12345"), std::string::npos) << "no PHI in the sidecar";
}

TEST(ImportApp, CorruptCompressedSliceFailsNamingItAndLeavesNothing) {
    DcmRLEEncoderRegistration::registerCodecs();
    TempDir in, out;
    write_stack(in.path(), 3);
    // An RLE slice whose fragment is damaged after the header: the scan cannot know, the
    // decode fails mid-way through the import
    Slice s;
    s.z = 3;
    s.syntax = EXS_RLELossless;
    planecast::dicom::test::write_slice(in.path() / "rle.dcm", s);
    {
        // The last pixel item holds the RLE header: claim 15 segments with offsets past the end
        std::fstream f(in.path() / "rle.dcm", std::ios::in | std::ios::out | std::ios::binary);
        std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
        const auto item = bytes.rfind(std::string("\xFE\xFF\x00\xE0", 4));
        ASSERT_NE(item, std::string::npos);
        f.seekp(static_cast<std::streamoff>(item + 8));
        const char header[8] = {15, 0, 0, 0, 0x7f, 0x7f, 0x7f, 0x7f};
        f.write(header, 8);
    }
    const Outcome r = run(cmd({kImport, q(in.path()), "--out", q(out.path() / "v.nii.gz")}));
    EXPECT_EQ(r.code, 4) << r.out;  // BadDicom
    EXPECT_NE(r.out.find("rle.dcm"), std::string::npos) << r.out;
    EXPECT_EQ(entries(out.path()), 0u) << "a failed run leaves no file";
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
}

TEST(ImportApp, UnwritableTargetLeavesNothing) {
    TempDir in, out;
    write_stack(in.path(), 2);
    Outcome r =
        run(cmd({kImport, q(in.path()), "--out", q(out.path() / "missing-dir" / "v.nrrd")}));
    EXPECT_EQ(r.code, 6) << r.out;  // Errc::WriteFailed
    EXPECT_EQ(entries(out.path()), 0u);
    // A writer failure after the sidecar was prepared: an unknown extension
    r = run(cmd({kImport, q(in.path()), "--out", q(out.path() / "v.xyz"), "--sidecar",
                 q(out.path() / "v.json")}));
    EXPECT_NE(r.code, 0) << r.out;
    EXPECT_EQ(entries(out.path()), 0u) << "sidecar temp removed when the volume fails";
}

TEST(ImportApp, BadFolderAndUsageErrorsUseDocumentedCodes) {
    TempDir in, out;
    Outcome r = run(cmd({kImport, "/nonexistent/x", "--out", q(out.path() / "v.nrrd")}));
    EXPECT_EQ(r.code, 3) << r.out;  // InputMissing
    EXPECT_NE(r.out.find("/nonexistent/x"), std::string::npos);
    std::ofstream(in.path() / "junk.dcm") << "not dicom at all";
    r = run(cmd({kImport, q(in.path()), "--out", q(out.path() / "v.nrrd")}));
    EXPECT_EQ(r.code, 4) << r.out;  // BadDicom, naming the file
    EXPECT_NE(r.out.find("junk.dcm"), std::string::npos) << r.out;
    r = run(cmd({kScan, "--json", q(in.path())}));
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("junk.dcm"), std::string::npos) << r.out;
    r = run(cmd({kImport, "--bogus"}));
    EXPECT_EQ(r.code, 2) << r.out;  // Usage
    EXPECT_EQ(entries(out.path()), 0u);
}

}  // namespace
