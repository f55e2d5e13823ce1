// SPDX-License-Identifier: Apache-2.0 — libs/core/test/text_hash_test.cpp
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace planecast::core
