// SPDX-License-Identifier: Apache-2.0 — testing/bench/bench_app_test.cpp: planecast-bench on a
// 32³ head phantom at 64² pixels: CSV/JSON content, cache hits, resume, bad input, plots.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <planecast/bench/sweep.hpp>
#include <planecast/core/process.hpp>
#include <planecast/dicom/write.hpp>
#include <planecast/phantom/phantom.hpp>
#include <planecast/phantom/scene.hpp>
#include <planecast/testing/scene_files.hpp>
#include <planecast/volume/source.hpp>
#include <planecast/volume/volume_io.hpp>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// A 32 × 32 × 16 head phantom study (7 mm pixels, 14 mm slices) in `dir`
void write_tiny_study(const fs::path& dir) {
    const auto ph = planecast::phantom::parse_scene(
        R"({"phantom": "head", "geometry": {"extent": [32, 32, 16], "spacing": [7, 7, 14]},
            "storage": {"rescale_intercept": -1024}})",
        "tiny-head", "tiny-head");
    fs::create_directories(dir);
    planecast::dicom::write_study(ph, dir, 1);
}

class BenchApp : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        s_dir = fs::temp_directory_path() / ("pc-bench-app-" + std::to_string(::getpid()));
        fs::create_directories(s_dir);
        // A 32³ head phantom, 7 mm voxels, centred on the LPS origin like the phantom itself
        planecast::testing::write_head_scene(s_dir, 64);
    }
    static void TearDownTestSuite() { fs::remove_all(s_dir); }

    // Runs planecast-bench; returns its exit code, stderr in *err
    int run(const std::string& args, std::string* err = nullptr) const {
        const fs::path bin = fs::path(PLANECAST_BINARY_DIR) / "bin" / "planecast-bench";
        const fs::path e = s_dir / "stderr.txt";
        // `args` is shell text the tests compose: sh -c through the one process runner
        planecast::core::ProcessSpec spec;
        spec.argv = {"sh", "-c", "exec \"$0\" " + args, bin.string()};
        spec.stdout_file = s_dir / "stdout.txt";
        spec.stderr_to_stdout = false;
        spec.stderr_file = e;
        const planecast::core::ProcessResult rc = planecast::core::run_process(spec);
        if (err) *err = slurp(e);
        return rc.signal == 0 ? rc.exit_code : -1;
    }
    std::string base(const fs::path& out, int repeat = 1) const {
        return "--scene " + (s_dir / "scene.json").string() + " --out " + out.string() +
               " --samplers trilinear,plane --steps 4,2 --threads 1 --repeat " +
               std::to_string(repeat) + " --reference-divisor 4";
    }
    static void expect_one_line(const std::string& err, const std::string& needle) {
        EXPECT_NE(err.find(needle), std::string::npos) << err;
        EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    }
    static fs::path s_dir;
};
fs::path BenchApp::s_dir;

TEST_F(BenchApp, WritesCsvAndJsonForEveryPoint) {
    const fs::path out = s_dir / "o-content";
    ASSERT_EQ(run(base(out) + " --truth head --no-plots"), 0);
    // CSV: header plus one row per sampler × step, each naming its configuration
    std::istringstream csv(slurp(out / "results.csv"));
    std::vector<std::string> lines;
    for (std::string l; std::getline(csv, l);) lines.push_back(l);
    ASSERT_EQ(lines.size(), 5u);
    EXPECT_EQ(
        lines[0].rfind("scene,sampler,plane_family,plane_stride,step_mm,classification,threads", 0),
        0u);
    EXPECT_EQ(lines[1].rfind("scene,trilinear,-,1,4,post,1,1,", 0), 0u) << lines[1];
    EXPECT_EQ(lines[3].rfind("scene,plane,most,1,4,post,1,1,", 0), 0u) << lines[3];
    const json j = json::parse(slurp(out / "results.json"));
    EXPECT_TRUE(j.at("complete").get<bool>());
    ASSERT_EQ(j.at("points").size(), 4u);
    EXPECT_DOUBLE_EQ(j.at("reference").at("step_mm").get<double>(), 0.5);
    EXPECT_DOUBLE_EQ(j.at("reference").at("check_step_mm").get<double>(), 0.25);
    for (const json& p : j.at("points")) {
        EXPECT_GT(p.at("samples").get<long long>(), 0);
        EXPECT_GT(p.at("seconds").at("median").get<double>(), 0.0);
        EXPECT_GE(p.at("seconds").at("max").get<double>(), p.at("seconds").at("min").get<double>());
        EXPECT_GT(p.at("error").at("rmse").get<double>(), 0.0);
        EXPECT_LE(p.at("error").at("ssim_luma").get<double>(), 1.0);
        EXPECT_TRUE(p.contains("error_vs_truth"));
    }
    // A finer trilinear step is closer to the reference
    EXPECT_LT(j["points"][1]["error"]["rmse"].get<double>(),
              j["points"][0]["error"]["rmse"].get<double>());
    EXPECT_EQ(j.at("truth").at("phantom"), "head");
    // The truth is not the scan grid: refined 2x (63³ here)
    EXPECT_EQ(j.at("truth").at("refine").get<int>(), 2);
    EXPECT_EQ(j.at("truth").at("extent"), json::array({63, 63, 63}));
    EXPECT_TRUE(fs::exists(out / "images" / "reference.png"));
    // Equal-error tables: any classification against the reference, then against the truth
    ASSERT_EQ(j.at("equal_error_speedup").size(), 2u);
    EXPECT_EQ(j["equal_error_speedup"][0]["classification"], "any");
    EXPECT_EQ(j["equal_error_speedup"][0]["against"], "reference");
    EXPECT_EQ(j["equal_error_speedup"][1]["against"], "truth");
}

// Strides × knots: one point per stride and step setting, stride and step mode in every output;
// a configuration the renderer refuses is skipped with a note, not a failed sweep
TEST_F(BenchApp, SweepsPlaneStridesAndKnotsAndSkipsRefusedConfigurations) {
    const fs::path dir = s_dir / "mip";
    fs::create_directories(dir);
    std::ofstream(dir / "scene.json")
        << planecast::testing::scene_json("../vol.nrrd", 64, 64, R"(, "mode": "mip")");
    const std::string args =
        " --samplers trilinear,plane --steps 4,2,knots --plane-strides 1,2"
        " --threads 1 --repeat 1 --reference-divisor 4 --no-plots";
    const fs::path out = s_dir / "o-strides";
    std::string err;
    ASSERT_EQ(
        run("--scene " + (dir / "scene.json").string() + " --out " + out.string() + args, &err), 0)
        << err;
    const json j = json::parse(slurp(out / "results.json"));
    // trilinear 2 steps; plane 2 strides × (2 steps + knots)
    ASSERT_EQ(j.at("points").size(), 8u);
    std::vector<std::string> labels;
    for (const json& p : j.at("points"))
        labels.push_back(p.at("sampler").get<std::string>() + "/" +
                         std::to_string(p.at("plane_stride").get<int>()) + "/" +
                         (p.at("step_mm").is_string()
                              ? p.at("step_mm").get<std::string>()
                              : std::to_string(p.at("step_mm").get<int>())));
    EXPECT_EQ(labels, (std::vector<std::string>{"trilinear/1/4", "trilinear/1/2", "plane/1/4",
                                                "plane/1/2", "plane/1/knots", "plane/2/4",
                                                "plane/2/2", "plane/2/knots"}));
    // Stride 2 and knots are other images than stride 1 at a step
    EXPECT_NE(j["points"][2]["error"]["rmse"], j["points"][5]["error"]["rmse"]);
    EXPECT_TRUE(j.at("skipped").empty());
    const std::string csv = slurp(out / "results.csv");
    EXPECT_NE(csv.find("scene,plane,most,2,knots,post,1,"), std::string::npos) << csv;
    const std::string md = slurp(out / "results.md");
    EXPECT_NE(md.find("plane/most/s2/knots/post"), std::string::npos);

    // Composite: knots is refused by this renderer build or rendered; either way the sweep ends
    const fs::path out2 = s_dir / "o-strides-composite";
    ASSERT_EQ(
        run("--scene " + (s_dir / "scene.json").string() + " --out " + out2.string() + args, &err),
        0)
        << err;
    const json k = json::parse(slurp(out2 / "results.json"));
    const std::size_t knots_points = 8 - k.at("points").size();
    EXPECT_EQ(k.at("skipped").size(), knots_points);
    for (const json& n : k.at("skipped")) {
        EXPECT_NE(n.get<std::string>().find("knots"), std::string::npos) << n;
        EXPECT_NE(err.find("skipped " + n.get<std::string>()), std::string::npos) << err;
    }
}

// The cache key names the stride and the step mode: stride 2 is never served stride 1's point
TEST_F(BenchApp, CacheKeyIncludesStrideAndStepMode) {
    const fs::path out = s_dir / "o-cache-stride";
    const std::string common = "--scene " + (s_dir / "scene.json").string() + " --out " +
                               out.string() +
                               " --samplers plane --steps 4 --threads 1 --repeat 1"
                               " --reference-divisor 4 --no-plots";
    ASSERT_EQ(run(common + " --plane-strides 1"), 0);
    ASSERT_EQ(run(common + " --plane-strides 2"), 0);
    const json j = json::parse(slurp(out / "results.json"));
    EXPECT_EQ(j.at("points_computed").get<int>(), 1);
    EXPECT_EQ(j.at("points_from_cache").get<int>(), 0);
    ASSERT_EQ(run(common + " --plane-strides 1,2"), 0);
    const json both = json::parse(slurp(out / "results.json"));
    EXPECT_EQ(both.at("points_computed").get<int>(), 0);
    EXPECT_EQ(both.at("points_from_cache").get<int>(), 2);
    EXPECT_NE(both["points"][0]["key"], both["points"][1]["key"]);
}

TEST_F(BenchApp, RerunIsServedFromTheCache) {
    const fs::path out = s_dir / "o-cache";
    ASSERT_EQ(run(base(out) + " --no-plots"), 0);
    const json first = json::parse(slurp(out / "results.json"));
    EXPECT_EQ(first.at("points_computed").get<int>(), 4);
    ASSERT_EQ(run(base(out) + " --no-plots"), 0);
    const json again = json::parse(slurp(out / "results.json"));
    EXPECT_EQ(again.at("points_computed").get<int>(), 0);
    EXPECT_EQ(again.at("points_from_cache").get<int>(), 4);
    EXPECT_EQ(again["points"][2]["seconds"], first["points"][2]["seconds"]);
    // A changed parameter (repeat) is a different point
    ASSERT_EQ(run(base(out, 2) + " --no-plots"), 0);
    EXPECT_EQ(json::parse(slurp(out / "results.json")).at("points_computed").get<int>(), 4);
}

TEST_F(BenchApp, InterruptedSweepResumesWithoutRecomputing) {
    const fs::path out = s_dir / "o-resume";
    std::string err;
    EXPECT_EQ(run(base(out) + " --no-plots --max-points 1", &err), 75);
    EXPECT_NE(err.find("rerun to resume"), std::string::npos) << err;
    const json partial = json::parse(slurp(out / "results.json"));
    EXPECT_FALSE(partial.at("complete").get<bool>());
    EXPECT_EQ(partial.at("points").size(), 1u);
    ASSERT_EQ(run(base(out) + " --no-plots"), 0);
    const json done = json::parse(slurp(out / "results.json"));
    EXPECT_TRUE(done.at("complete").get<bool>());
    EXPECT_EQ(done.at("points_from_cache").get<int>(), 1);
    EXPECT_EQ(done.at("points_computed").get<int>(), 3);
    EXPECT_EQ(done["points"][0]["seconds"], partial["points"][0]["seconds"]);
}

TEST_F(BenchApp, BadInputGivesOneLineAndNonZeroExit) {
    const std::string scene = "--scene " + (s_dir / "scene.json").string();
    std::string err;
    EXPECT_EQ(run(scene + " --out " + (s_dir / "o-bad").string() + " --samplers ,", &err), 2);
    expect_one_line(err, "--samplers: the sampler set is empty");
    EXPECT_EQ(run(scene + " --out " + (s_dir / "o-bad").string() + " --steps 1,0", &err), 2);
    expect_one_line(err, "--steps: \"0\"");
    EXPECT_EQ(run(scene + " --out " + (s_dir / "o-bad").string() + " --steps -0.5", &err), 2);
    expect_one_line(err, "--steps");
    EXPECT_EQ(run(scene + " --out " + (s_dir / "o-bad").string() + " --samplers cubic", &err), 2);
    expect_one_line(err, "cubic");
    EXPECT_EQ(run(scene + " --out " + (s_dir / "o-bad").string() + " --plane-strides 1,0", &err),
              2);
    expect_one_line(err, "--plane-strides: \"0\"");
    EXPECT_EQ(run(scene + " --out " + (s_dir / "o-bad").string() + " --steps knots", &err), 2);
    expect_one_line(err, "--steps: \"knots\" alone");
    EXPECT_EQ(run(scene + " --out " + (s_dir / "o-bad").string() + " --classification nope", &err),
              2);
    expect_one_line(err, "--classification: unknown value \"nope\"");
    // An output folder below a regular file cannot be created
    std::ofstream(s_dir / "a-file") << "x";
    EXPECT_EQ(run(scene + " --out " + (s_dir / "a-file" / "out").string(), &err), 6);
    expect_one_line(err, "cannot create the output folder");
    EXPECT_EQ(
        run("--scene " + (s_dir / "nope.json").string() + " --out " + (s_dir / "o-bad").string(),
            &err),
        3);
    expect_one_line(err, "nope.json");
}

TEST_F(BenchApp, PlotsAreWrittenWhenGnuplotIsInstalled) {
    if (!planecast::core::find_executable("gnuplot"))
        GTEST_SKIP() << "gnuplot is not installed (Debian gnuplot-nox)";
    const fs::path out = s_dir / "o-plots";
    ASSERT_EQ(run(base(out) + " --heatmap-step 2"), 0);
    for (const char* f : {"error_vs_time-1t", "maxerr_vs_time-1t", "time_vs_step-1t",
                          "heat-trilinear-post-2", "heat-plane-most-post-2"})
        for (const char* ext : {".png", ".svg"}) {
            const fs::path p = out / "plots" / (std::string(f) + ext);
            ASSERT_TRUE(fs::exists(p)) << p;
            EXPECT_GT(fs::file_size(p), 1000u) << p;
        }
    EXPECT_EQ(slurp(out / "plots" / "error_vs_time-1t.png").substr(1, 3), "PNG");
}

// Issue 19, point 8: the failing step is the reference one; the message names --steps and the
// --reference-divisor that makes it, before any work
TEST_F(BenchApp, StepsBelowTheReferenceMinimumNameTheFlagAndTheDivisor) {
    std::string err;
    const fs::path out = s_dir / "o-tiny-step";
    EXPECT_EQ(run("--scene " + (s_dir / "scene.json").string() + " --out " + out.string() +
                      " --steps 0.001 --threads 1 --repeat 1",
                  &err),
              2);
    expect_one_line(err, "--steps: the smallest step 0.001 mm");
    EXPECT_NE(err.find("--reference-divisor 16"), std::string::npos) << err;
    EXPECT_NE(err.find("use steps >= 0.0032 mm"), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(out));
    // A smaller divisor makes the same step fine for the check (validated, not run here)
    EXPECT_EQ(run("--scene " + (s_dir / "scene.json").string() + " --out " + out.string() +
                      " --steps 0.001 --reference-divisor 2 --repeat 0",
                  &err),
              2);
    expect_one_line(err, "--repeat");
}

// Issue 19, point 10: a scene whose volume is a DICOM folder, as planecast-render accepts
TEST_F(BenchApp, SceneWithADicomFolderVolumeIsBenchmarked) {
    write_tiny_study(s_dir / "dicom-study");
    std::ofstream(s_dir / "dicom-scene.json") << planecast::testing::scene_json(
        "dicom-study", 32, 32, {}, planecast::testing::kAnteriorCamera);
    const fs::path out = s_dir / "o-dicom";
    std::string err;
    ASSERT_EQ(run("--scene " + (s_dir / "dicom-scene.json").string() + " --out " + out.string() +
                      " --samplers trilinear --steps 4 --threads 1 --repeat 1 "
                      "--reference-divisor 2 --no-plots",
                  &err),
              0)
        << err;
    EXPECT_NE(err.find("imported and resampled"), std::string::npos) << err;
    const json j = json::parse(slurp(out / "results.json"));
    EXPECT_EQ(j.at("points").size(), 1u);
    EXPECT_GT(j.at("volume_voxels").get<long long>(), 0);
}

// Issue 13, point 1: bench takes a volume and a scene in memory; a scene naming a DICOM folder,
// loaded by the one volume source, is benchmarked without any file written for bench to read
// back, and the same sweep from the scene file then finds every point in the cache (same scene
// text, same voxels and geometry, so the same keys)
TEST_F(BenchApp, InMemoryVolumeAndSceneOfADicomFolderHitTheFilesCache) {
    const fs::path study = s_dir / "dicom-memory-study";
    write_tiny_study(study);
    const std::string text = planecast::testing::scene_json("dicom-memory-study", 32, 32, {},
                                                            planecast::testing::kAnteriorCamera);
    std::ofstream(s_dir / "memory-scene.json") << text;
    const planecast::volume::VolumeSource src = planecast::volume::load_volume_source(study);
    ASSERT_TRUE(src.provenance.dicom);
    ASSERT_TRUE(src.provenance.resample.has_value());
    planecast::bench::SweepConfig c;
    c.scene = s_dir / "memory-scene.json";  // names the scene; not read
    c.out = s_dir / "o-memory";
    c.cache = s_dir / "memory-cache";
    c.variants = {planecast::bench::Variant::Trilinear};
    c.steps = {4.0, 2.0};
    c.threads = {1};
    c.repeat = 1;
    c.reference_divisor = 2;
    c.plots = false;
    const auto files = [&] {
        return std::distance(fs::directory_iterator(study), fs::directory_iterator{});
    };
    const auto before = files();
    const planecast::bench::SweepResult r = planecast::bench::run_sweep(c, src.volume, text);
    EXPECT_TRUE(r.complete);
    EXPECT_EQ(r.points.size(), 2u);
    EXPECT_EQ(r.computed, 2);
    EXPECT_EQ(r.scene_name, "memory-scene");
    EXPECT_EQ(r.volume_voxels, src.volume.geometry().voxel_count());
    EXPECT_EQ(files(), before);  // nothing written beside the study
    // The same sweep from the file: the scene names the folder, bench loads it the same way
    std::string err;
    ASSERT_EQ(run("--scene " + c.scene.string() + " --out " + (s_dir / "o-memory-file").string() +
                      " --cache " + c.cache.string() +
                      " --samplers trilinear --steps 4,2 --threads 1 --repeat 1 "
                      "--reference-divisor 2 --no-plots",
                  &err),
              0)
        << err;
    EXPECT_NE(err.find("imported and resampled"), std::string::npos) << err;
    const json j = json::parse(slurp(s_dir / "o-memory-file" / "results.json"));
    ASSERT_EQ(j.at("points").size(), 2u);
    for (const auto& p : j.at("points")) EXPECT_TRUE(p.at("cached").get<bool>()) << p.dump();
}

// Issue 19, point 13: a cached rerun with another --heatmap-step draws the maps of that step
// and lists them; the other step's maps are not left behind claiming to be current
TEST_F(BenchApp, CachedRerunWithAnotherHeatmapStepWritesAndListsItsHeatMaps) {
    const fs::path out = s_dir / "o-heat";
    ASSERT_EQ(run(base(out) + " --heatmap-step 4"), 0);
    auto heat_outputs = [&] {
        std::vector<std::string> v;
        const json j = json::parse(slurp(out / "results.json"));
        for (const auto& o : j.at("outputs"))
            if (o.get<std::string>().rfind("plots/heat-", 0) == 0)
                v.push_back(o.get<std::string>());
        return v;
    };
    auto listed = [](const std::vector<std::string>& v, const std::string& name) {
        return std::find(v.begin(), v.end(), name) != v.end();
    };
    const auto first = heat_outputs();
    EXPECT_TRUE(listed(first, "plots/heat-trilinear-post-4.gp"));
    ASSERT_TRUE(fs::exists(out / "plots" / "heat-trilinear-post-4.f32"));
    ASSERT_EQ(run(base(out) + " --heatmap-step 2"), 0);
    const json again = json::parse(slurp(out / "results.json"));
    EXPECT_EQ(again.at("points_from_cache").get<int>() + again.at("points_computed").get<int>(), 4);
    const auto second = heat_outputs();
    for (const char* curve : {"trilinear-post", "plane-most-post"}) {
        const std::string stem = std::string("heat-") + curve + "-2";
        EXPECT_TRUE(listed(second, "plots/" + stem + ".gp")) << stem;
        EXPECT_TRUE(listed(second, "plots/" + stem + ".f32")) << stem;
        EXPECT_TRUE(fs::exists(out / "plots" / (stem + ".f32"))) << stem;
        const std::string old = std::string("heat-") + curve + "-4";
        EXPECT_FALSE(listed(second, "plots/" + old + ".gp")) << old;
        for (const char* ext : {".gp", ".f32", ".png", ".svg"})
            EXPECT_FALSE(fs::exists(out / "plots" / (old + ext))) << old << ext << " left behind";
    }
}

// Issue 19, point 13: "--threads 0,0" is one thread setting: one set of points and tables
TEST_F(BenchApp, RepeatedThreadCountIsOneSetOfPointsAndTables) {
    const fs::path out = s_dir / "o-threads";
    ASSERT_EQ(run("--scene " + (s_dir / "scene.json").string() + " --out " + out.string() +
                  " --samplers trilinear,plane --steps 4,2 --threads 0,0,N --repeat 1 "
                  "--reference-divisor 4 --no-plots"),
              0);
    const json j = json::parse(slurp(out / "results.json"));
    EXPECT_EQ(j.at("points").size(), 4u);
    EXPECT_EQ(j.at("equal_error_speedup").size(), 1u);
    EXPECT_EQ(j.at("config").at("threads"), json::array({0}));
    const std::string summary = slurp(s_dir / "stdout.txt");
    std::size_t tables = 0;
    for (std::size_t p = summary.find("equal-error speed-up"); p != std::string::npos;
         p = summary.find("equal-error speed-up", p + 1))
        ++tables;
    EXPECT_EQ(tables, 1u) << summary;
}

}  // namespace
