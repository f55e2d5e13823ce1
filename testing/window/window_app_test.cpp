// SPDX-License-Identifier: Apache-2.0 — testing/window/window_app_test.cpp: planecast-window end
// to end on a generated volume: outputs, and issue 5 acceptance 4 (bad input → one clear line,
// non-zero exit, no output file).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include <planecast/core/process.hpp>
#include <planecast/core/volume.hpp>
#include <planecast/imageio/image.hpp>
#include <planecast/volume/volume_io.hpp>

namespace fs = std::filesystem;
namespace pc = planecast::core;

namespace {

const fs::path kApp = fs::path(PLANECAST_BINARY_DIR) / "bin" / "planecast-window";

// 'PATH' for the shell, built by append (GCC 12 warns falsely on "'" + std::string).
std::string q(const fs::path& p) {
    std::string s(1, '\'');
    s.append(p.string()).append(1, '\'');
    return s;
}

struct Result {
    int code;
    std::string err, out;
};

class WindowApp : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        s_dir = fs::temp_directory_path() /
                (std::string("planecast_window_app_") + std::to_string(::getpid()));
        fs::create_directories(s_dir);
        // 40 × 30 × 12 voxels, 0.5 × 0.5 × 2 mm, HU = 10·i - 200 (so windows show a ramp)
        pc::Geometry g;
        g.extent = {40, 30, 12};
        g.spacing = {0.5, 0.5, 2.0};
        auto v = pc::Volume::make_int16(g);
        for (std::int64_t k = 0; k < 12; ++k)
            for (std::int64_t j = 0; j < 30; ++j)
                for (std::int64_t i = 0; i < 40; ++i) v.set(i, j, k, 10.0 * i - 200.0);
        planecast::volume::write_volume(s_dir / "v.nrrd", v);
    }
    static void TearDownTestSuite() { fs::remove_all(s_dir); }

    static Result run(const std::string& args) {
        const fs::path err = s_dir / "stderr.txt", out = s_dir / "stdout.txt";
        // `args` is shell text the tests compose: sh -c through the one process runner
        planecast::core::ProcessSpec spec;
        spec.argv = {"sh", "-c", std::string("exec \"$0\" ").append(args), kApp.string()};
        spec.stdout_file = out;
        spec.stderr_to_stdout = false;
        spec.stderr_file = err;
        const planecast::core::ProcessResult rc = planecast::core::run_process(spec);
        const auto slurp = [](const fs::path& p) {
            std::ifstream f(p);
            std::stringstream s;
            s << f.rdbuf();
            return s.str();
        };
        return {rc.signal == 0 ? rc.exit_code : -1, slurp(err), slurp(out)};
    }
    static std::string vol() { return q(s_dir / "v.nrrd"); }
    static std::string png(const char* name) { return q(s_dir / name); }

    // One line on stderr containing `needle`, a non-zero exit and no output image.
    static void expect_clear_failure(const std::string& args, const std::string& needle,
                                     const char* out_name = "bad.png") {
        const Result r = run(args);
        EXPECT_NE(r.code, 0) << args;
        EXPECT_NE(r.err.find(needle), std::string::npos) << args << "\nstderr: " << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_EQ(r.err.rfind("planecast-window: ", 0), 0u) << r.err;
        EXPECT_FALSE(fs::exists(s_dir / out_name));
    }
    static inline fs::path s_dir;
};

}  // namespace

TEST_F(WindowApp, WritesAxialCoronalAndMontageImagesWithSquarePixels) {
    ASSERT_EQ(run(vol() + " --out " + png("ax.png") + " --window 400,0").code, 0);
    const auto ax = planecast::imageio::read_image(s_dir / "ax.png");
    EXPECT_EQ(ax.width, 40);
    EXPECT_EQ(ax.height, 30);
    // HU = 10 i - 200 under W 400 L 0 (LINEAR): column 20 is HU 0 → ((0 + 0.5)/399 + 0.5)·255
    EXPECT_EQ(ax.u8[20], 127);
    EXPECT_EQ(ax.u8[0], 0);  // HU -200 is at the left border (-0.5 - 199.5)
    ASSERT_EQ(
        run(vol() + " --out " + png("cor.tif") + " --preset brain --view coronal --bits 16").code,
        0);
    const auto cor = planecast::imageio::read_image(s_dir / "cor.tif");
    EXPECT_EQ(cor.type, planecast::imageio::PixelType::U16);
    EXPECT_EQ(cor.width, 40);
    EXPECT_EQ(cor.height, 45);  // 11 · 2 mm / 0.5 mm + 1: not squashed to 12 rows
    ASSERT_EQ(run(vol() + " --out " + png("m.png") + " --preset bone --montage 5").code, 0);
    const auto m = planecast::imageio::read_image(s_dir / "m.png");
    EXPECT_EQ(m.width, 3 * 40);
    EXPECT_EQ(m.height, 2 * 30);
    ASSERT_EQ(run(vol() + " --out " + png("o.png") +
                  " --preset bone --view oblique:0.2,0,1 "
                  "--function linear-exact --slice 3")
                  .code,
              0);
}

TEST_F(WindowApp, ListsPresetsAndUserPresets) {
    const Result r = run("--list");
    EXPECT_EQ(r.code, 0);
    for (const char* name :
         {"brain", "subdural", "stroke", "temporal-bone", "bone", "head-soft-tissue", "lung",
          "mediastinum", "cardiac", "coronary-cta", "CT-Coronary-Arteries-3"})
        EXPECT_NE(r.out.find(name), std::string::npos) << name;
    {
        std::ofstream f(s_dir / "user.json");
        f << R"({"presets": [{"name": "my-brain", "width": 100, "level": 50}]})";
    }
    const Result u = run("--list --json --presets " + q(s_dir / "user.json"));
    EXPECT_EQ(u.code, 0);
    EXPECT_NE(u.out.find("\"my-brain\""), std::string::npos) << u.out;
    EXPECT_EQ(run(vol() + " --out " + png("u.png") + " --preset my-brain --presets '" +
                  (s_dir / "user.json").string() + "'")
                  .code,
              0);
}

TEST_F(WindowApp, UnknownPresetListsValidNames) {
    expect_clear_failure(vol() + " --out " + png("bad.png") + " --preset brian",
                         "unknown window preset \"brian\" (valid: brain, subdural");
}

TEST_F(WindowApp, NonPositiveWidthIsRefused) {
    expect_clear_failure(vol() + " --out " + png("bad.png") + " --window 0,40",
                         "--window 0,40: window width 0");
    expect_clear_failure(vol() + " --out " + png("bad.png") + " --window=-5,40", "window width -5");
    expect_clear_failure(vol() + " --out " + png("bad.png") + " --window 0.5,40",
                         "LINEAR needs W >= 1");
}

TEST_F(WindowApp, SliceOutsideTheVolumeIsRefused) {
    expect_clear_failure(vol() + " --out " + png("bad.png") + " --preset brain --slice 12",
                         "slice 12 is outside the volume");
    expect_clear_failure(
        vol() + " --out " + png("bad.png") + " --preset brain --view sagittal --slice 40",
        "slice 40 is outside the volume");
    expect_clear_failure(vol() + " --out " + png("bad.png") + " --preset brain --slice 500mm",
                         "mm is outside the volume");
}

TEST_F(WindowApp, PresetsFileWithMissingKeyIsNamed) {
    {
        std::ofstream f(s_dir / "broken.json");
        f << R"({"presets": [{"name": "x", "level": 40}]})";
    }
    expect_clear_failure(vol() + " --out " + png("bad.png") + " --preset brain --presets '" +
                             (s_dir / "broken.json").string() + "'",
                         "broken.json: presets[0]: missing key \"width\"");
}

TEST_F(WindowApp, OtherBadInputsFailWithOneLine) {
    expect_clear_failure(q(s_dir / "absent.nrrd") + " --out " + png("bad.png") + " --preset brain",
                         "absent.nrrd: no such file or folder");
    expect_clear_failure(vol() + " --out " + png("bad.png") + " --file-window",
                         "--file-window needs a DICOM series folder");
    expect_clear_failure(vol() + " --out " + png("bad.png"), "one of --preset, --window");
    expect_clear_failure(vol() + " --out " + png("bad.png") + " --preset brain --bits 12",
                         "--bits 12");
    expect_clear_failure(vol() + " --out " + png("bad.bmpx") + " --preset brain",
                         "unknown image extension", "bad.bmpx");
}
