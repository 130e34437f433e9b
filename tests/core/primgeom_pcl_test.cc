// The PrimGeom building blocks against PCL on real Kinect data (mOSD learn0, 1 cm voxels):
// Euclidean clusters identical to pcl::EuclideanClusterExtraction, normals as
// pcl::NormalEstimation, hull measures as pcl::ConvexHull's own.
#include <gtest/gtest.h>
#include <pcl/features/normal_3d.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/surface/convex_hull.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include "core/primgeom/convex_hull.h"
#include "core/primgeom/euclidean_clusters.h"
#include "core/primgeom/normals.h"
#include "core/search/kdtree.h"

namespace affordance::core::primgeom {
namespace {

using CloudXYZ = pcl::PointCloud<pcl::PointXYZ>;

CloudXYZ::Ptr LoadVoxelised(const std::string& relative, float leaf) {
  const std::string path = std::string(SHARED_DATA_DIR) + "/" + relative;
  if (!std::filesystem::exists(path)) return nullptr;
  CloudXYZ::Ptr raw(new CloudXYZ), out(new CloudXYZ);
  if (pcl::io::loadPCDFile(path, *raw) != 0) return nullptr;
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(raw);
  grid.setLeafSize(leaf, leaf, leaf);
  grid.filter(*out);
  return out;
}

Points ToPoints(const CloudXYZ& cloud) {
  Points points;
  for (const auto& p : cloud) points.push_back(p.getVector3fMap());
  return points;
}

#define LOAD_OR_SKIP(var, relative, leaf)         \
  const auto var = LoadVoxelised(relative, leaf); \
  if (!var) GTEST_SKIP() << "shared data absent: " << SHARED_DATA_DIR << "/" << relative

TEST(PrimGeomVsPcl, EuclideanClustersIdenticalToPcl) {
  LOAD_OR_SKIP(cloud, "osd/learn/frames/learn0.pcd", 0.01f);
  const Points points = ToPoints(*cloud);
  ASSERT_GT(points.size(), 10000u);
  const KdTree tree(points);
  int most_clusters = 0;
  // 2 cm (the study) joins the whole frame; below the voxel pitch it splits into many clusters.
  for (float tolerance : {0.02f, 0.0105f, 0.008f}) {
    for (int min_size : {1, 300}) {
      pcl::search::KdTree<pcl::PointXYZ>::Ptr search(new pcl::search::KdTree<pcl::PointXYZ>);
      pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
      ec.setClusterTolerance(tolerance);
      ec.setMinClusterSize(min_size);
      ec.setMaxClusterSize(1000000);
      ec.setSearchMethod(search);
      ec.setInputCloud(cloud);
      std::vector<pcl::PointIndices> reference;
      ec.extract(reference);
      const auto ours = ExtractEuclideanClusters(tree, tolerance, min_size, 1000000);
      most_clusters = std::max(most_clusters, static_cast<int>(reference.size()));
      ASSERT_EQ(ours.size(), reference.size()) << "tolerance " << tolerance;
      std::set<std::vector<int>> a(ours.begin(), ours.end()), b;
      for (const auto& r : reference) {
        std::vector<int> v(r.indices.begin(), r.indices.end());
        std::sort(v.begin(), v.end());
        b.insert(v);
      }
      EXPECT_EQ(a, b) << "tolerance " << tolerance << " min " << min_size;
      for (std::size_t i = 1; i < ours.size(); ++i) EXPECT_GE(ours[i - 1].size(), ours[i].size());
    }
  }
  EXPECT_GE(most_clusters, 10) << "the comparison should include a many-cluster case";
}

TEST(PrimGeomVsPcl, NormalsMatchPclNormalEstimation) {
  LOAD_OR_SKIP(cloud, "osd/learn/objects/learn0_obj1.pcd", 0.01f);
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  pcl::search::KdTree<pcl::PointXYZ>::Ptr search(new pcl::search::KdTree<pcl::PointXYZ>);
  ne.setSearchMethod(search);
  ne.setInputCloud(cloud);
  ne.setKSearch(10);
  ne.setViewPoint(0, 0, 0);
  pcl::PointCloud<pcl::Normal> reference;
  ne.compute(reference);
  const Points ours = EstimateNormals(KdTree(ToPoints(*cloud)), 10);
  ASSERT_EQ(ours.size(), reference.size());
  int close = 0, same_side = 0;
  for (std::size_t i = 0; i < ours.size(); ++i) {
    const Point n = reference[i].getNormalVector3fMap();
    EXPECT_NEAR(ours[i].norm(), 1.f, 1e-4f);
    close += std::abs(n.dot(ours[i])) > std::cos(1.0 * M_PI / 180);
    same_side += n.dot(ours[i]) > 0;
  }
  // Exact up to neighbour ties and float rounding.
  EXPECT_GE(close, static_cast<int>(0.99 * ours.size()));
  EXPECT_GE(same_side, static_cast<int>(0.99 * ours.size()));
}

TEST(PrimGeomVsPcl, HullMeasuresMatchPclConvexHull) {
  LOAD_OR_SKIP(cloud, "osd/learn/objects/learn0_obj2.pcd", 0.01f);
  pcl::ConvexHull<pcl::PointXYZ> hull;
  hull.setInputCloud(cloud);
  hull.setDimension(3);
  hull.setComputeAreaVolume(true);
  CloudXYZ vertices;
  hull.reconstruct(vertices);
  const HullMeasures ours = ConvexHull3D(ToPoints(*cloud));
  EXPECT_NEAR(ours.area_m2, hull.getTotalArea(), 1e-3 * hull.getTotalArea());
  EXPECT_NEAR(ours.volume_m3, hull.getTotalVolume(), 1e-3 * hull.getTotalVolume());
}

}  // namespace
}  // namespace affordance::core::primgeom
