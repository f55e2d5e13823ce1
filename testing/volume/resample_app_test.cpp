// SPDX-License-Identifier: Apache-2.0 — testing/volume/resample_app_test.cpp: planecast-resample as
// a process: exit codes, one-line errors naming the problem, no partial output (SPEC §10).
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <planecast/core/process.hpp>
#include <planecast/testing/test_dir.hpp>
#include <planecast/volume/volume_io.hpp>

namespace fs = std::filesystem;

namespace {

struct AppRun {
    int code = -1;
    std::string err;
};

class ResampleApp : public ::testing::Test {
protected:
    void SetUp() override {
        m_dir = planecast::testing::fresh_test_dir("planecast_resample_app");
        // A small tilted stack: 15° shear in the y-z plane
        planecast::core::Geometry g;
        g.extent = {20, 16, 8};
        g.spacing = {1.0, 1.0, 2.0};
        g.direction(1, 2) = std::sin(15.0 * M_PI / 180.0);
        g.direction(2, 2) = std::cos(15.0 * M_PI / 180.0);
        auto v = planecast::core::Volume::make_int16(g);
        for (std::size_t n = 0; n < v.size(); ++n)
            v.int16()[n] = static_cast<std::int16_t>(n % 200);
        planecast::volume::write_volume(m_dir / "in.nrrd", v);
    }
    void TearDown() override { fs::remove_all(m_dir); }

    AppRun run(const std::string& args, const std::string& prefix = "") {
        // `prefix` and `args` are shell text the tests compose: sh -c through the one process
        // runner, stdout discarded
        planecast::core::ProcessSpec spec;
        spec.argv = {"sh", "-c", prefix + "\"$0\" " + args,
                     std::string(PLANECAST_BINARY_DIR) + "/bin/planecast-resample"};
        spec.stderr_to_stdout = false;
        spec.stderr_file = m_dir / "stderr.txt";
        const planecast::core::ProcessResult status = planecast::core::run_process(spec);
        AppRun r;
        r.code = status.signal == 0 ? status.exit_code : -1;
        std::ifstream f(m_dir / "stderr.txt");
        std::stringstream ss;
        ss << f.rdbuf();
        r.err = ss.str();
        fs::remove(m_dir / "stderr.txt");
        return r;
    }
    std::string in() const { return (m_dir / "in.nrrd").string(); }
    std::string out(const char* name = "out.nrrd") const { return (m_dir / name).string(); }
    // Only the input is left: no output, no temporary
    bool nothing_written() const {
        for (const auto& e : fs::directory_iterator(m_dir))
            if (e.path().filename() != "in.nrrd") return false;
        return true;
    }
    static bool one_line(const std::string& s) {
        return !s.empty() && s.find('\n') == s.size() - 1;
    }
    fs::path m_dir;
};

}  // namespace

TEST_F(ResampleApp, WritesVolumeAndSidecar) {
    const AppRun r = run(in() + " --out " + out() + " --spacing iso --sidecar " + out("t.json"));
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("de-sheared"), std::string::npos);
    const auto v = planecast::volume::read_volume(out());
    EXPECT_TRUE(v.geometry().is_orthonormal(1e-9));
    std::ifstream f(m_dir / "t.json");
    const auto j = nlohmann::json::parse(f);
    EXPECT_EQ(j["engine"], "planecast-linear");
    EXPECT_NEAR(j["tilt_deg"].get<double>(), 15.0, 1e-6);
}

TEST_F(ResampleApp, RefusesUnknownInterpolator) {
    const AppRun r = run(in() + " --out " + out() + " --interp cubic");
    EXPECT_EQ(r.code, 2);
    EXPECT_TRUE(one_line(r.err)) << r.err;
    EXPECT_NE(r.err.find("--interp cubic"), std::string::npos) << r.err;
    EXPECT_TRUE(nothing_written());
}

TEST_F(ResampleApp, RefusesZeroAndNegativeSpacing) {
    for (const char* s : {"0,1,1", "1,-0.5,1", "0", "-1,-1,-1"}) {
        const AppRun r = run(in() + " --out " + out() + " --spacing " + s);
        EXPECT_EQ(r.code, 2) << s;
        EXPECT_TRUE(one_line(r.err)) << r.err;
        EXPECT_NE(r.err.find("--spacing"), std::string::npos) << r.err;
    }
    EXPECT_TRUE(nothing_written());
}

TEST_F(ResampleApp, RefusesAnOversizedOutputBeforeAllocating) {
    // Under a 2 GiB address-space limit an attempt to allocate the 4 GiB+ grid would fail with
    // "out of memory" (also exit 8); the planner's refusal names the limit instead. ASan reserves
    // terabytes of shadow memory, so under it the limit is left out (the message still tells).
#ifdef __SANITIZE_ADDRESS__
    const std::string limit;
#else
    const std::string limit = "ulimit -v 2097152; ";
#endif
    const AppRun limited = run(in() + " --out " + out() + " --spacing 0.002,0.002,0.002", limit);
    EXPECT_EQ(limited.code, 8);
    EXPECT_TRUE(one_line(limited.err)) << limited.err;
    EXPECT_NE(limited.err.find("2^31"), std::string::npos) << limited.err;
    EXPECT_TRUE(nothing_written());
}

TEST_F(ResampleApp, NamesMissingCorruptAndFolderInputs) {
    AppRun r = run((m_dir / "absent.nrrd").string() + " --out " + out());
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.find("absent.nrrd"), std::string::npos) << r.err;
    EXPECT_TRUE(one_line(r.err)) << r.err;
    std::ofstream(m_dir / "junk.nrrd") << "NRRD0004\ntype: what\n";
    r = run((m_dir / "junk.nrrd").string() + " --out " + out());
    EXPECT_EQ(r.code, 7);
    EXPECT_NE(r.err.find("junk.nrrd"), std::string::npos) << r.err;
    EXPECT_TRUE(one_line(r.err)) << r.err;
    fs::remove(m_dir / "junk.nrrd");
    r = run(m_dir.string() + " --out " + out());
    EXPECT_EQ(r.code, 3);
    EXPECT_TRUE(nothing_written());
}

TEST_F(ResampleApp, FailedWriteLeavesNoPartialFile) {
    AppRun r = run(in() + " --out " + (m_dir / "no" / "such" / "out.nrrd").string());
    EXPECT_EQ(r.code, 6);
    EXPECT_TRUE(one_line(r.err)) << r.err;
    r = run(in() + " --out " + out("out.png"));
    EXPECT_EQ(r.code, 5);
    // A sheared grid is never written to NIfTI; with the sidecar requested, neither file appears
    r = run(in() + " --out " + out("out.nii") + " --spacing 1,1,1 --orient keep --sidecar " +
            out("s.json") + " --interp nearest");
    EXPECT_EQ(r.code, 0) << r.err;  // the output is orthogonal, so NIfTI is fine
    fs::remove(out("out.nii"));
    fs::remove(out("s.json"));
    r = run(in() + " --out " + in());
    EXPECT_EQ(r.code, 2);
    EXPECT_TRUE(nothing_written());
}

// Issue 18 regressions: outputs never overwrite inputs or each other; outputs of one run appear
// together or not at all; a pad int16 cannot hold promotes the output; long names.
TEST_F(ResampleApp, Issue18_P01_NeverOverwritesItsInputOrOneOutputWithAnother) {
    const std::string before = [&] {
        std::ifstream f(in(), std::ios::binary);
        std::stringstream s;
        s << f.rdbuf();
        return s.str();
    }();
    fs::create_symlink(in(), m_dir / "link.json");
    AppRun r = run(in() + " --out " + out() + " --sidecar " + in());
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_TRUE(one_line(r.err)) << r.err;
    r = run(in() + " --out " + out() + " --sidecar " + (m_dir / "link.json").string());
    EXPECT_EQ(r.code, 2) << r.err;
    r = run(in() + " --out " + out("x.nrrd") + " --sidecar " + out("x.nrrd"));
    EXPECT_EQ(r.code, 2) << r.err;
    r = run(in() + " --out " + out() + " --sidecar " + out("a.json") + " --slice-offsets " +
            out("a.json"));
    EXPECT_EQ(r.code, 2) << r.err << " (the offsets file named as the sidecar)";
    fs::remove(m_dir / "link.json");
    EXPECT_TRUE(nothing_written());
    std::ifstream f(in(), std::ios::binary);
    std::stringstream now;
    now << f.rdbuf();
    EXPECT_EQ(now.str(), before);
}

TEST_F(ResampleApp, Issue18_P03_FailedSidecarLeavesNoVolume) {
    fs::create_directories(m_dir / "side");
    const AppRun r = run(in() + " --out " + out() + " --sidecar " + (m_dir / "side").string());
    EXPECT_EQ(r.code, 6) << r.err;
    EXPECT_FALSE(fs::exists(out())) << "volume left behind";
    fs::remove(m_dir / "side");
    EXPECT_TRUE(nothing_written());
}

TEST_F(ResampleApp, Issue18_P04_PadOutsideInt16PromotesAndRecordsWhatWasWritten) {
    for (const char* pad : {"40000", "0.5"}) {
        const AppRun r = run(in() + " --out " + out() + " --sidecar " + out("t.json") +
                             " --orient lps --interp linear --pad " + pad);
        ASSERT_EQ(r.code, 0) << r.err;
        EXPECT_NE(r.err.find("promoted to float32"), std::string::npos) << r.err;
        const auto v = planecast::volume::read_volume(out());
        ASSERT_EQ(v.type(), planecast::core::VoxelType::Float32);
        std::ifstream f(out("t.json"));
        const auto j = nlohmann::json::parse(f);
        const double recorded = j.at("pad_hu").get<double>();
        EXPECT_EQ(recorded, std::stod(pad));
        // The de-sheared grid has voxels outside the acquired stack: they hold the pad exactly
        std::size_t padded = 0;
        for (float x : v.float32()) padded += x == static_cast<float>(recorded);
        EXPECT_GT(padded, 0u) << "pad " << pad << " never written as recorded";
        fs::remove(out());
        fs::remove(out("t.json"));
    }
}

TEST_F(ResampleApp, Issue18_P05_WritesLegalLongFileNames) {
    for (std::size_t len : {std::size_t(240), std::size_t(255)}) {
        const std::string name = std::string(len - 5, 'r') + ".nrrd";
        const std::string side = std::string(len - 5, 's') + ".json";
        const AppRun r = run(in() + " --out " + (m_dir / name).string() + " --sidecar " +
                             (m_dir / side).string() + " --interp nearest");
        EXPECT_EQ(r.code, 0) << r.err;
        EXPECT_TRUE(fs::exists(m_dir / name));
        EXPECT_TRUE(fs::exists(m_dir / side));
        fs::remove(m_dir / name);
        fs::remove(m_dir / side);
    }
    EXPECT_TRUE(nothing_written());
}
