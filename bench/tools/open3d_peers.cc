// Open3D's RegistrationICP (point-to-point and point-to-plane), KDTreeFlann and VoxelDownSample,
// on one thread (Open3D's loops are OpenMP-parallel; the bench compares one core with one core).
#include <omp.h>
#include <open3d/geometry/KDTreeFlann.h>
#include <open3d/geometry/KDTreeSearchParam.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/pipelines/registration/Registration.h>
#include <open3d/pipelines/registration/TransformationEstimation.h>

#include <memory>

#include "bench/tools/peers.h"
#include "core/search/kdtree.h"

namespace affordance::bench::peers {
namespace {

namespace reg = open3d::pipelines::registration;
using open3d::geometry::PointCloud;

std::shared_ptr<PointCloud> ToOpen3d(const core::Points& points) {
  auto cloud = std::make_shared<PointCloud>();
  cloud->points_.reserve(points.size());
  for (const auto& p : points) cloud->points_.push_back(p.cast<double>());
  return cloud;
}

void OneThread() { omp_set_num_threads(1); }

}  // namespace

void AppendOpen3dIcp(const core::Points& source, const core::Points& target,
                     const IcpSettings& settings, std::vector<IcpPeer>* peers) {
  OneThread();
  const auto o3d_source = ToOpen3d(source), o3d_target = ToOpen3d(target);
  // Open3D stops on the relative change of the inlier RMSE; PCL's relative change of the MSE,
  // e, is about twice the RMSE's (sqrt(1 - e) ~ 1 - e/2). The fitness criterion stays at its
  // default.
  const reg::ICPConvergenceCriteria criteria(1e-6, settings.relative_mse / 2,
                                             settings.max_iterations);
  const double distance = settings.max_correspondence_m;
  peers->push_back(
      {"open3d", "point_to_point", [=] {
         return Eigen::Matrix4f(
             reg::RegistrationICP(*o3d_source, *o3d_target, distance, Eigen::Matrix4d::Identity(),
                                  reg::TransformationEstimationPointToPoint(false), criteria)
                 .transformation_.cast<float>());
       }});
  peers->push_back(
      {"open3d", "point_to_plane", [=] {
         // Target normals by PCA of the same neighbourhood size as ours, inside the timing.
         PointCloud with_normals = *o3d_target;
         with_normals.EstimateNormals(
             open3d::geometry::KDTreeSearchParamKNN(core::KdTree::kNormalNeighbours), false);
         return Eigen::Matrix4f(
             reg::RegistrationICP(*o3d_source, with_normals, distance, Eigen::Matrix4d::Identity(),
                                  reg::TransformationEstimationPointToPlane(), criteria)
                 .transformation_.cast<float>());
       }});
}

void AppendOpen3dKnn(const core::Points& points, std::vector<KnnPeer>* peers) {
  OneThread();
  const auto cloud = ToOpen3d(points);
  const auto tree = std::make_shared<open3d::geometry::KDTreeFlann>(*cloud);
  peers->push_back({"open3d", [cloud] { const open3d::geometry::KDTreeFlann fresh(*cloud); },
                    [tree](const core::Points& queries, int k) {
                      std::vector<int> index(k);
                      std::vector<double> squared(k);
                      double sum = 0;
                      for (const auto& q : queries) {
                        const int found =
                            tree->SearchKNN(Eigen::Vector3d(q.cast<double>()), k, index, squared);
                        for (int i = 0; i < found; ++i) sum += squared[i];
                      }
                      return sum;
                    }});
}

void AppendOpen3dVoxel(const core::Points& points, float leaf_m, std::vector<VoxelPeer>* peers) {
  OneThread();
  const auto cloud = ToOpen3d(points);
  peers->push_back(
      {"open3d", [cloud, leaf_m] { return cloud->VoxelDownSample(leaf_m)->points_.size(); }});
}

}  // namespace affordance::bench::peers
