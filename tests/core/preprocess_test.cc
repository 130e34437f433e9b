// VoxelDownsample against pcl::VoxelGrid (the reference), and Preprocess's refusals.
#include "core/preprocess/preprocess.h"

#include <gtest/gtest.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <random>

namespace affordance::core {
namespace {

Points SortedPoints(Points p) {
  std::sort(p.begin(), p.end(), [](const Point& a, const Point& b) {
    if (a.x() != b.x()) return a.x() < b.x();
    if (a.y() != b.y()) return a.y() < b.y();
    return a.z() < b.z();
  });
  return p;
}

Points PclVoxelGrid(const Points& points, float leaf) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr in(new pcl::PointCloud<pcl::PointXYZ>);
  for (const Point& p : points) in->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(in);
  grid.setLeafSize(leaf, leaf, leaf);
  pcl::PointCloud<pcl::PointXYZ> out;
  grid.filter(out);
  Points result;
  for (const auto& p : out) result.emplace_back(p.x, p.y, p.z);
  return result;
}

void ExpectSameVoxels(const Points& points, float leaf) {
  const Points ours = SortedPoints(VoxelDownsample(points, leaf));
  const Points reference = SortedPoints(PclVoxelGrid(points, leaf));
  ASSERT_EQ(ours.size(), reference.size());
  for (std::size_t i = 0; i < ours.size(); ++i)
    EXPECT_LT((ours[i] - reference[i]).norm(), 1e-5f) << "voxel " << i;
}

TEST(VoxelDownsample, MatchesPclVoxelGridOnRandomCloud) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-0.25f, 0.35f);
  Points points(20000);
  for (auto& p : points) p = Point(u(rng), u(rng), u(rng) + 1.0f);
  ExpectSameVoxels(points, 0.01f);
  ExpectSameVoxels(points, 0.037f);
}

TEST(VoxelDownsample, MatchesPclVoxelGridOnRealCloud) {
  const std::string path = std::string(SHARED_DATA_DIR) + "/osd/learn/objects/learn0_obj1.pcd";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "shared data not present: " << path;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  ASSERT_EQ(pcl::io::loadPCDFile(path, cloud), 0);
  Points points;
  for (const auto& p : cloud)
    if (std::isfinite(p.x)) points.emplace_back(p.x, p.y, p.z);
  ExpectSameVoxels(points, 0.01f);
}

TEST(Preprocess, RemovesNonFiniteAndDownsamples) {
  Cloud cloud;
  for (int i = 0; i < 100; ++i)
    for (int j = 0; j < 100; ++j) cloud.points.emplace_back(i * 0.001f, j * 0.001f, 1.0f);
  cloud.points.emplace_back(std::numeric_limits<float>::quiet_NaN(), 0.f, 0.f);
  cloud.points.emplace_back(std::numeric_limits<float>::infinity(), 0.f, 0.f);
  cloud.points.emplace_back(1e30f, 0.f, 0.f);
  cloud.width = static_cast<std::uint32_t>(cloud.points.size());
  PreprocessConfig config;
  config.voxel_leaf_m = 0.01f;
  const auto points = Preprocess(cloud, config);
  ASSERT_TRUE(points.ok()) << points.status().ToString();
  EXPECT_EQ(points->size(), 100u);  // a 10 cm square at 1 cm voxels
  for (const Point& p : *points) EXPECT_TRUE(p.allFinite());
}

TEST(Preprocess, RefusesDegenerateClouds) {
  PreprocessConfig config;
  Cloud empty;
  EXPECT_EQ(Preprocess(empty, config).status().code(), StatusCode::kInvalidArgument);

  Cloud all_nan;
  all_nan.points.assign(50, Point::Constant(std::numeric_limits<float>::quiet_NaN()));
  auto st = Preprocess(all_nan, config).status();
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("no valid points"), std::string::npos);

  Cloud equal;
  equal.points.assign(50, Point(0.1f, 0.2f, 0.3f));
  st = Preprocess(equal, config).status();
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("all points are equal"), std::string::npos);

  Cloud one;
  one.points.push_back(Point(0, 0, 1));
  EXPECT_EQ(Preprocess(one, config).status().code(), StatusCode::kInvalidArgument);

  Cloud huge;
  for (int i = 0; i < 50; ++i) huge.points.emplace_back(i * 2.0f, 0.f, 0.f);  // 98 m long
  st = Preprocess(huge, config).status();
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("extent"), std::string::npos);

  config.max_points = 10;
  EXPECT_EQ(Preprocess(huge, config).status().code(), StatusCode::kResourceExhausted);
}

TEST(Preprocess, CropBoxAndCollinearCloud) {
  Cloud line;
  for (int i = 0; i < 200; ++i) line.points.emplace_back(i * 0.005f, 0.f, 1.f);  // 1 m line
  PreprocessConfig config;
  config.crop = CropBox{Point(-1, -1, 0), Point(0.5f, 1, 2)};
  const auto points = Preprocess(line, config);
  ASSERT_TRUE(points.ok()) << points.status().ToString();
  for (const Point& p : *points) EXPECT_LE(p.x(), 0.5f);
  EXPECT_NEAR(static_cast<double>(points->size()), 51.0, 1.0);  // voxels x = 0..0.50 at 1 cm
}

TEST(StatisticalOutliers, RemovesIsolatedPoints) {
  Points points;
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 30; ++j) points.emplace_back(i * 0.01f, j * 0.01f, 1.f);
  points.emplace_back(5.f, 5.f, 5.f);
  points.emplace_back(-3.f, 2.f, 1.f);
  const Points kept = RemoveStatisticalOutliers(points, 8, 1.0f);
  EXPECT_EQ(kept.size(), 900u);
}

}  // namespace
}  // namespace affordance::core
