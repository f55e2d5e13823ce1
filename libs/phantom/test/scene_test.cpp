// SPDX-License-Identifier: Apache-2.0 — libs/phantom/test/scene_test.cpp: scene files are parsed
// strictly (errors name the key and file) and planned into the slices they declare.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include <planecast/core/error.hpp>
#include <planecast/phantom/scene.hpp>

namespace {

using planecast::Errc;
using planecast::Error;
using planecast::phantom::parse_scene;
using planecast::phantom::plan_slices;
using planecast::phantom::Scene;

Scene parse(const std::string& text) { return parse_scene(text, "t.json", "t"); }

const std::string kGeometry = R"("geometry": {"extent": [8, 6, 5], "spacing": [2, 3, 4]})";

// The message of the Error `text` raises, checked to carry `code`.
std::string error_of(const std::string& text, Errc code) {
    try {
        parse(text);
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), code) << e.what();
        return e.what();
    }
    ADD_FAILURE() << "no error for " << text;
    return {};
}

TEST(PhantomScene, DefaultsCentreTheGridOnTheOrigin) {
    const Scene s = parse(R"({"phantom": "heart", )" + kGeometry + "}");
    EXPECT_EQ(s.anatomy, planecast::phantom::Anatomy::Heart);
    const auto m = s.geometry.index_to_patient();
    const auto centre = m.apply({3.5, 2.5, 2.0});
    EXPECT_NEAR(norm(centre), 0.0, 1e-12);
    EXPECT_EQ(s.identity.patient_name, "PHANTOM^HEART");
    EXPECT_EQ(s.acquisition.slice_thickness_mm, 4.0);
    EXPECT_EQ(s.storage.syntax, planecast::phantom::TransferSyntax::ExplicitLittle);
}

TEST(PhantomScene, UnknownKeysAreErrorsNamingTheKeyPath) {
    EXPECT_EQ(error_of(R"({"phantom": "head", "acquisition": {"tilts": 5}, )" + kGeometry + "}",
                       Errc::BadInput),
              "t.json: unknown key \"acquisition.tilts\"");
    EXPECT_EQ(error_of(R"({"phantom": "head", "colour": 1, )" + kGeometry + "}", Errc::BadInput),
              "t.json: unknown key \"colour\"");
    EXPECT_EQ(error_of(R"({"phantom": "head", "acquisition": {"padding": {"fov": 1}}, )" +
                           kGeometry + "}",
                       Errc::BadInput),
              "t.json: unknown key \"acquisition.padding.fov\"");
}

TEST(PhantomScene, RejectsBadGeometryBeforeAllocating) {
    const std::string neg =
        error_of(R"({"phantom": "head", "geometry": {"extent": [8, 8, 8], "spacing": [1, -1, 1]}})",
                 Errc::BadInput);
    EXPECT_NE(neg.find("t.json"), std::string::npos);
    EXPECT_NE(neg.find("geometry.spacing"), std::string::npos);
    error_of(R"({"phantom": "head", "geometry": {"extent": [0, 8, 8], "spacing": [1, 1, 1]}})",
             Errc::BadInput);
    // 10^15 voxels would be petabytes: refused by core::validate, nothing allocated.
    const std::string huge = error_of(
        R"({"phantom": "head", "geometry": {"extent": [100000, 100000, 100000], "spacing": [1, 1, 1]}})",
        Errc::LimitExceeded);
    EXPECT_EQ(huge.rfind("t.json", 0), 0u) << huge;
    error_of(R"({"phantom": "head", "geometry": {"extent": [8, 8, 30000], "spacing": [1, 1, 1]}})",
             Errc::LimitExceeded);
}

TEST(PhantomScene, RejectsBadValues) {
    error_of("{", Errc::BadInput);
    error_of(R"({"phantom": "knee", )" + kGeometry + "}", Errc::BadInput);
    error_of(R"({"phantom": "head", "storage": {"bits_stored": 10}, )" + kGeometry + "}",
             Errc::BadInput);
    error_of(R"({"phantom": "head", "storage": {"transfer_syntax": "j2k"}, )" + kGeometry + "}",
             Errc::BadInput);
    error_of(R"({"phantom": "head", "acquisition": {"tilt_deg": 60}, )" + kGeometry + "}",
             Errc::BadInput);
    error_of(R"({"phantom": "head", "acquisition": {"missing_slices": [5]}, )" + kGeometry + "}",
             Errc::BadInput);
    error_of(R"({"phantom": "head", "acquisition": {"slice_offsets_mm": [0, 1, 1, 2, 3]}, )" +
                 kGeometry + "}",
             Errc::BadInput);
    error_of(R"({"phantom": "head", "storage": {"signed": false, "bits_stored": 12},
                 "acquisition": {"padding": {"fov_mm": 10, "value": -5}}, )" +
                 kGeometry + "}",
             Errc::BadInput);
}

TEST(PhantomScene, TiltTurnsTheImagePlaneButStacksAlongPatientZ) {
    const Scene s =
        parse(R"({"phantom": "head", "acquisition": {"tilt_deg": -18.5}, )" + kGeometry + "}");
    const auto col = s.geometry.direction.column(1);
    EXPECT_NEAR(col.y, 0.9483237, 1e-7);  // as Philips writes a -18.5 degree tilt
    EXPECT_NEAR(col.z, -0.3173047, 1e-7);
    const auto slices = plan_slices(s);
    ASSERT_EQ(slices.size(), 5u);
    for (std::size_t k = 1; k < slices.size(); ++k) {
        const auto step = slices[k].position - slices[k - 1].position;
        EXPECT_NEAR(step.x, 0.0, 1e-12);
        EXPECT_NEAR(step.y, 0.0, 1e-12);
        EXPECT_NEAR(step.z, 4.0, 1e-12);
    }
}

TEST(PhantomScene, PlansMissingDuplicateAndIrregularSlices) {
    const Scene s = parse(R"({"phantom": "head", "acquisition": {"missing_slices": [1],
        "duplicate_slices": [3], "slice_offsets_mm": [0, 4, 8, 13, 17]}, )" +
                          kGeometry + "}");
    const auto slices = plan_slices(s);
    ASSERT_EQ(slices.size(), 5u);  // 5 − 1 missing + 1 duplicate
    std::vector<int> grid;
    for (const auto& sl : slices) grid.push_back(sl.grid_index);
    EXPECT_EQ(grid, (std::vector<int>{0, 2, 3, 3, 4}));
    EXPECT_EQ(slices[2].position, slices[3].position);
    EXPECT_NEAR(norm(slices[4].position - slices[0].position), 17.0, 1e-12);
    for (std::size_t i = 0; i < slices.size(); ++i) EXPECT_EQ(slices[i].instance, int(i) + 1);
}

TEST(PhantomScene, ReversedAndShuffledOrdersAreSeededPermutations) {
    const std::string base =
        R"({"phantom": "head", "geometry": {"extent": [4, 4, 12], "spacing": [1, 1, 1]}, )";
    const auto rev = plan_slices(parse(base + R"("acquisition": {"file_order": "reversed"}})"));
    EXPECT_EQ(rev.front().instance, 12);
    EXPECT_EQ(rev.back().instance, 1);
    auto order = [&](int seed) {
        std::vector<int> v;
        for (const auto& s : plan_slices(parse(base + R"("seed": )" + std::to_string(seed) +
                                               R"(, "acquisition": {"file_order": "shuffled"}})")))
            v.push_back(s.instance);
        return v;
    };
    const auto a = order(7);
    EXPECT_EQ(a, order(7));
    EXPECT_NE(a, order(8));
    EXPECT_EQ(std::set<int>(a.begin(), a.end()).size(), 12u);
    EXPECT_FALSE(std::is_sorted(a.begin(), a.end()));
}

TEST(PhantomScene, EveryShippedSceneParses) {
    const std::filesystem::path dir =
        std::filesystem::path(PLANECAST_SOURCE_DIR) / "data-synthetic" / "scenes";
    int count = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        if (entry.path().extension() != ".json") continue;
        SCOPED_TRACE(entry.path().string());
        const Scene s = planecast::phantom::read_scene(entry.path());
        EXPECT_FALSE(plan_slices(s).empty());
        ++count;
    }
    EXPECT_GE(count, 20);
}

TEST(PhantomScene, MissingFileIsInputMissing) {
    try {
        planecast::phantom::read_scene("/nonexistent/x.json");
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), Errc::InputMissing);
        EXPECT_NE(std::string(e.what()).find("/nonexistent/x.json"), std::string::npos);
    }
}

}  // namespace
