// AlignIcpRobust against stock pcl::IterativeClosestPoint (50 iterations) on 1 cm voxelised pairs
// of real mOSD objects (tests/data/registration). Both alignments are scored by one independent
// function (PCL kd-tree, mean squared NN distance of all source points): ours must be within 5 %
// of PCL's error or better, and our reported error must be that same figure.
#include <gtest/gtest.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>

#include <string>

#include "core/registration/icp.h"

namespace affordance::core {
namespace {

using PclCloud = pcl::PointCloud<pcl::PointXYZ>;

PclCloud::Ptr LoadVoxelized(const std::string& name) {
  PclCloud::Ptr raw(new PclCloud), out(new PclCloud);
  const std::string path = std::string(TEST_DATA_DIR) + "/registration/" + name;
  if (pcl::io::loadPCDFile(path, *raw) != 0) ADD_FAILURE() << "cannot load " << path;
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(raw);
  grid.setLeafSize(0.01f, 0.01f, 0.01f);
  grid.filter(*out);
  return out;
}

Points ToPoints(const PclCloud& cloud) {
  Points points;
  for (const auto& p : cloud.points) points.emplace_back(p.x, p.y, p.z);
  return points;
}

double ReferenceMse(const PclCloud::Ptr& target, const PclCloud& source, const Eigen::Matrix4f& T) {
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(target);
  std::vector<int> index(1);
  std::vector<float> squared(1);
  double sum = 0;
  for (const auto& p : source.points) {
    const Eigen::Vector3f q =
        T.topLeftCorner<3, 3>() * Eigen::Vector3f(p.x, p.y, p.z) + T.topRightCorner<3, 1>();
    tree.nearestKSearch(pcl::PointXYZ(q.x(), q.y(), q.z()), 1, index, squared);
    sum += squared[0];
  }
  return sum / source.size();
}

struct Pair {
  const char* source;
  const char* target;
};

// Same-shape and cross-shape pairs: on every pair ours must end within 5 % of PCL's error or
// below it (the accuracy ICP is held to on every pair), and so must the total.
TEST(IcpVersusPcl, ErrorWithinFivePercentOfPclOverRealPairs) {
  const Pair pairs[] = {{"learn7_obj2.pcd", "learn14_obj3.pcd"},
                        {"learn33_obj5.pcd", "learn39_obj3.pcd"},
                        {"learn39_obj3.pcd", "learn7_obj2.pcd"},
                        {"learn14_obj3.pcd", "learn33_obj5.pcd"},
                        {"bunny.pcd", "learn7_obj2.pcd"}};
  double ours_total = 0, pcl_total = 0;
  for (const Pair& pair : pairs) {
    SCOPED_TRACE(std::string(pair.source) + " -> " + pair.target);
    const PclCloud::Ptr source = LoadVoxelized(pair.source);
    const PclCloud::Ptr target = LoadVoxelized(pair.target);
    ASSERT_GT(source->size(), 50u);
    ASSERT_GT(target->size(), 50u);

    pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
    icp.setMaximumIterations(50);
    icp.setInputSource(source);
    icp.setInputTarget(target);
    PclCloud aligned;
    icp.align(aligned);
    const double pcl_mse = ReferenceMse(target, *source, icp.getFinalTransformation());

    const KdTree tree(ToPoints(*target));
    const IcpResult ours = AlignIcpRobust(tree, ToPoints(*source), IcpConfig{});
    const double ours_mse = ReferenceMse(target, *source, ours.T_target_source);

    EXPECT_LE(ours_mse, pcl_mse * 1.05) << "pcl " << pcl_mse << " ours " << ours_mse;
    EXPECT_NEAR(ours.mean_squared_error_m2, ours_mse, 1e-6 * ours_mse + 1e-12);
    EXPECT_NEAR(icp.getFitnessScore(), pcl_mse, 1e-6 * pcl_mse + 1e-12);  // same error measure
    ours_total += ours_mse;
    pcl_total += pcl_mse;
  }
  EXPECT_LE(ours_total, pcl_total * 1.05) << "pcl " << pcl_total << " ours " << ours_total;
}

}  // namespace
}  // namespace affordance::core
