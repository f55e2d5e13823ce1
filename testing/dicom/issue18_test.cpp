// SPDX-License-Identifier: Apache-2.0 — testing/dicom/issue18_test.cpp: issue 18 regressions for
// planecast-scan / planecast-import run as processes: outputs never overwrite inputs or each
// other, symlink loops, outputs of one run together or not at all, long names.
#include <cstdio>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>

#include "dicom_apps.hpp"
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include <planecast/imageio/image.hpp>

namespace {

namespace fs = std::filesystem;
using namespace planecast::dicom::test;  // Slice, TempDir, write_stack, entries, kImport
using namespace planecast::testing;      // run, q, cmd, bytes_of

const std::string kWindow = std::string(PLANECAST_BINARY_DIR) + "/bin/planecast-window";

TEST(Issue18, P01_ImportNeverOverwritesItsInputsOrOneOutputWithAnother) {
    TempDir in, out;
    write_stack(in.path(), 3);
    // A DICOM slice that happens to be named like a volume: one of the inputs
    Slice s;
    s.z = 3;
    planecast::dicom::test::write_slice(in.path() / "slice.nrrd", s);
    const std::string s0 = bytes_of(in.path() / "s0.dcm"), s3 = bytes_of(in.path() / "slice.nrrd");
    fs::create_symlink(in.path() / "s1.dcm", out.path() / "link.json");

    Outcome r = run(cmd({kImport, q(in.path()), "--out", q(out.path() / "v.nrrd"), "--sidecar",
                         q(in.path() / "s0.dcm")}));
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find("s0.dcm"), std::string::npos) << r.out;
    r = run(cmd({kImport, q(in.path()), "--out", q(in.path() / "slice.nrrd")}));
    EXPECT_EQ(r.code, 2) << r.out;
    r = run(cmd({kImport, q(in.path()), "--out", q(out.path() / "v.nrrd"), "--sidecar",
                 q(out.path() / "link.json")}));
    EXPECT_EQ(r.code, 2) << r.out << " (a symlink to an input)";
    r = run(cmd({kImport, q(in.path()), "--out", q(out.path() / "x.nrrd"), "--sidecar",
                 q(out.path() / "x.nrrd")}));
    EXPECT_EQ(r.code, 2) << r.out << " (--sidecar X --out X)";
    EXPECT_EQ(bytes_of(in.path() / "s0.dcm"), s0);
    EXPECT_EQ(bytes_of(in.path() / "slice.nrrd"), s3);
    EXPECT_EQ(entries(in.path()), 4u);
    EXPECT_EQ(entries(out.path()), 1u) << "only the symlink";
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
}

TEST(Issue18, P02_ScanVisitsEachFolderOnceThroughSymlinkLoops) {
    TempDir root;
    const fs::path a = write_symlink_loop_stack(root.path());
    // Bounded in time by `timeout`: the old walk did not end (2^32 paths)
    const Outcome r = run(cmd({"timeout", "60", kScan, "--json", q(a)}));
    ASSERT_EQ(r.code, 0) << r.out.substr(0, 2000);
    const auto j = nlohmann::json::parse(r.out.substr(r.out.find('{')));
    EXPECT_EQ(j.at("files_seen").get<int>(), 4) << r.out.substr(0, 2000);
    EXPECT_EQ(r.out.find("duplicate"), std::string::npos) << r.out.substr(0, 2000);
}

TEST(Issue18, P03_ImportFailedSidecarLeavesNoVolume) {
    TempDir in, out;
    write_stack(in.path(), 3);
    fs::create_directories(out.path() / "side");
    Outcome r = run(cmd({kImport, q(in.path()), "--out", q(out.path() / "v.nrrd"), "--sidecar",
                         q(out.path() / "side")}));
    EXPECT_EQ(r.code, 6) << r.out;
    EXPECT_FALSE(fs::exists(out.path() / "v.nrrd")) << "volume left behind";
    // The default sidecar name (v.json) is a folder
    fs::create_directories(out.path() / "w.json");
    r = run(cmd({kImport, q(in.path()), "--out", q(out.path() / "w.nrrd")}));
    EXPECT_EQ(r.code, 6) << r.out;
    EXPECT_FALSE(fs::exists(out.path() / "w.nrrd")) << "volume left behind";
    EXPECT_EQ(entries(out.path()), 2u) << "no temporary left";
}

TEST(Issue18, P05_ImportWritesLegalLongFileNames) {
    TempDir in, out;
    write_stack(in.path(), 2);
    for (std::size_t len : {std::size_t(240), std::size_t(255)}) {
        const std::string name = std::string(len - 5, 'v') + ".nrrd";
        const std::string side = std::string(len - 5, 's') + ".json";
        const Outcome r = run(cmd({kImport, q(in.path()), "--out", q(out.path() / name),
                                   "--sidecar", q(out.path() / side)}));
        EXPECT_EQ(r.code, 0) << r.out;
        EXPECT_TRUE(fs::exists(out.path() / name)) << len;
        EXPECT_TRUE(fs::exists(out.path() / side)) << len;
    }
    EXPECT_EQ(entries(out.path()), 4u);
}

TEST(Issue18, P06_WindowUsesTrueSlicePositionsOfAnIrregularSeries) {
    TempDir in, out;
    // Reversed file order, slice at z = 4 mm missing: true positions 0 1 2 3 5 6 7 mm
    for (int z : {7, 6, 5, 3, 2, 1, 0}) {
        Slice s;
        s.z = z;
        planecast::dicom::test::write_slice(
            in.path() / planecast::dicom::test::cat("f", std::to_string(7 - z), ".dcm"), s);
    }
    // The real top slice at 7 mm is inside the volume and is the slice at z = 7
    const fs::path png = out.path() / "top.png";
    const Outcome r =
        run(cmd({kWindow, q(in.path()), "--out", q(png), "--window", "2000,0", "--slice", "7mm"}));
    ASSERT_EQ(r.code, 0) << r.out;
    const auto im = planecast::imageio::read_image(png);
    std::string label;
    for (const auto& [k, v] : im.metadata)
        if (k == "planecast:window") label = v;
    EXPECT_NE(label.find("(7.000000 mm)"), std::string::npos) << label;
    // Pixel (0, 0) is voxel (0, 0) of that slice: HU = 100·7 + 1000 − 1024 = 676
    const double want = (676.0 + 1000.0) / 2000.0 * 255.0;
    EXPECT_NEAR(double(im.u8.at(0)), want, 1.0) << label;
    // Coronal: the row at z = 4 mm lies halfway between the slices at 3 and 5 mm
    const fs::path cor = out.path() / "cor.png";
    ASSERT_EQ(run(cmd({kWindow, q(in.path()), "--out", q(cor), "--window", "2000,0", "--view",
                       "coronal", "--slice", "-20mm"}))
                  .code,
              0);
    const auto c = planecast::imageio::read_image(cor);
    // Rows run down from the top slice (z = 7 mm) at the label's pixel size; HU is linear in
    // z, so each row at its true height matches 100·z − 24 (a regular grid stops at 6 mm)
    std::string clabel;
    for (const auto& [k, v] : c.metadata)
        if (k == "planecast:window") clabel = v;
    const auto at = clabel.find("pixel=");
    ASSERT_NE(at, std::string::npos) << clabel;
    const double pixel = std::stod(clabel.substr(at + 6));
    ASSERT_GT(c.height, 1);
    auto grey = [](double hu) { return (hu + 1000.0) / 2000.0 * 255.0; };
    for (int row = 0; row < c.height; ++row) {
        const double z = 7.0 - row * pixel;
        if (z < 0.0) break;
        EXPECT_NEAR(double(c.u8.at(std::size_t(row) * std::size_t(c.width))),
                    grey(100.0 * z - 24.0), 1.0)
            << "row " << row << " (z = " << z << " mm) " << clabel;
    }
}

}  // namespace
