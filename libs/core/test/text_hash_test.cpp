// SPDX-License-Identifier: Apache-2.0 — libs/core/test/text_hash_test.cpp
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <planecast/core/error.hpp>
#include <planecast/core/group.hpp>
#include <planecast/core/hash.hpp>
#include <planecast/core/text.hpp>

namespace planecast::core {
namespace {

// The FNV-1a 64 test vectors of its authors (Fowler, Noll, Vo: "", "a", "foobar")
TEST(Fnv1a, MatchesThePublishedVectors) {
    EXPECT_EQ(fnv1a(""), 0xcbf29ce484222325ULL);
    EXPECT_EQ(fnv1a("a"), 0xaf63dc4c8601ec8cULL);
    EXPECT_EQ(fnv1a("foobar"), 0x85944171f73967e8ULL);
}
TEST(Fnv1a, ContinuesFromAGivenHash) { EXPECT_EQ(fnv1a("bar", fnv1a("foo")), fnv1a("foobar")); }

TEST(ShortNumber, SixSignificantDigits) {
    EXPECT_EQ(short_number(2.5), "2.5");
    EXPECT_EQ(short_number(1.0 / 3.0), "0.333333");
    EXPECT_EQ(short_number(-1234567.0), "-1.23457e+06");
}
TEST(ValueRange, OneValueOrBothEnds) {
    EXPECT_EQ(value_range(6.0, 6.0), "6");
    EXPECT_EQ(value_range(1.25, 6.0), "1.25 to 6");
}

// The grouping under every grouped warning line: groups in first-appearance order
TEST(GroupInOrder, GroupsByKeyInTheOrderKeysFirstAppear) {
    const std::vector<std::string> items{"b1", "a1", "b2", "c1", "a2", "b3"};
    const auto groups = group_in_order(items, [](const std::string& s) { return s[0]; });
    ASSERT_EQ(groups.size(), 3u);
    std::vector<std::string> got;
    for (const auto& g : groups) {
        std::string joined;
        for (const std::string* s : g) joined += *s;
        got.push_back(joined);
    }
    EXPECT_EQ(got, (std::vector<std::string>{"b1b2b3", "a1a2", "c1"}));
    EXPECT_EQ(groups[1][0], &items[1]);  // pointers into the input
    EXPECT_TRUE(group_in_order(std::vector<int>{}, [](int i) { return i; }).empty());
    const std::vector<double> v{6.0, 2.5, 9.0};
    EXPECT_EQ(value_range_of(v, [](double x) { return x; }), "2.5 to 9");
    EXPECT_EQ(value_range_of(std::vector<double>{6.0}, [](double x) { return x; }), "6");
}

// The one check of planecast-bench --steps and planecast-report --bench-steps (and Python's)
TEST(PositiveNumbers, WholeTextFiniteAndAboveZero) {
    EXPECT_EQ(parse_positive("0.5"), 0.5);
    EXPECT_EQ(parse_positive("2e-1"), 0.2);
    for (const char* bad : {"", "0", "-1", "inf", "nan", "1mm", "x", " "})
        EXPECT_FALSE(parse_positive(bad)) << bad;
    EXPECT_EQ(check_positive("--steps", {1.0, 0.5}, "a step"), (std::vector<double>{1.0, 0.5}));
    try {
        check_positive("--steps", {1.0, -0.5, 0.0}, "a positive number of mm");
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), Errc::Usage);
        EXPECT_STREQ(e.what(), "--steps: \"-0.500000\" is not a positive number of mm");
    }
    EXPECT_THROW(check_positive("--x", {std::numeric_limits<double>::infinity()}, "y"), Error);
}

}  // namespace
}  // namespace planecast::core
