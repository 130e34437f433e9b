// The PrimGeom building blocks against PCL on real Kinect data (mOSD learn0, 1 cm voxels):
// Euclidean clusters identical to pcl::EuclideanClusterExtraction, normals as
// pcl::NormalEstimation, our 3-D and 2-D hull measures as Qhull's through pcl::ConvexHull, the
// sphere refinement as pcl::SampleConsensusModelSphere's.
#include <gtest/gtest.h>
#include <pcl/features/normal_3d.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>
#include <pcl/sample_consensus/sac_model_sphere.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/conditional_euclidean_clustering.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/surface/convex_hull.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numeric>
#include <random>
#include <set>

#include "core/primgeom/convex_hull.h"
#include "core/primgeom/shape_model.h"
#include "core/search/euclidean_clusters.h"
#include "core/search/kdtree.h"
#include "core/search/normals.h"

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

// Our clusters equal pcl::EuclideanClusterExtraction's, as sets of point indices, largest first.
void ExpectClustersAsPcl(const CloudXYZ::Ptr& cloud, const std::vector<float>& tolerances,
                         int* most_clusters) {
  const Points points = ToPoints(*cloud);
  const KdTree tree(points);
  for (float tolerance : tolerances) {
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
      *most_clusters = std::max(*most_clusters, static_cast<int>(reference.size()));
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
}

// A 1 cm frame: few points per tolerance-sized cell, the grid path.
TEST(PrimGeomVsPcl, EuclideanClustersIdenticalToPcl) {
  LOAD_OR_SKIP(cloud, "osd/learn/frames/learn0.pcd", 0.01f);
  ASSERT_GT(cloud->size(), 10000u);
  int most_clusters = 0;
  // 2 cm (the study) joins the whole frame; below the voxel pitch it splits into many clusters.
  ExpectClustersAsPcl(cloud, {0.02f, 0.0105f, 0.008f}, &most_clusters);
  EXPECT_GE(most_clusters, 10) << "the comparison should include a many-cluster case";
}

// An object at 2 mm: dozens of points per 2 cm cell, where radius searches take over from the
// grid; at 4 mm tolerance the grid serves again.
TEST(PrimGeomVsPcl, EuclideanClustersIdenticalToPclOnADenseCloud) {
  LOAD_OR_SKIP(cloud, "osd/learn/objects/learn0_obj1.pcd", 0.002f);
  ASSERT_GT(cloud->size(), 3000u);
  int most_clusters = 0;
  ExpectClustersAsPcl(cloud, {0.02f, 0.004f}, &most_clusters);
  EXPECT_GE(most_clusters, 1);
}

bool SameIntensity(const pcl::PointXYZI& a, const pcl::PointXYZI& b, float /*squared_distance*/) {
  return a.intensity == b.intensity;
}

// With a link predicate (here: the same 5 cm stripe along x, as a colour test would be), the
// components equal pcl::ConditionalEuclideanClustering's under the same condition.
void ExpectLinkedComponentsAsPcl(const CloudXYZ::Ptr& cloud, float tolerance) {
  pcl::PointCloud<pcl::PointXYZI>::Ptr striped(new pcl::PointCloud<pcl::PointXYZI>);
  std::vector<int> stripe;
  for (const auto& p : *cloud) {
    stripe.push_back(static_cast<int>(std::floor(p.x / 0.05f)));
    pcl::PointXYZI q;
    q.getVector3fMap() = p.getVector3fMap();
    q.intensity = static_cast<float>(stripe.back());
    striped->push_back(q);
  }
  pcl::ConditionalEuclideanClustering<pcl::PointXYZI> cec;
  cec.setInputCloud(striped);
  cec.setConditionFunction(&SameIntensity);
  cec.setClusterTolerance(tolerance);
  cec.setMinClusterSize(1);
  cec.setMaxClusterSize(std::numeric_limits<int>::max());
  pcl::IndicesClusters reference;
  cec.segment(reference);
  std::set<std::vector<std::uint32_t>> expected;
  for (const auto& r : reference) {
    std::vector<std::uint32_t> v(r.indices.begin(), r.indices.end());
    std::sort(v.begin(), v.end());
    expected.insert(v);
  }
  const auto ours =
      EuclideanComponents(ToPoints(*cloud), tolerance,
                          [&](std::uint32_t a, std::uint32_t b) { return stripe[a] == stripe[b]; });
  EXPECT_EQ(std::set<std::vector<std::uint32_t>>(ours.begin(), ours.end()), expected)
      << "tolerance " << tolerance;
  EXPECT_GT(ours.size(), EuclideanComponents(ToPoints(*cloud), tolerance).size())
      << "the stripes should cut some components";
  for (std::size_t i = 1; i < ours.size(); ++i) EXPECT_LT(ours[i - 1].front(), ours[i].front());
}

// The grid path (1 cm frame) and the radius-search path (2 mm object).
TEST(PrimGeomVsPcl, LinkedComponentsIdenticalToPclConditionalClustering) {
  LOAD_OR_SKIP(frame, "osd/learn/frames/learn0.pcd", 0.01f);
  ExpectLinkedComponentsAsPcl(frame, 0.02f);
  LOAD_OR_SKIP(dense, "osd/learn/objects/learn0_obj1.pcd", 0.002f);
  ExpectLinkedComponentsAsPcl(dense, 0.02f);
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

// Qhull's measures through pcl::ConvexHull. Under AddressSanitizer Eigen's aligned allocator
// (which pcl::PointCloud uses) differs between this code and the prebuilt PCL (Eigen assumes
// malloc alignment only without the sanitizer), and pcl::ConvexHull frees point buffers
// allocated by the other one: the reference cannot run there, these tests skip.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kPclHullUsable = false;
#else
constexpr bool kPclHullUsable = true;
#endif
struct QhullMeasures {
  double area = 0, volume = 0;
};
QhullMeasures Qhull3D(const CloudXYZ::Ptr& cloud) {
  pcl::ConvexHull<pcl::PointXYZ> hull;
  hull.setInputCloud(cloud);
  hull.setDimension(3);
  hull.setComputeAreaVolume(true);
  pcl::PolygonMesh mesh;
  hull.reconstruct(mesh);
  return {hull.getTotalArea(), hull.getTotalVolume()};
}

// The sphere's refinement reaches the geometric least-squares optimum PCL's refinement
// (pcl::SampleConsensusModelSphere::optimizeModelCoefficients, Levenberg-Marquardt) reaches, from
// the same start, on noisy caps: shallow ones are where an algebraic fit alone is biased.
TEST(PrimGeomVsPcl, SphereRefinementReachesPclOptimum) {
  std::mt19937 engine(11);
  std::normal_distribution<float> noise(0.f, 0.002f);
  std::uniform_real_distribution<float> unit(0.f, 1.f);
  const auto model = MakeSphereModel(0);
  for (const float half_angle : {0.4f, 0.8f, 1.4f}) {
    const Point centre(0.1f, -0.05f, 1.2f);
    const float radius = 0.15f;
    Points points, normals;
    CloudXYZ::Ptr cloud(new CloudXYZ);
    for (int i = 0; i < 800; ++i) {
      // Uniform on the cap around -z (facing the sensor at the origin).
      const float z = 1 - unit(engine) * (1 - std::cos(half_angle));
      const float phi = 6.2831853f * unit(engine);
      const float s = std::sqrt(std::max(0.f, 1 - z * z));
      const Point d(s * std::cos(phi), s * std::sin(phi), -z);
      points.push_back(centre + radius * d + Point(noise(engine), noise(engine), noise(engine)));
      normals.push_back(d);
      cloud->push_back(pcl::PointXYZ(points.back().x(), points.back().y(), points.back().z()));
    }
    std::vector<int> all(points.size());
    std::iota(all.begin(), all.end(), 0);
    // A rough start, as a RANSAC hypothesis gives it.
    const Coefficients start{centre.x() + 0.01f, centre.y() - 0.01f, centre.z() + 0.015f, 0.16f};
    Coefficients ours = start;
    ASSERT_TRUE(model->Refine(OrientedPoints{points, normals}, all, &ours)) << half_angle;
    pcl::SampleConsensusModelSphere<pcl::PointXYZ> reference(cloud);
    Eigen::VectorXf pcl_start(4), pcl_refined;
    pcl_start << start[0], start[1], start[2], start[3];
    reference.optimizeModelCoefficients(all, pcl_start, pcl_refined);
    auto cost = [&](const Point& c, float r) {
      double sum = 0;
      for (const Point& p : points) sum += std::pow((p - c).norm() - r, 2);
      return sum;
    };
    const Point ours_centre(ours[0], ours[1], ours[2]);
    const Point pcl_centre = pcl_refined.head<3>();
    EXPECT_NEAR(ours[3], pcl_refined[3], 0.001f) << half_angle;
    EXPECT_LT((ours_centre - pcl_centre).norm(), 0.001f) << half_angle;
    EXPECT_LE(cost(ours_centre, ours[3]), 1.001 * cost(pcl_centre, pcl_refined[3])) << half_angle;
    EXPECT_NEAR(ours[3], radius, 0.005f) << half_angle;
  }
}

TEST(PrimGeomVsPcl, HullMeasuresMatchPclConvexHull) {
  if (!kPclHullUsable) GTEST_SKIP() << "pcl::ConvexHull is unusable under AddressSanitizer";
  int compared = 0;
  for (const char* name : {"learn0_obj2", "learn0_obj1", "learn5_obj2", "learn11_obj2",
                           "learn24_obj2", "learn35_obj2", "learn40_obj3"}) {
    const auto cloud = LoadVoxelised(std::string("osd/learn/objects/") + name + ".pcd", 0.01f);
    if (!cloud) continue;
    const QhullMeasures reference = Qhull3D(cloud);
    const HullMeasures ours = ConvexHull3D(ToPoints(*cloud));
    EXPECT_NEAR(ours.area_m2, reference.area, 1e-3 * reference.area) << name;
    EXPECT_NEAR(ours.volume_m3, reference.volume, 1e-3 * reference.volume) << name;
    ++compared;
  }
  if (compared == 0) GTEST_SKIP() << "shared data absent: " << SHARED_DATA_DIR;
}

// Our 2-D hull against Qhull's 3-D one: the points projected onto a plane and copied at a
// thickness h span a prism whose hull volume is the planar hull area times h.
TEST(PrimGeomVsPcl, PlanarHullAreaMatchesQhullPrism) {
  if (!kPclHullUsable) GTEST_SKIP() << "pcl::ConvexHull is unusable under AddressSanitizer";
  LOAD_OR_SKIP(cloud, "osd/learn/objects/learn0_obj2.pcd", 0.01f);
  const Points points = ToPoints(*cloud);
  for (const Point& direction : {Point(0, 0, 1), Point(1, 0.5f, -0.2f), Point(0.1f, -1, 0.3f)}) {
    const Eigen::Vector3f n = direction.normalized();
    const Eigen::Vector3f u = n.unitOrthogonal(), v = n.cross(u);
    const float h = 0.05f;
    CloudXYZ::Ptr prism(new CloudXYZ);
    for (const Point& p : points) {
      prism->push_back(pcl::PointXYZ(p.dot(u), p.dot(v), 0));
      prism->push_back(pcl::PointXYZ(p.dot(u), p.dot(v), h));
    }
    const double reference = Qhull3D(prism).volume / h;
    EXPECT_NEAR(PlanarHullArea(points, direction), reference, 1e-3 * reference);
  }
}

}  // namespace
}  // namespace affordance::core::primgeom
