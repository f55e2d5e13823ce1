// SPDX-License-Identifier: Apache-2.0 — testing/phantom/phantom_tools_test.cpp: every shipped
// scene (except the two paper-size ones) written by planecast-phantom passes dciodvfy, converts
// with dcm2niix to the declared geometry, and carries the declared ImagePositionPatient.
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "run_tool.hpp"
#include <gtest/gtest.h>
#include <unistd.h>

#include <planecast/phantom/scene.hpp>

namespace {

namespace fs = std::filesystem;
using planecast::core::Vec3;
using planecast::test::quote;
using planecast::test::run;

const fs::path kScenes = fs::path(PLANECAST_SOURCE_DIR) / "data-synthetic" / "scenes";
// One work folder per test process: ctest runs the tests of this file in parallel.
const fs::path kWork = fs::path(PLANECAST_BINARY_DIR) / "testing" / "phantom" /
                       ("tools-" + std::to_string(::getpid()));
const fs::path kOut = kWork / "studies";

bool is_paper(const std::string& name) { return name.find("-paper") != std::string::npos; }
bool is_tilted(const std::string& name) { return name.rfind("tilt-", 0) == 0; }
bool is_uneven(const std::string& name) {
    return name == "irregular-spacing" || name == "missing-slice" || name == "duplicate-slice";
}
bool is_multi_series(const std::string& name) { return name == "mixed-folder"; }

// Writes every non-paper scene once for the whole suite (in this process).
class PhantomTools : public ::testing::Test {
protected:
    static void TearDownTestSuite() { fs::remove_all(kWork); }
    static void SetUpTestSuite() {
        fs::create_directories(kOut);
        for (const auto& e : fs::directory_iterator(kScenes)) {
            const std::string name = e.path().stem().string();
            if (e.path().extension() != ".json" || is_paper(name)) continue;
            const auto r = run(quote(planecast::test::phantom_binary()) + " --force --scene " +
                               quote(e.path()) + " --out " + quote(kOut / name));
            ASSERT_EQ(r.status, 0) << name << ": " << r.output;
            names().insert(name);
        }
    }
    static std::set<std::string>& names() {
        static std::set<std::string> n;
        return n;
    }
    static std::vector<fs::path> files(const std::string& name) {
        std::vector<fs::path> out;
        for (const auto& e : fs::directory_iterator(kOut / name)) out.push_back(e.path());
        std::sort(out.begin(), out.end());
        return out;
    }
};

TEST_F(PhantomTools, EveryStudyPassesDciodvfy) {
    if (!planecast::test::on_path("dciodvfy")) GTEST_SKIP() << "dciodvfy (dicom3tools) not on PATH";
    if (!planecast::test::on_path("dcmconv")) GTEST_SKIP() << "dcmconv (dcmtk) not on PATH";
    ASSERT_GE(names().size(), 20u);
    std::map<std::string, int> warnings;
    const fs::path inflated = kWork / "inflated.dcm";
    for (const std::string& name : names())
        for (const fs::path& f : files(name)) {
            fs::path checked = f;
            // dciodvfy cannot read Deflated Explicit VR LE (it also fails on the real deflate
            // sample in shared/): validate the inflated copy, which has the same data set.
            if (name == "ts-deflate") {
                const auto c = run("dcmconv +te " + quote(f) + " " + quote(inflated));
                ASSERT_EQ(c.status, 0) << c.output;
                checked = inflated;
            }
            const auto r = run("dciodvfy " + quote(checked));
            std::istringstream lines(r.output);
            for (std::string line; std::getline(lines, line);) {
                EXPECT_EQ(line.find("Error"), std::string::npos) << f << ": " << line;
                if (line.find("Warning") != std::string::npos) ++warnings[name + ": " + line];
            }
        }
    for (const auto& [w, n] : warnings) std::cout << "dciodvfy " << n << "x " << w << "\n";
}

// The 348-byte NIfTI-1 header fields this test needs.
struct Nifti {
    std::array<int, 3> dim{};
    std::array<std::array<float, 4>, 3> srow{};
};
Nifti read_nifti(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::array<char, 348> h{};
    in.read(h.data(), h.size());
    EXPECT_TRUE(in.good()) << p;
    Nifti n;
    std::int32_t size = 0;
    std::memcpy(&size, h.data(), 4);
    EXPECT_EQ(size, 348) << p;
    for (int a = 0; a < 3; ++a) {
        std::int16_t d = 0;
        std::memcpy(&d, h.data() + 40 + 2 * (a + 1), 2);
        n.dim[a] = d;
        std::memcpy(n.srow[a].data(), h.data() + 280 + 16 * a, 16);
    }
    return n;
}

// Runs dcm2niix on a study; returns its output and the NIfTI files written. The Debian build
// has neither a JPEG-LS codec nor inflate and says so, suggesting dcmdjpls / dcmconv +te: those
// two studies are converted from copies decoded that way.
std::pair<std::string, std::vector<fs::path>> convert(const std::string& name) {
    fs::path in = kOut / name;
    const fs::path nii = kWork / "nifti" / name;
    fs::remove_all(nii);
    fs::create_directories(nii);
    if (name == "ts-jpeg-ls-lossless" || name == "ts-deflate") {
        const std::string decoder = name == "ts-deflate" ? "dcmconv +te " : "dcmdjpls ";
        const fs::path raw = kWork / "decoded" / name;
        fs::remove_all(raw);
        fs::create_directories(raw);
        for (const auto& e : fs::directory_iterator(in)) {
            const auto r = run(decoder + quote(e.path()) + " " + quote(raw / e.path().filename()));
            EXPECT_EQ(r.status, 0) << r.output;
        }
        in = raw;
    }
    const auto r = run("dcm2niix -z n -f %s_%p -o " + quote(nii) + " " + quote(in));
    EXPECT_EQ(r.status, 0) << name << ": " << r.output;
    std::vector<fs::path> out;
    for (const auto& e : fs::directory_iterator(nii))
        if (e.path().extension() == ".nii") out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return {r.output, out};
}

TEST_F(PhantomTools, Dcm2niixConvertsToTheDeclaredGeometry) {
    if (!planecast::test::on_path("dcm2niix")) GTEST_SKIP() << "dcm2niix not on PATH";
    if (!planecast::test::on_path("dcmdjpls") || !planecast::test::on_path("dcmconv"))
        GTEST_SKIP() << "dcmdjpls or dcmconv (dcmtk) not on PATH";
    int compared = 0;
    for (const std::string& name : names()) {
        SCOPED_TRACE(name);
        if (is_multi_series(name)) continue;
        const auto [log, nii] = convert(name);
        ASSERT_FALSE(nii.empty()) << log;
        if (is_tilted(name) || is_uneven(name)) continue;  // see the next test
        ASSERT_EQ(nii.size(), 1u) << log;
        // Compare the 8 corner voxel centres: NIfTI (sform, RAS) against the scene (LPS), so
        // that dcm2niix's row flip and any slice reordering do not matter.
        const planecast::phantom::Scene scene =
            planecast::phantom::read_scene(kScenes / (name + ".json"));
        const auto& g = scene.geometry;
        const Nifti n = read_nifti(nii.front());
        std::multiset<std::int64_t> want_dims(g.extent.begin(), g.extent.end());
        EXPECT_EQ(std::multiset<std::int64_t>(n.dim.begin(), n.dim.end()), want_dims);
        const auto m = g.index_to_patient();
        for (int c = 0; c < 8; ++c) {
            const std::array<double, 3> v{(c & 1) ? n.dim[0] - 1.0 : 0.0,
                                          (c & 2) ? n.dim[1] - 1.0 : 0.0,
                                          (c & 4) ? n.dim[2] - 1.0 : 0.0};
            Vec3 ras;
            for (int a = 0; a < 3; ++a)
                ras[a] =
                    n.srow[a][0] * v[0] + n.srow[a][1] * v[1] + n.srow[a][2] * v[2] + n.srow[a][3];
            const Vec3 lps{-ras.x, -ras.y, ras.z};
            double best = 1e300;
            for (int d = 0; d < 8; ++d) {
                const Vec3 corner =
                    m.apply({(d & 1) ? g.extent[0] - 1.0 : 0.0, (d & 2) ? g.extent[1] - 1.0 : 0.0,
                             (d & 4) ? g.extent[2] - 1.0 : 0.0});
                best = std::min(best, norm(corner - lps));
            }
            EXPECT_LT(best, 1e-3) << "NIfTI corner " << c << " at LPS " << lps.x << "," << lps.y
                                  << "," << lps.z;
        }
        ++compared;
    }
    EXPECT_GE(compared, 15);
}

// ImagePositionPatient and InstanceNumber of one file, via dcmdump.
std::pair<Vec3, int> position_of(const fs::path& f) {
    const auto r = run("dcmdump +P 0020,0032 +P 0020,0013 " + quote(f));
    Vec3 p;
    int instance = 0;
    std::smatch m;
    static const std::regex ipp(R"(\(0020,0032\) DS \[([^\\\]]+)\\([^\\\]]+)\\([^\\\]]+)\])");
    static const std::regex inst(R"(\(0020,0013\) IS \[(\d+)\])");
    EXPECT_TRUE(std::regex_search(r.output, m, ipp)) << f << ": " << r.output;
    if (m.size() == 4) p = {std::stod(m[1]), std::stod(m[2]), std::stod(m[3])};
    if (std::regex_search(r.output, m, inst)) instance = std::stoi(m[1]);
    return {p, instance};
}

TEST_F(PhantomTools, TiltedAndUnevenStudiesAreReportedAndKeepDeclaredPositions) {
    if (!planecast::test::on_path("dcm2niix")) GTEST_SKIP() << "dcm2niix not on PATH";
    if (!planecast::test::on_path("dcmdump")) GTEST_SKIP() << "dcmdump (dcmtk) not on PATH";
    int checked = 0;
    for (const std::string& name : names()) {
        if (!is_tilted(name) && !is_uneven(name)) continue;
        SCOPED_TRACE(name);
        const auto [log, nii] = convert(name);
        std::string lower = log;
        for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        if (is_tilted(name))
            EXPECT_NE(lower.find("gantry tilt"), std::string::npos) << log;
        else
            EXPECT_NE(lower.find("interslice distance varies"), std::string::npos) << log;

        // Every file's IPP is the declared one: the first position plus the declared offset
        // along the stack axis (patient z for a tilt), whatever the file order.
        const auto scene = planecast::phantom::read_scene(kScenes / (name + ".json"));
        const auto slices = planecast::phantom::plan_slices(scene);
        std::map<int, Vec3> declared;
        for (const auto& s : slices) declared[s.instance] = s.position;
        const auto fs_list = files(name);
        ASSERT_EQ(fs_list.size(), slices.size());
        std::vector<Vec3> positions, expected;
        for (const fs::path& f : fs_list) {
            const auto [p, instance] = position_of(f);
            ASSERT_TRUE(declared.count(instance)) << f;
            EXPECT_LT(norm(p - declared[instance]), 1e-4) << f;
            positions.push_back(p);
            expected.push_back(declared[instance]);
        }
        // A tilted stack moves along patient z only, by the declared step (even, or the
        // scene's slice offsets for tilt-irregular)
        if (is_tilted(name))
            for (std::size_t k = 1; k < positions.size(); ++k) {
                const Vec3 step = positions[k] - positions[k - 1];
                EXPECT_NEAR(step.x, 0.0, 1e-6);
                EXPECT_NEAR(step.y, 0.0, 1e-6);
                EXPECT_NEAR(step.z, (expected[k] - expected[k - 1]).z, 1e-4);
            }
        ++checked;
    }
    EXPECT_EQ(checked, 8);  // the tilted and the unevenly spaced scenes of data-synthetic/scenes
}

}  // namespace
