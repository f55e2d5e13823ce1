// SPDX-License-Identifier: Apache-2.0 — testing/dicom/corrupt_findings_test.cpp: regression tests
// for what the corrupt-data corpus (corrupt_corpus_test.cpp, docs/reliability.md) found, each
// named after its finding.
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "synthetic_fixture.hpp"
#include <gtest/gtest.h>
#include <sys/wait.h>

namespace {

namespace fs = std::filesystem;
using planecast::dicom::test::cat;
using planecast::dicom::test::Slice;
using planecast::dicom::test::TempDir;

struct Outcome {
    int code = -1;
    std::string err;
};

Outcome run(const std::string& command, const fs::path& err_file) {
    Outcome r;
    const std::string full = cat(command, " >/dev/null 2>'", err_file.string(), "'");
    const int st = std::system(full.c_str());
    r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    std::ifstream f(err_file);
    r.err.assign(std::istreambuf_iterator<char>(f), {});
    return r;
}

std::string q(const fs::path& p) { return cat("'", p.string(), "'"); }

void write_stack(const fs::path& dir, int n) {
    for (int k = 0; k < n; ++k) {
        Slice s;
        s.z = k;
        planecast::dicom::test::write_slice(dir / cat("s", std::to_string(k), ".dcm"), s);
    }
}

void truncate_file(const fs::path& p, std::size_t size) {
    std::ifstream in(p, std::ios::binary);
    std::vector<char> b(std::istreambuf_iterator<char>(in), {});
    in.close();
    b.resize(std::min(b.size(), size));
    std::ofstream(p, std::ios::binary | std::ios::trunc)
        .write(b.data(), static_cast<std::streamsize>(b.size()));
}

// Finding: a file truncated inside its header (its series UID unreadable) was dropped from the
// folder without a word, and the rest imported with exit 0 and an empty stderr.
TEST(CorruptCorpusFindings, ImportNamesAnUnreadableFileItSkipped) {
    TempDir in, out;
    write_stack(in.path(), 4);
    truncate_file(in.path() / "s3.dcm", 200);
    const Outcome r =
        run(cat(PLANECAST_IMPORT_EXE, " ", q(in.path()), " --out ", q(out.path() / "v.nrrd")),
            out.path() / "err.txt");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("planecast-import: warning: unreadable_file_skipped: "), std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("s3.dcm"), std::string::npos) << r.err;
}

// The same with many unreadable files: one grouped line with the count naming the first; the
// sidecar lists every one.
TEST(CorruptCorpusFindings, ImportGroupsManyUnreadableFilesInOneLine) {
    TempDir in, out;
    write_stack(in.path(), 3);
    for (int k = 0; k < 7; ++k)
        std::ofstream(in.path() / cat("junk", std::to_string(k), ".dcm")) << "not dicom " << k;
    const Outcome r =
        run(cat(PLANECAST_IMPORT_EXE, " ", q(in.path()), " --out ", q(out.path() / "v.nrrd")),
            out.path() / "err.txt");
    ASSERT_EQ(r.code, 0) << r.err;
    std::size_t lines = 0;
    for (std::size_t at = 0; (at = r.err.find("unreadable_file_skipped", at)) != std::string::npos;
         ++at)
        ++lines;
    EXPECT_EQ(lines, 1u) << r.err;
    EXPECT_NE(r.err.find("unreadable_file_skipped: 7 times"), std::string::npos) << r.err;
    std::ifstream side(out.path() / "v.json");
    const std::string sidecar(std::istreambuf_iterator<char>(side), {});
    for (int k = 0; k < 7; ++k)
        EXPECT_NE(sidecar.find(cat("junk", std::to_string(k), ".dcm")), std::string::npos)
            << sidecar;
}

}  // namespace

// Finding: an encapsulated (JPEG 2000) slice whose header declares a 40000 x 40000 frame passed
// every check (1.6e9 voxels is under kMaxVoxels) and the import died allocating the grid with a
// bare "out of memory", naming no file. Now: LimitExceeded (exit 8) naming the file.
TEST(CorruptCorpusFindings, ImportRefusesAGridTooLargeForMemoryNamingTheFile) {
    const fs::path src =
        fs::path(PLANECAST_SHARED_DIR) / "dicom" / "mr_siemens_t1_sag_j2k_fragmented";
    if (!fs::is_directory(src)) GTEST_SKIP() << "no shared data at " << src;
#ifdef __SANITIZE_ADDRESS__
    GTEST_SKIP() << "ASan reserves terabytes of shadow memory: no address-space limit under it";
#endif
    TempDir in, out;
    fs::path victim;
    for (const auto& e : fs::directory_iterator(src))
        if (e.path().extension() == ".dcm" && (victim.empty() || e.path() < victim))
            victim = e.path();
    ASSERT_FALSE(victim.empty());
    const fs::path f = in.path() / "big.dcm";
    fs::copy_file(victim, f);
    const Outcome edit =
        run(cat("dcmodify -nb -m '(0028,0010)=40000' -m '(0028,0011)=40000' ", q(f)),
            out.path() / "edit.txt");
    ASSERT_EQ(edit.code, 0) << edit.err;
    // 2 GB of address space: the 3.2 GB int16 grid cannot be allocated (as on a small machine)
    const Outcome r = run(cat("ulimit -v 2000000; ", PLANECAST_IMPORT_EXE, " ", q(in.path()),
                              " --out ", q(out.path() / "v.nrrd")),
                          out.path() / "err.txt");
    EXPECT_EQ(r.code, 8) << r.err;
    EXPECT_NE(r.err.find("big.dcm"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("cannot be allocated"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out.path() / "v.nrrd"));
}

namespace {

// The offset of the last PixelData tag (7FE0,0010), little endian, in a file; npos if none.
std::size_t pixel_data_tag(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    const std::string b(std::istreambuf_iterator<char>(in), {});
    return b.rfind(std::string("\xe0\x7f\x10\x00", 4));
}

// Finding (corrupt corpus, "known open" until now): a slice cut inside its PixelData element
// header (implicit VR: at the element's start) read as a valid object without PixelData, was
// skipped as a "non-image" and the rest imported with exit 0, naming nothing. Now it is a bad slice
// of its series: the import is refused naming the file (issue 18's rule for every bad slice).
TEST(CorruptCorpusFindings, ImportRefusesASliceCutInsideItsPixelDataHeaderNamingIt) {
    TempDir in, out;
    write_stack(in.path(), 4);
    const fs::path victim = in.path() / "s2.dcm";
    const std::size_t tag = pixel_data_tag(victim);
    ASSERT_NE(tag, std::string::npos);
    // Cut where the element starts: 8 bytes before the value of an implicit-VR PixelData, the
    // corpus' "_trunc_in_pixel_element_header" case (tag + 4 already fails as a short stream)
    truncate_file(victim, tag);
    const Outcome r =
        run(cat(PLANECAST_IMPORT_EXE, " ", q(in.path()), " --out ", q(out.path() / "v.nrrd")),
            out.path() / "err.txt");
    EXPECT_EQ(r.code, 4) << r.err;  // BadDicom
    EXPECT_NE(r.err.find("s2.dcm: image without PixelData"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out.path() / "v.nrrd"));
}

// The import result (its sidecar and its warnings) names every unreadable file it skipped,
// grouped in one line per kind on stderr (dicom::warning_lines), not only the app's stderr.
TEST(CorruptCorpusFindings, ImportResultCarriesTheUnreadableFilesItSkipped) {
    TempDir in, out;
    write_stack(in.path(), 3);
    for (int k = 0; k < 2; ++k)
        std::ofstream(in.path() / cat("junk", std::to_string(k), ".dcm")) << "not dicom " << k;
    const Outcome r =
        run(cat(PLANECAST_IMPORT_EXE, " ", q(in.path()), " --out ", q(out.path() / "v.nrrd")),
            out.path() / "err.txt");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("planecast-import: warning: unreadable_file_skipped: 2 times"),
              std::string::npos)
        << r.err;
    std::ifstream f(out.path() / "v.json");
    const std::string sidecar(std::istreambuf_iterator<char>(f), {});
    for (const char* name : {"junk0.dcm", "junk1.dcm"}) {
        const std::size_t at = sidecar.find(name);
        ASSERT_NE(at, std::string::npos) << sidecar;
        EXPECT_NE(sidecar.rfind("unreadable_file_skipped", at), std::string::npos) << sidecar;
    }
}

}  // namespace
