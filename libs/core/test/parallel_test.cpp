// SPDX-License-Identifier: Apache-2.0 — parallel_for covers every item once and propagates errors.
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include <planecast/core/parallel.hpp>

namespace planecast::core {
namespace {

TEST(ParallelFor, VisitsEveryIndexExactlyOnce) {
    std::vector<int> hits(1000, 0);
    parallel_for(1000, 4, [&](std::int64_t i) { hits[static_cast<std::size_t>(i)] += 1; });
    for (int h : hits) EXPECT_EQ(h, 1);
}

TEST(ParallelFor, RethrowsFirstException) {
    EXPECT_THROW(parallel_for(100, 2,
                              [](std::int64_t i) {
                                  if (i == 37) throw std::runtime_error("boom");
                              }),
                 std::runtime_error);
}

}  // namespace
}  // namespace planecast::core
