// SPDX-License-Identifier: Apache-2.0 — libs/core/test/statistics_test.cpp
#include <gtest/gtest.h>

#include <planecast/core/statistics.hpp>

namespace planecast::core {
namespace {

TEST(Median, OddCountIsTheMiddleValue) { EXPECT_EQ(median({3.0, 1.0, 2.0}), 2.0); }
TEST(Median, EvenCountIsTheMeanOfTheTwoMiddleValues) {
    EXPECT_EQ(median({4.0, 1.0, 3.0, 2.0}), 2.5);
}
TEST(Median, EmptyIsZero) { EXPECT_EQ(median({}), 0.0); }

}  // namespace
}  // namespace planecast::core
