// SPDX-License-Identifier: Apache-2.0 — testing/volume/file_chain_test.cpp: the documented two-step
// chain `planecast-import DIR --out stack.nrrd` then `planecast-resample stack.nrrd --out grid.nii`
// (run as processes) is exactly as right as the in-memory one on an uneven, tilted stack (issue 11
// point 1): the true slice positions travel in the NRRD/MHA file and the sidecar; NIfTI refuses.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <planecast/dicom/series.hpp>
#include <planecast/dicom/write.hpp>
#include <planecast/phantom/scene.hpp>
#include <planecast/testing/dicom_series.hpp>
#include <planecast/testing/process.hpp>
#include <planecast/volume/resample.hpp>
#include <planecast/volume/source.hpp>
#include <planecast/volume/volume_io.hpp>

namespace fs = std::filesystem;
using planecast::core::Vec3;
namespace dicom = planecast::dicom;
namespace volume = planecast::volume;

namespace {

using namespace planecast::testing;  // run, q, cmd; import_largest, describe, truth_at

struct TempDir {
    fs::path path;
    explicit TempDir(const std::string& tag)
        : path(fs::temp_directory_path() /
               ("planecast_file_chain_" + tag + "_" + std::to_string(::getpid()))) {
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~TempDir() { fs::remove_all(path); }
};

// RMS over tissue (truth > −500 HU) of every `step`th voxel against the acquired slices.
double rms_against_slices(const AcquiredSlices& s, const planecast::core::Volume& v, int step,
                          std::int64_t& count) {
    const TruthStats t = against_truth(s, v, step);
    count = t.count;
    return t.rms;
}

double max_difference(const planecast::core::Volume& a, const planecast::core::Volume& b) {
    if (a.geometry().extent != b.geometry().extent) return 1e30;
    double worst = 0.0;
    const auto& e = a.geometry().extent;
    for (std::int64_t k = 0; k < e[2]; ++k)
        for (std::int64_t j = 0; j < e[1]; ++j)
            for (std::int64_t i = 0; i < e[0]; ++i)
                worst = std::max(worst, std::abs(a.at(i, j, k) - b.at(i, j, k)));
    return worst;
}

// import → FILE (ext) → resample → grid.nii, as processes; the grid against the slices and
// against the in-memory chain (volume::resample of the imported stack with its positions).
void expect_chain_right(const fs::path& dicom_dir, const std::string& ext, const char* label,
                        int step) {
    TempDir tmp(std::string(label) + "_" + ext.substr(1));
    const fs::path stack = tmp.path / ("stack" + ext), grid = tmp.path / "grid.nii";
    const Outcome imp = run(cmd({PLANECAST_IMPORT_EXE, q(dicom_dir), "--out", q(stack)}));
    ASSERT_EQ(imp.code, 0) << imp.out;
    const Outcome res =
        run(cmd({PLANECAST_RESAMPLE_EXE, q(stack), "--out", q(grid), "--threads 2"}));
    ASSERT_EQ(res.code, 0) << res.out;

    const Imported im = import_largest(dicom_dir);
    const auto slices = describe(im);
    const auto from_file = volume::read_volume(grid);
    volume::ResampleOptions o;
    o.threads = 2;
    const auto in_memory = volume::resample(
        volume::stack_from_positions(im.series.volume, im.series.slice_positions), o);
    volume::Stack even;  // what the chain did before: the file's grid taken as evenly spaced
    even.volume = im.series.volume;
    const auto evenly = volume::resample(even, o);

    std::int64_t n_file = 0, n_mem = 0, n_even = 0;
    const double rms_file = rms_against_slices(slices, from_file, step, n_file);
    const double rms_mem = rms_against_slices(slices, in_memory.volume, step, n_mem);
    const double rms_even = rms_against_slices(slices, evenly.volume, step, n_even);
    const double diff = max_difference(from_file, in_memory.volume);
    std::printf(
        "[ chain    ] %s via %s: import->file->resample vs acquired slices rms %.3f HU (%lld "
        "voxels); in-memory rms %.3f HU; max |file - in-memory| %.3f HU; stack taken as even "
        "rms %.3f HU\n",
        label, ext.c_str(), rms_file, (long long)n_file, rms_mem, diff, rms_even);
    EXPECT_GT(n_file, 2000);
    EXPECT_LE(rms_file, 2.0);
    EXPECT_LE(diff, 0.5);  // int16 output: the same voxels as in memory
}

planecast::phantom::Scene scene(const char* name) {
    return planecast::phantom::read_scene(fs::path(PLANECAST_SOURCE_DIR) / "data-synthetic" /
                                          "scenes" / (std::string(name) + ".json"));
}

}  // namespace

TEST(FileChain, TiltedUnevenPhantomThroughNrrdAndMhaEqualsTheInMemoryChain) {
    TempDir study("study");
    dicom::write_study(scene("tilt-irregular"), study.path);
    expect_chain_right(study.path, ".nrrd", "tilt-irregular", 1);
    expect_chain_right(study.path, ".mha", "tilt-irregular", 1);
}

TEST(FileChain, SidecarCarriesEverySlicePositionAndResampleTakesIt) {
    TempDir study("sidecar");
    fs::create_directories(study.path / "dicom");
    dicom::write_study(scene("tilt-irregular"), study.path / "dicom");
    const fs::path stack = study.path / "stack.nrrd", side = study.path / "stack.json";
    ASSERT_EQ(run(cmd({PLANECAST_IMPORT_EXE, q(study.path / "dicom"), "--out", q(stack)})).code, 0);
    const auto j = nlohmann::json::parse(std::ifstream(side));
    const auto im = import_largest(study.path / "dicom");
    ASSERT_EQ(j.at("slice_positions_lps_mm").size(), im.info.slices.size());
    for (std::size_t k = 0; k < im.info.slices.size(); ++k)
        EXPECT_NEAR(j["slice_positions_lps_mm"][k][2].get<double>(), im.info.slices[k].position.z,
                    1e-9);
    // The file's own offsets equal those the sidecar's positions give
    const auto file = volume::read_volume_file(stack);
    const auto from_side =
        volume::slice_offsets_from_positions(file.volume.geometry(), im.series.slice_positions);
    ASSERT_EQ(file.slice_offsets_mm.size(), from_side.size());
    for (std::size_t k = 0; k < from_side.size(); ++k)
        EXPECT_NEAR(file.slice_offsets_mm[k], from_side[k], 1e-9);
    // --slice-offsets SIDECAR gives the same grid as the file's own field
    const Outcome a = run(
        cmd({PLANECAST_RESAMPLE_EXE, q(stack), "--out", q(study.path / "a.nii"), "--threads 2"}));
    const Outcome b = run(cmd({PLANECAST_RESAMPLE_EXE, q(stack), "--out", q(study.path / "b.nii"),
                               "--threads 2 --slice-offsets", q(side)}));
    ASSERT_EQ(a.code, 0) << a.out;
    ASSERT_EQ(b.code, 0) << b.out;
    EXPECT_EQ(max_difference(volume::read_volume(study.path / "a.nii"),
                             volume::read_volume(study.path / "b.nii")),
              0.0);
}

TEST(FileChain, NiftiImportOfAnUnevenStackIsRefusedWithOneLine) {
    TempDir study("nifti");
    fs::create_directories(study.path / "dicom");
    dicom::write_study(scene("tilt-irregular"), study.path / "dicom");
    const fs::path out = study.path / "stack.nii";
    const Outcome r = run(cmd({PLANECAST_IMPORT_EXE, q(study.path / "dicom"), "--out", q(out)}));
    std::printf("[ chain    ] --out stack.nii: exit %d: %s", r.code, r.out.c_str());
    EXPECT_EQ(r.code, 5);  // Unsupported
    EXPECT_NE(r.out.find("stack.nii: NIfTI cannot keep an unevenly spaced stack"),
              std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find(".nrrd or .mha"), std::string::npos) << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    EXPECT_FALSE(fs::exists(out));
    EXPECT_FALSE(fs::exists(study.path / "stack.json"));
    // An evenly spaced stack still imports to NIfTI
    TempDir even("nifti_even");
    fs::create_directories(even.path / "dicom");
    dicom::write_study(scene("head-small"), even.path / "dicom");
    const Outcome ok = run(
        cmd({PLANECAST_IMPORT_EXE, q(even.path / "dicom"), "--out", q(even.path / "even.nii")}));
    EXPECT_EQ(ok.code, 0) << ok.out;
    EXPECT_TRUE(fs::exists(even.path / "even.nii"));
}

TEST(FileChain, RealSeriesThroughTheFile) {
    for (const char* name :
         {"ct_philips_head_tilt_minus18p5", "ct_tcia_pancreas_reversed_missing_slice"}) {
        const fs::path dir = fs::path(PLANECAST_SHARED_DIR) / "dicom" / name;
        if (!fs::exists(dir)) {
            std::printf("[ chain    ] %s not present, skipped\n", name);
            continue;
        }
        expect_chain_right(dir, ".nrrd", name, 3);
    }
}

// Issue 13, point 1: the one volume source. A real irregular series (the pancreas CT, slices
// reversed, one missing) imported to a file + sidecar by planecast-import, then gridded from the
// file with the sidecar's positions (volume::grid_stack, the step load_volume_source runs), is
// voxel for voxel the volume load_volume_source makes straight from the DICOM folder; the file's
// grid taken as even (the positions dropped) is not.
TEST(FileChain, SidecarPositionsGridTheImportedFileAsTheFolderIsGridded) {
    const fs::path dir =
        fs::path(PLANECAST_SHARED_DIR) / "dicom" / "ct_tcia_pancreas_reversed_missing_slice";
    if (!fs::exists(dir)) GTEST_SKIP() << dir << " not present";
    TempDir tmp("source");
    const fs::path stack = tmp.path / "stack.mha", side = tmp.path / "stack.json";
    const Outcome imp = run(cmd({PLANECAST_IMPORT_EXE, q(dir), "--out", q(stack)}));
    ASSERT_EQ(imp.code, 0) << imp.out;

    volume::SourceOptions so;
    so.threads = 2;
    const volume::VolumeSource direct = volume::load_volume_source(dir, so);
    ASSERT_TRUE(direct.provenance.dicom);
    ASSERT_TRUE(direct.provenance.resample.has_value());
    EXPECT_TRUE(direct.provenance.resample->irregular);
    EXPECT_EQ(direct.provenance.resample->gaps.size(), 1u);

    const auto j = nlohmann::json::parse(std::ifstream(side));
    std::vector<Vec3> positions;
    for (const auto& p : j.at("slice_positions_lps_mm"))
        positions.push_back({p[0].get<double>(), p[1].get<double>(), p[2].get<double>()});
    ASSERT_EQ(positions, direct.provenance.slice_positions);
    bool resampled = false;
    const auto from_file = volume::grid_stack(volume::read_volume(stack), positions, so, resampled);
    EXPECT_TRUE(resampled);
    const auto& a = from_file.volume.geometry();
    const auto& b = direct.volume.geometry();
    ASSERT_EQ(a.extent, b.extent);
    EXPECT_EQ(a.spacing, b.spacing);
    EXPECT_EQ(a.origin, b.origin);
    const double diff = max_difference(from_file.volume, direct.volume);
    const auto even = volume::grid_stack(volume::read_volume(stack), {}, so, resampled);
    const double even_diff = max_difference(even.volume, direct.volume);
    const auto& e = even.volume.geometry().extent;
    const bool same_grid = e == b.extent;
    std::printf(
        "[ source   ] %s: %lldx%lldx%lld; file + sidecar vs folder max |diff| %.3f HU; file taken "
        "as even: %lldx%lldx%lld%s\n",
        dir.filename().c_str(), (long long)b.extent[0], (long long)b.extent[1],
        (long long)b.extent[2], diff, (long long)e[0], (long long)e[1], (long long)e[2],
        same_grid ? (", max |diff| " + std::to_string(even_diff) + " HU").c_str()
                  : ", another grid than the folder's");
    EXPECT_EQ(diff, 0.0);
    EXPECT_GT(even_diff, 100.0);  // the positions matter: without them the slices land elsewhere
}
