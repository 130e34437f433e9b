#include "core/registration/overlap_icp.h"

#include <cmath>

#include "core/registration/rigid_fit.h"

namespace affordance::core {

OverlapIcpResult MeasureOverlap(const KdTree& target, const Points& source,
                                const Eigen::Matrix4f& T, float inlier_distance_m) {
  const Eigen::Matrix3f r = T.topLeftCorner<3, 3>();
  const Eigen::Vector3f t = T.topRightCorner<3, 1>();
  std::size_t inliers = 0;
  double sum = 0;
  for (const Point& p : source) {
    float squared = 0;
    if (target.Nearest(r * p + t, &squared, inlier_distance_m) < 0) continue;
    sum += squared;
    ++inliers;
  }
  OverlapIcpResult result;
  result.T_target_source = T;
  result.overlap = source.empty() ? 0.f : static_cast<float>(inliers) / source.size();
  result.inlier_rms_m = inliers ? static_cast<float>(std::sqrt(sum / inliers)) : 0.f;
  return result;
}

OverlapIcpResult AlignOverlap(const KdTree& target, const Points& source,
                              const OverlapIcpConfig& config, const Eigen::Matrix4f& initial) {
  const Points& target_points = target.points();
  Eigen::Matrix4f pose = initial;
  for (const float bound : config.stage_distances_m) {
    for (int iteration = 0; iteration < config.max_iterations_per_stage; ++iteration) {
      const Eigen::Matrix3f r = pose.topLeftCorner<3, 3>();
      const Eigen::Vector3f t = pose.topRightCorner<3, 1>();
      // Mutual nearest neighbours only: a point seen by the source view alone pairs with the
      // target's border, whose own nearest source point lies elsewhere, and is left out.
      Points moved;
      moved.reserve(source.size());
      for (const Point& p : source) moved.push_back(r * p + t);
      const KdTree moved_tree(moved);
      registration::PointToPointFit point_fit;
      for (std::size_t i = 0; i < moved.size(); ++i) {
        float squared = 0;
        const int nearest = target.Nearest(moved[i], &squared, bound);
        if (nearest < 0) continue;
        float back_squared = 0;
        if (moved_tree.Nearest(target_points[nearest], &back_squared) != static_cast<int>(i))
          continue;
        point_fit.Add(moved[i], target_points[nearest]);
      }
      if (point_fit.count() < 3) break;
      const Eigen::Matrix4f delta = point_fit.Solve();
      pose = delta * pose;
      if (registration::SmallUpdate(delta, config.transformation_epsilon)) break;
    }
  }
  return MeasureOverlap(target, source, pose, config.inlier_distance_m);
}

}  // namespace affordance::core
