// core/util/sort_indices.h against std::sort: distinct indices (a scene object's pixels), the
// bound's edges, repeated indices (the fallback) and the empty list.
#include "core/util/sort_indices.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

namespace affordance::core {
namespace {

std::vector<std::uint32_t> Sorted(std::vector<std::uint32_t> v) {
  std::sort(v.begin(), v.end());
  return v;
}

TEST(SortIndices, DistinctIndicesComeOutAsStdSortPutsThem) {
  constexpr std::size_t kBound = 640 * 480;
  std::vector<std::uint32_t> all(kBound);
  std::iota(all.begin(), all.end(), 0u);
  std::mt19937 rng(5);
  std::shuffle(all.begin(), all.end(), rng);
  for (const std::size_t n : {std::size_t{1}, std::size_t{63}, std::size_t{5000}, kBound}) {
    std::vector<std::uint32_t> v(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(n));
    const std::vector<std::uint32_t> expected = Sorted(v);
    SortIndices(&v, kBound);
    EXPECT_EQ(v, expected) << n << " indices";
  }
  std::vector<std::uint32_t> edges = {kBound - 1, 0, 64, 63};
  SortIndices(&edges, kBound);
  EXPECT_EQ(edges, (std::vector<std::uint32_t>{0, 63, 64, kBound - 1}));
}

TEST(SortIndices, RepeatedIndicesAreKeptAsStdSortKeepsThem) {
  std::vector<std::uint32_t> v = {9, 3, 9, 0, 3, 3, 70};
  SortIndices(&v, 71);
  EXPECT_EQ(v, (std::vector<std::uint32_t>{0, 3, 3, 3, 9, 9, 70}));
  std::vector<std::uint32_t> empty;
  SortIndices(&empty, 10);
  EXPECT_TRUE(empty.empty());
}

}  // namespace
}  // namespace affordance::core
