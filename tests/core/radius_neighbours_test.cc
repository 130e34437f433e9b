// AllRadiusNeighbours (core/search/radius_neighbours.h) against its reference, one
// KdTree::Radius call per point and radius: the same indices in the same order, exactly, on
// random clouds, on a voxelised validation frame (skipped without ../shared/data), on one and two
// threads, and for the degenerate inputs (no point, negative and NaN radii).
#include "core/search/radius_neighbours.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "core/io/cloud_reader.h"
#include "core/scene/voxel_grid.h"

namespace affordance::core {
namespace {

// Every list of every radius equals tree.Radius's answer; returns the neighbours counted.
std::size_t ExpectSameAsRadius(const KdTree& tree, const std::vector<float>& radii, int threads) {
  const std::vector<NeighbourLists> lists = AllRadiusNeighbours(tree, radii, threads);
  EXPECT_EQ(lists.size(), radii.size());
  std::size_t total = 0;
  std::vector<int> expected;
  for (std::size_t k = 0; k < lists.size(); ++k) {
    EXPECT_EQ(lists[k].offsets.size(), tree.size() + 1);
    for (std::uint32_t i = 0; i < tree.size(); ++i) {
      tree.Radius(tree.points()[i], radii[k], &expected);
      const std::vector<int> got(lists[k].begin(i), lists[k].end(i));
      EXPECT_EQ(got, expected) << "radius " << radii[k] << " point " << i;
      if (got != expected) return total;  // one report is enough
      total += got.size();
    }
  }
  return total;
}

// A noisy surface (a plane with a box on it, as voxel centroids are) plus scattered points.
Points SurfaceCloud(std::size_t n, std::mt19937* rng) {
  std::uniform_real_distribution<float> unit(0.f, 1.f);
  std::normal_distribution<float> noise(0.f, 0.002f);
  Points points;
  for (std::size_t i = 0; i < n; ++i) {
    const float x = unit(*rng) * 0.6f, y = unit(*rng) * 0.4f;
    float z = 1.0f + 0.3f * y + noise(*rng);
    if (x > 0.2f && x < 0.35f && y > 0.1f && y < 0.2f) z -= 0.1f;
    if (i % 50 == 0) z = 0.5f + unit(*rng);  // outliers
    points.emplace_back(x, y, z);
  }
  return points;
}

TEST(RadiusNeighbours, EqualRadiusOnRandomCloudsOnOneAndTwoThreads) {
  std::mt19937 rng(7);
  for (std::size_t n : {1u, 40u, 5000u}) {
    const KdTree tree(SurfaceCloud(n, &rng));
    for (int threads : {1, 2}) {
      const std::size_t found = ExpectSameAsRadius(tree, {0.012f, 0.015f, 0.03f}, threads);
      EXPECT_GE(found, 3 * n) << "every point finds itself at every radius";
    }
  }
}

TEST(RadiusNeighbours, RadiiInAnyOrderAndRepeated) {
  std::mt19937 rng(11);
  const KdTree tree(SurfaceCloud(4000, &rng));
  EXPECT_GT(ExpectSameAsRadius(tree, {0.02f, 0.005f, 0.02f, 0.0f}, 2), 0u);
}

TEST(RadiusNeighbours, DegenerateInputs) {
  const std::vector<NeighbourLists> none = AllRadiusNeighbours(KdTree(Points{}), {0.01f}, 2);
  ASSERT_EQ(none.size(), 1u);
  EXPECT_EQ(none[0].offsets, std::vector<std::uint32_t>{0});
  EXPECT_TRUE(none[0].indices.empty());
  EXPECT_TRUE(AllRadiusNeighbours(KdTree(Points{Point::Zero()}), {}, 2).empty());

  std::mt19937 rng(3);
  const KdTree tree(SurfaceCloud(3000, &rng));
  const std::vector<NeighbourLists> lists = AllRadiusNeighbours(tree, {-1.0f, NAN, 0.01f}, 2);
  ASSERT_EQ(lists.size(), 3u);
  for (int k : {0, 1}) {  // as Radius: nothing within a negative or NaN radius
    EXPECT_TRUE(lists[k].indices.empty());
    EXPECT_EQ(lists[k].offsets, std::vector<std::uint32_t>(tree.size() + 1, 0));
  }
  EXPECT_GE(lists[2].indices.size(), tree.size());
  const std::vector<NeighbourLists> invalid_only = AllRadiusNeighbours(tree, {-1.0f}, 2);
  EXPECT_EQ(invalid_only[0].offsets, std::vector<std::uint32_t>(tree.size() + 1, 0));
}

TEST(RadiusNeighbours, RadiusReportsTheSquaredDistancesItFilteredOn) {
  std::mt19937 rng(5);
  const KdTree tree(SurfaceCloud(2000, &rng));
  std::vector<int> indices;
  std::vector<float> distances;
  const Point& q = tree.points()[17];
  tree.Radius(q, 0.02f, &indices, &distances);
  ASSERT_EQ(indices.size(), distances.size());
  ASSERT_FALSE(indices.empty());
  for (std::size_t m = 0; m < indices.size(); ++m) {
    const Point& p = tree.points()[static_cast<std::size_t>(indices[m])];
    const float dx = p.x() - q.x(), dy = p.y() - q.y(), dz = p.z() - q.z();
    EXPECT_EQ(distances[m], dx * dx + dy * dy + dz * dz);
    EXPECT_LE(distances[m], 0.02f * 0.02f);
  }
}

// The scene's own input: the 5 mm voxel centroids of a raw validation frame, at the concave
// split's two radii (SceneConfig's cluster_tolerance_m and normal_radius_m).
TEST(RadiusNeighbours, EqualRadiusOnTheVoxelsOfAValidationFrame) {
  const std::string frame = std::string(SHARED_DATA_DIR) + "/osd/validation/frames/test57.pcd";
  if (!std::filesystem::exists(frame)) GTEST_SKIP() << "validation frame absent: " << frame;
  StatusOr<Cloud> cloud = ReadCloudFile(frame);
  ASSERT_TRUE(cloud.ok()) << cloud.status().ToString();
  std::vector<std::uint32_t> valid;
  for (std::uint32_t i = 0; i < cloud->points.size(); ++i)
    if (cloud->points[i].allFinite() && cloud->points[i].z() <= 2.0f) valid.push_back(i);
  StatusOr<scene_internal::VoxelGrid> grid =
      scene_internal::BuildVoxelGrid(cloud->points, valid, 0.005f);
  ASSERT_TRUE(grid.ok()) << grid.status().ToString();
  ASSERT_GT(grid->centroids.size(), 10000u);
  const KdTree tree(grid->centroids);
  EXPECT_GT(ExpectSameAsRadius(tree, {0.012f, 0.015f}, 2), 20 * tree.size());
}

}  // namespace
}  // namespace affordance::core
