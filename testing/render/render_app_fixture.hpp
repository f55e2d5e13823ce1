// SPDX-License-Identifier: Apache-2.0 — testing/render/render_app_fixture.hpp: runs
// planecast-render in a temporary directory holding a small generated NRRD volume.
#pragma once
#include <cmath>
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
#include <planecast/testing/scene_files.hpp>
#include <planecast/testing/test_dir.hpp>
#include <planecast/volume/volume_io.hpp>

namespace fs = std::filesystem;

namespace planecast_render_app {

inline const fs::path kApp = fs::path(PLANECAST_BINARY_DIR) / "bin" / "planecast-render";

class RenderApp : public ::testing::Test {
protected:
    void SetUp() override {
        dir = planecast::testing::fresh_test_dir("planecast_render_app");
        planecast::core::Geometry g;
        g.extent = {24, 20, 16};
        g.spacing = {1.0, 1.2, 1.5};
        planecast::core::Volume v = planecast::core::Volume::make_int16(g, -1000);
        for (int k = 0; k < 16; ++k)
            for (int j = 0; j < 20; ++j)
                for (int i = 0; i < 24; ++i) {
                    const double r = std::hypot(i - 11.5, (j - 9.5) * 1.2, (k - 7.5) * 1.5);
                    v.set(i, j, k, r < 8 ? 700.0 - 40.0 * r : -1000.0);
                }
        planecast::volume::write_volume(dir / "vol.nrrd", v);
    }
    void TearDown() override { fs::remove_all(dir); }

    void write(const std::string& name, const std::string& text) {
        std::ofstream(dir / name) << text;
    }
    // Runs the app; returns the exit code, stderr in `err`, stdout in `out`
    int run(const std::string& args, std::string* err = nullptr, std::string* out = nullptr) {
        // `args` is shell text the tests compose (quoted paths, globs): run as sh -c, through
        // the one process runner, stdout and stderr to their own files
        planecast::core::ProcessSpec spec;
        spec.argv = {"sh", "-c", "exec \"$0\" " + args, kApp.string()};
        spec.stdout_file = dir / "o.txt";
        spec.stderr_to_stdout = false;
        spec.stderr_file = dir / "e.txt";
        const planecast::core::ProcessResult rc = planecast::core::run_process(spec);
        auto slurp = [](const fs::path& p) {
            std::ifstream in(p);
            std::stringstream ss;
            ss << in.rdbuf();
            return ss.str();
        };
        if (err) *err = slurp(dir / "e.txt");
        if (out) *out = slurp(dir / "o.txt");
        return rc.signal == 0 ? rc.exit_code : -1;
    }
    std::string scene(const std::string& extra = "") {
        return planecast::testing::scene_json("vol.nrrd", 48, 40, R"(, "step": 0.4)" + extra);
    }
    fs::path dir;
};

inline std::string bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

inline void expect_one_line(const std::string& err, const std::string& must_contain) {
    EXPECT_NE(err.find(must_contain), std::string::npos) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
}

}  // namespace planecast_render_app
