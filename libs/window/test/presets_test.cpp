// SPDX-License-Identifier: Apache-2.0 — libs/window/test/presets_test.cpp: the built-in window
// table (presets.md §1) and user presets from JSON.
#include <string>

#include <gtest/gtest.h>

#include <planecast/core/error.hpp>
#include <planecast/window/presets.hpp>

namespace pw = planecast::window;

namespace {
std::string error_of(const pw::WindowPresets& p, const char* json) {
    pw::WindowPresets copy = p;
    try {
        copy.add_json(json, "user.json");
    } catch (const planecast::Error& e) {
        EXPECT_EQ(e.code(), planecast::Errc::BadInput);
        return e.what();
    }
    return "";
}
}  // namespace

TEST(WindowPresets, HasTheRequiredHeadAndHeartPresetsWithPresetsMdValues) {
    const pw::WindowPresets p;
    struct Want {
        const char* name;
        double w, l;
    };
    for (const Want& want :
         {Want{"brain", 80, 40}, Want{"subdural", 200, 75}, Want{"stroke", 8, 32},
          Want{"temporal-bone", 2800, 600}, Want{"bone", 1800, 400},
          Want{"head-soft-tissue", 380, 40}, Want{"lung", 1500, -600}, Want{"mediastinum", 350, 50},
          Want{"cardiac", 600, 170}, Want{"coronary-cta", 700, 200}}) {
        const auto found = p.find(want.name);
        ASSERT_TRUE(found.has_value()) << want.name;
        EXPECT_DOUBLE_EQ(found->width, want.w) << want.name;
        EXPECT_DOUBLE_EQ(found->level, want.l) << want.name;
        EXPECT_FALSE(found->source.empty()) << want.name;
    }
    for (const auto& preset : p.all()) EXPECT_GT(preset.width, 0.0) << preset.name;
}

TEST(WindowPresets, UnknownNameListsValidNames) {
    const pw::WindowPresets p;
    try {
        p.get("brian");
        FAIL();
    } catch (const planecast::Error& e) {
        const std::string m = e.what();
        EXPECT_EQ(e.code(), planecast::Errc::Usage);
        EXPECT_NE(m.find("\"brian\""), std::string::npos) << m;
        EXPECT_NE(m.find("brain, subdural"), std::string::npos) << m;
        EXPECT_NE(m.find("coronary-cta"), std::string::npos) << m;
    }
}

TEST(WindowPresets, UserJsonAddsAndOverrides) {
    pw::WindowPresets p;
    const auto before = p.all().size();
    p.add_json(R"({"presets": [{"name": "brain", "width": 100, "level": 50, "source": "Slicer"},
                               {"name": "posterior-fossa", "width": 150, "level": 40}]})",
               "user.json");
    EXPECT_EQ(p.all().size(), before + 1);
    EXPECT_DOUBLE_EQ(p.get("brain").width, 100.0);
    EXPECT_EQ(p.get("brain").source, "Slicer");
    EXPECT_DOUBLE_EQ(p.get("posterior-fossa").level, 40.0);
    EXPECT_EQ(p.get("posterior-fossa").group, "user");
}

TEST(WindowPresets, UserJsonErrorsNameTheKey) {
    const pw::WindowPresets p;
    EXPECT_NE(error_of(p, R"({"presets": [{"name": "a", "level": 1}]})")
                  .find("presets[0]: missing key \"width\""),
              std::string::npos);
    EXPECT_NE(error_of(p, R"({"presets": [{"name": "a", "width": 1, "level": 1}, {"width": 2}]})")
                  .find("presets[1]: missing key \"name\""),
              std::string::npos);
    EXPECT_NE(error_of(p, R"({"preset": []})").find("missing key \"presets\""), std::string::npos);
    EXPECT_NE(error_of(p, R"({"presets": [{"name": "a", "width": 0, "level": 1}]})")
                  .find("\"width\" must be > 0"),
              std::string::npos);
    EXPECT_NE(error_of(p, R"({"presets": [{"name": "a", "width": 1, "level": 1, "lvl": 2}]})")
                  .find("unknown key \"lvl\""),
              std::string::npos);
    EXPECT_NE(error_of(p, "{oops").find("user.json: not valid JSON"), std::string::npos);
    // A failed file changes nothing
    pw::WindowPresets q;
    EXPECT_THROW(
        q.add_json(R"({"presets": [{"name": "brain", "width": 1, "level": 1}, {}]})", "x.json"),
        planecast::Error);
    EXPECT_DOUBLE_EQ(q.get("brain").width, 80.0);
}

// Issue 18 point 13: a number JSON cannot hold as a double (1e400) is a bad presets file naming
// the file (Errc::BadInput, exit 7), not an internal error.
TEST(Issue18, P13_PresetNumberOutOfRangeIsBadInputNamingTheFile) {
    const pw::WindowPresets p;
    const std::string what =
        error_of(p, R"({"presets": [{"name": "x", "width": 1e400, "level": 40}]})");
    EXPECT_NE(what.find("user.json"), std::string::npos) << what;
    EXPECT_EQ(what.find("internal"), std::string::npos) << what;
}
