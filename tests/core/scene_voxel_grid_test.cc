// The scene's voxel grid (core/scene/voxel_grid.h) and the radix sort under it
// (core/util/stable_radix_sort.h), against the plain definitions: std::stable_sort by key, and
// the grid as std::sort of (cell, index) pairs grouped by cell, each centroid the double mean of
// its members in that order. Equality is exact (bit for bit), so the segmentation is unchanged.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "core/scene/voxel_grid.h"
#include "core/util/stable_radix_sort.h"

namespace affordance::core::scene_internal {
namespace {

VoxelGrid ReferenceGrid(const Points& points, const std::vector<std::uint32_t>& indices,
                        float leaf) {
  Point lo = points[indices[0]];
  for (std::uint32_t i : indices) lo = lo.cwiseMin(points[i]);
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed;
  for (std::uint32_t i : indices) {
    const Eigen::Array3f cell = ((points[i] - lo) / leaf).array().floor();
    keyed.emplace_back(static_cast<std::uint64_t>(cell.x()) |
                           (static_cast<std::uint64_t>(cell.y()) << 21) |
                           (static_cast<std::uint64_t>(cell.z()) << 42),
                       i);
  }
  std::sort(keyed.begin(), keyed.end());
  VoxelGrid grid;
  grid.offsets.push_back(0);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < keyed.size(); ++k) {
    grid.members.push_back(keyed[k].second);
    sum += points[keyed[k].second].cast<double>();
    if (k + 1 == keyed.size() || keyed[k + 1].first != keyed[k].first) {
      const double count = static_cast<double>(grid.members.size() - grid.offsets.back());
      grid.centroids.push_back((sum / count).cast<float>());
      grid.offsets.push_back(static_cast<std::uint32_t>(grid.members.size()));
      sum.setZero();
    }
  }
  return grid;
}

// A Kinect-like organized frame: a table plane 1.2 m away with boxes on it, noise of a few mm,
// and invalid (NaN) pixels left out of the indices.
Points Frame(std::mt19937* rng, std::vector<std::uint32_t>* valid) {
  std::normal_distribution<float> noise(0.f, 0.003f);
  std::uniform_real_distribution<float> unit(0.f, 1.f);
  Points points;
  for (int v = 0; v < 240; ++v) {
    for (int u = 0; u < 320; ++u) {
      const float x = (u - 160) / 285.f, y = (v - 120) / 285.f;
      float z = 1.2f + 0.4f * y + noise(*rng);
      if (u > 100 && u < 140 && v > 60 && v < 110) z -= 0.15f;
      if (unit(*rng) < 0.05f) {
        points.push_back(Point::Constant(NAN));
        continue;
      }
      valid->push_back(static_cast<std::uint32_t>(points.size()));
      points.push_back(Point(x * z, y * z, z));
    }
  }
  return points;
}

void ExpectSameGrid(const VoxelGrid& got, const VoxelGrid& want) {
  ASSERT_EQ(got.offsets, want.offsets);
  ASSERT_EQ(got.members, want.members);
  ASSERT_EQ(got.centroids.size(), want.centroids.size());
  for (std::size_t v = 0; v < want.centroids.size(); ++v) {
    ASSERT_EQ(got.centroids[v], want.centroids[v]) << "voxel " << v;
  }
}

TEST(SceneVoxelGrid, EqualsSortingCellsAndIndicesOnAnOrganizedFrame) {
  std::mt19937 rng(3);
  std::vector<std::uint32_t> valid;
  const Points points = Frame(&rng, &valid);
  for (float leaf : {0.005f, 0.01f, 0.03f}) {
    auto grid = BuildVoxelGrid(points, valid, leaf);
    ASSERT_TRUE(grid.ok()) << grid.status().ToString();
    EXPECT_GT(grid->centroids.size(), 100u);
    EXPECT_LT(grid->centroids.size(), valid.size());
    ExpectSameGrid(*grid, ReferenceGrid(points, valid, leaf));
  }
}

TEST(SceneVoxelGrid, IndicesInAnyOrderGiveTheGridOfTheSortedOnes) {
  std::mt19937 rng(5);
  std::vector<std::uint32_t> valid;
  const Points points = Frame(&rng, &valid);
  std::vector<std::uint32_t> shuffled = valid;
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  auto grid = BuildVoxelGrid(points, shuffled, 0.01f);
  ASSERT_TRUE(grid.ok());
  ExpectSameGrid(*grid, ReferenceGrid(points, valid, 0.01f));
}

TEST(SceneVoxelGrid, NoLeafKeepsEveryPointAndATooLargeExtentIsRefused) {
  const Points points = {Point(0, 0, 1), Point(0.5f, 0, 1), Point(3000.f, 0, 1)};
  auto each = BuildVoxelGrid(points, {0, 1}, 0.f);
  ASSERT_TRUE(each.ok());
  EXPECT_EQ(each->members, (std::vector<std::uint32_t>{0, 1}));
  EXPECT_EQ(each->offsets, (std::vector<std::uint32_t>{0, 1, 2}));
  // 3 km at 1 mm needs 3e6 cells along x, more than 2^21.
  auto refused = BuildVoxelGrid(points, {0, 1, 2}, 0.001f);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().code(), StatusCode::kResourceExhausted);
}

TEST(StableRadixSort, EqualsStableSortByKeyOverEveryDigit) {
  std::mt19937_64 rng(11);
  for (int shift : {0, 8, 30, 53}) {  // keys up to 11, 19, 41 and 64 bits
    std::vector<KeyedIndex> items;
    for (std::uint32_t i = 0; i < 5000; ++i) {
      // Few distinct keys, so that many are equal and the stability shows.
      items.push_back({(rng() % 64) << shift | (rng() % 3), i});
    }
    std::vector<KeyedIndex> want = items;
    std::stable_sort(want.begin(), want.end(),
                     [](const KeyedIndex& a, const KeyedIndex& b) { return a.key < b.key; });
    std::vector<KeyedIndex> scratch;
    StableRadixSortByKey(&items, &scratch);
    ASSERT_EQ(items.size(), want.size());
    for (std::size_t k = 0; k < want.size(); ++k) {
      ASSERT_EQ(items[k].key, want[k].key) << "shift " << shift << " at " << k;
      ASSERT_EQ(items[k].value, want[k].value) << "shift " << shift << " at " << k;
    }
  }
}

}  // namespace
}  // namespace affordance::core::scene_internal
