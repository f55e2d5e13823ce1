// SPDX-License-Identifier: Apache-2.0 — libs/report/test/region_test.cpp: region auto decides from
// the series' tags in a fixed order and says which tag decided.
#include <gtest/gtest.h>

#include <planecast/report/report.hpp>

namespace pr = planecast::report;

TEST(DecideRegion, BodyPartExaminedDecidesFirst) {
    const auto d = pr::decide_region({"CHEST", "Head routine", "", ""});
    EXPECT_EQ(d.region, pr::Region::Heart);
    EXPECT_EQ(d.tag, "BodyPartExamined");
    EXPECT_NE(d.explanation.find("BodyPartExamined"), std::string::npos);
}

TEST(DecideRegion, FallsThroughToDescriptionsAndProtocol) {
    auto d = pr::decide_region({"", "", "CT BRAIN w/o", ""});
    EXPECT_EQ(d.region, pr::Region::Head);
    EXPECT_EQ(d.tag, "StudyDescription");
    d = pr::decide_region({"", "", "", "Coronary CTA"});
    EXPECT_EQ(d.region, pr::Region::Heart);
    EXPECT_EQ(d.tag, "ProtocolName");
    d = pr::decide_region({"PANCREAS", "Abdomen", "", ""});
    EXPECT_EQ(d.region, pr::Region::Heart);  // body CT: chest/body presets, no deciding tag
    EXPECT_TRUE(d.tag.empty());
    d = pr::decide_region({"", "", "", ""});
    EXPECT_EQ(d.region, pr::Region::Head);
    EXPECT_TRUE(d.tag.empty());
}

TEST(ParseRegion, AcceptsTheThreeNames) {
    EXPECT_EQ(pr::parse_region("heart"), pr::Region::Heart);
    EXPECT_EQ(pr::parse_region("head"), pr::Region::Head);
    EXPECT_EQ(pr::parse_region("auto"), pr::Region::Auto);
    EXPECT_FALSE(pr::parse_region("knee"));
}
