// SPDX-License-Identifier: Apache-2.0 — testing/phantom/phantom_cli_test.cpp: planecast-phantom as
// a user runs it: bad input fails with one line and leaves nothing; output is reproducible.
#include <fstream>
#include <iterator>
#include <string>

#include "run_tool.hpp"
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;
using planecast::test::phantom_binary;
using planecast::test::quote;
using planecast::test::run;

// A scratch folder in the build tree, emptied for each test.
fs::path scratch(const std::string& name) {
    const fs::path p = fs::path(PLANECAST_BINARY_DIR) / "testing" / "phantom" / "cli" / name;
    fs::remove_all(p);
    fs::create_directories(p);
    return p;
}

fs::path write_scene(const fs::path& dir, const std::string& name, const std::string& text) {
    const fs::path p = dir / (name + ".json");
    std::ofstream(p) << text;
    return p;
}

std::string read_bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

int count_lines(const std::string& s) {
    int n = 0;
    for (char c : s) n += c == '\n';
    return n;
}

// Runs the app on `scene` into dir/out, expects `code`, one stderr line naming the scene file,
// and no output (nor temporary sibling) left behind.
std::string expect_refused(const fs::path& dir, const fs::path& scene, int code,
                           const std::string& out_name = "out") {
    const fs::path out = dir / out_name;
    const auto r = run(quote(phantom_binary()) + " --scene " + quote(scene) + " --out " +
                           quote(out) + " 2>&1 >/dev/null",
                       false);
    EXPECT_EQ(r.status, code) << r.output;
    EXPECT_EQ(count_lines(r.output), 1) << r.output;
    EXPECT_FALSE(fs::exists(out));
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().extension(), ".json") << "left behind: " << e.path();
    return r.output;
}

const char* kGood =
    R"({"phantom": "head", "geometry": {"extent": [16, 16, 4], "spacing": [12, 12, 10]}})";

TEST(PhantomCli, HelpExitsZero) {
    const auto r = run(quote(phantom_binary()) + " --help");
    EXPECT_EQ(r.status, 0);
    EXPECT_NE(r.output.find("--scene"), std::string::npos);
}

TEST(PhantomCli, UnknownSceneKeyIsOneLineNamingFileAndKey) {
    const fs::path dir = scratch("unknown");
    const auto scene = write_scene(dir, "scene", R"({"phantom": "head", "acquisition": {"tilts": 5},
        "geometry": {"extent": [16, 16, 4], "spacing": [1, 1, 1]}})");
    const std::string err = expect_refused(dir, scene, 7);
    EXPECT_NE(err.find("scene.json: unknown key \"acquisition.tilts\""), std::string::npos) << err;
}

TEST(PhantomCli, NegativeSpacingIsRefused) {
    const fs::path dir = scratch("negative");
    const auto scene = write_scene(dir, "neg", R"({"phantom": "head",
        "geometry": {"extent": [16, 16, 4], "spacing": [1, -0.5, 1]}})");
    const std::string err = expect_refused(dir, scene, 7);
    EXPECT_NE(err.find("neg.json"), std::string::npos) << err;
    EXPECT_NE(err.find("spacing"), std::string::npos) << err;
}

TEST(PhantomCli, AbsurdExtentIsRefusedBeforeAllocating) {
    const fs::path dir = scratch("absurd");
    const auto scene = write_scene(dir, "huge", R"({"phantom": "head",
        "geometry": {"extent": [1000000, 1000000, 1000000], "spacing": [1, 1, 1]}})");
    const std::string err = expect_refused(dir, scene, 8);
    EXPECT_NE(err.find("huge.json"), std::string::npos) << err;
}

TEST(PhantomCli, UnwritableOutputFolderIsRefused) {
    const fs::path dir = scratch("unwritable");
    const auto scene = write_scene(dir, "ok", kGood);
    // The parent does not exist, or is a regular file (root ignores permission bits).
    expect_refused(dir, scene, 6, "missing/out");
    std::ofstream(dir / "file.json") << "{}";
    const std::string err = expect_refused(dir, scene, 6, "file.json/out");
    EXPECT_NE(err.find("file.json"), std::string::npos) << err;
}

TEST(PhantomCli, MissingSceneFileIsInputMissing) {
    const fs::path dir = scratch("missing");
    expect_refused(dir, dir / "nope.json", 3);
}

TEST(PhantomCli, ExistingOutputNeedsForce) {
    const fs::path dir = scratch("force");
    const auto scene = write_scene(dir, "ok", kGood);
    fs::create_directories(dir / "study");
    std::ofstream(dir / "study" / "keep.txt") << "mine";
    const std::string cmd =
        quote(phantom_binary()) + " --scene " + quote(scene) + " --out " + quote(dir / "study");
    const auto refused = run(cmd);
    EXPECT_EQ(refused.status, 6) << refused.output;
    EXPECT_TRUE(fs::exists(dir / "study" / "keep.txt"));
    const auto forced = run(cmd + " --force");
    EXPECT_EQ(forced.status, 0) << forced.output;
    EXPECT_FALSE(fs::exists(dir / "study" / "keep.txt"));
    EXPECT_TRUE(fs::exists(dir / "study" / "CT001_00001.dcm"));
}

TEST(PhantomCli, JsonOutputListsEveryFileWritten) {
    const fs::path dir = scratch("json");
    const auto scene = write_scene(dir, "mixed", R"({"phantom": "heart",
        "geometry": {"extent": [16, 16, 4], "spacing": [8, 8, 10]},
        "extras": {"localizer": true, "second_series": true, "structured_report": true}})");
    const auto r = run(quote(phantom_binary()) + " --json --scene " + quote(scene) + " --out " +
                           quote(dir / "study"),
                       false);
    ASSERT_EQ(r.status, 0) << r.output;
    const auto j = nlohmann::json::parse(r.output);
    EXPECT_EQ(j["series"].size(), 4u);
    std::uintmax_t bytes = 0;
    std::size_t files = 0;
    for (const auto& e : fs::directory_iterator(dir / "study")) {
        bytes += e.file_size();
        ++files;
    }
    EXPECT_EQ(j["files"].get<std::size_t>(), files);
    EXPECT_EQ(j["file_list"].size(), files);
    EXPECT_EQ(j["bytes"].get<std::uintmax_t>(), bytes);
    EXPECT_EQ(r.output.find("PHANTOM^"), std::string::npos);  // no patient name in the output
}

TEST(PhantomCli, SameSceneAndSeedGiveByteIdenticalStudies) {
    const fs::path dir = scratch("repeat");
    const fs::path scene =
        fs::path(PLANECAST_SOURCE_DIR) / "data-synthetic" / "scenes" / "shuffled-order.json";
    for (const char* out : {"a", "b"}) {
        const auto r = run(quote(phantom_binary()) + " --scene " + quote(scene) + " --out " +
                           quote(dir / out) + (out[0] == 'b' ? " --threads 1" : ""));
        ASSERT_EQ(r.status, 0) << r.output;
    }
    int compared = 0;
    for (const auto& e : fs::directory_iterator(dir / "a")) {
        const fs::path other = dir / "b" / e.path().filename();
        ASSERT_TRUE(fs::exists(other)) << other;
        EXPECT_EQ(read_bytes(e.path()), read_bytes(other)) << e.path().filename();
        ++compared;
    }
    EXPECT_EQ(compared, 24);
}

}  // namespace
