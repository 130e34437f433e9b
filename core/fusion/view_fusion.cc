#include "core/fusion/view_fusion.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "core/preprocess/preprocess.h"
#include "core/search/kdtree.h"

namespace affordance::core {
namespace {

Points Transformed(const Points& points, const Eigen::Matrix4f& T) {
  Points out;
  out.reserve(points.size());
  const Eigen::Matrix3f R = T.topLeftCorner<3, 3>();
  const Eigen::Vector3f t = T.topRightCorner<3, 1>();
  for (const Point& p : points) out.push_back(R * p + t);
  return out;
}

std::string ViewName(std::size_t index) { return "view " + std::to_string(index + 1); }

}  // namespace

StatusOr<FusedViews> FuseViews(const std::vector<Points>& views, const ViewFusionConfig& config) {
  if (views.empty()) return InvalidArgument("no views to fuse");
  if (views.size() > config.max_views) {
    return InvalidArgument(std::to_string(views.size()) + " views exceed the limit of " +
                           std::to_string(config.max_views));
  }
  PreprocessConfig finite;  // for its coordinate bound only
  std::vector<Points> valid;
  valid.reserve(views.size());
  for (std::size_t i = 0; i < views.size(); ++i) {
    valid.push_back(FinitePoints(views[i], finite.max_abs_coordinate_m));
    if (valid.back().size() < config.min_points_per_view) {
      return InvalidArgument(ViewName(i) + " has " + std::to_string(valid.back().size()) +
                             " valid points (at least " +
                             std::to_string(config.min_points_per_view) + " needed)");
    }
  }

  FusedViews fused;
  fused.alignments.resize(valid.size());
  fused.points = valid[0];
  const auto coarse = [&](const Points& points) {
    return config.registration_leaf_m > 0 ? VoxelDownsample(points, config.registration_leaf_m)
                                          : points;
  };
  Points target_points = coarse(valid[0]);
  for (std::size_t i = 1; i < valid.size(); ++i) {
    const KdTree target(target_points);
    const Points source = coarse(valid[i]);
    // Trimmed ICP from the pose the views were given in, coarse to fine (overlap_icp.h). No global
    // search: two partial views of a box or a can overlap in flat or rotationally symmetric
    // patches, where sliding one view onto the other overlaps as well as the true pose, so only a
    // start near the truth (the sensor's own pose, e.g. the robot's odometry) refines reliably.
    const OverlapIcpResult fit = AlignOverlap(target, source, config.overlap);
    if (fit.overlap < config.min_overlap) {
      return InvalidArgument(
          ViewName(i) + " does not overlap the views before it: " +
          std::to_string(static_cast<int>(std::lround(fit.overlap * 100))) +
          "% of its points lie within " +
          std::to_string(static_cast<int>(std::lround(config.overlap.inlier_distance_m * 1000))) +
          " mm of them after the best alignment (at least " +
          std::to_string(static_cast<int>(std::lround(config.min_overlap * 100))) + "% needed)");
    }
    ViewAlignment& alignment = fused.alignments[i];
    alignment.T_reference_view = fit.T_target_source;
    alignment.rms_m = fit.inlier_rms_m;
    alignment.overlap = fit.overlap;
    const Points moved = Transformed(valid[i], fit.T_target_source);
    fused.points.insert(fused.points.end(), moved.begin(), moved.end());
    const Points moved_coarse = Transformed(source, fit.T_target_source);
    target_points.insert(target_points.end(), moved_coarse.begin(), moved_coarse.end());
  }
  if (config.merge_leaf_m > 0 && valid.size() > 1) {
    fused.points = VoxelDownsample(fused.points, config.merge_leaf_m);
  }
  return fused;
}

double RotationErrorDeg(const Eigen::Matrix4f& a, const Eigen::Matrix4f& b) {
  const Eigen::Matrix3d R =
      a.topLeftCorner<3, 3>().cast<double>().transpose() * b.topLeftCorner<3, 3>().cast<double>();
  const double cosine = std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(cosine) * 180.0 / M_PI;
}

Status ViewFusionConfig::Validate() const {
  const auto fail = [](const char* key, const char* why) {
    return InvalidArgument(std::string("fusion.") + key + ": " + why);
  };
  if (max_views < 1 || max_views > 64) return fail("max_views", "must be in [1, 64]");
  if (!(registration_leaf_m >= 0)) return fail("registration_leaf_m", "must be >= 0");
  if (!(merge_leaf_m >= 0)) return fail("merge_leaf_m", "must be >= 0");
  if (!(min_overlap >= 0 && min_overlap <= 1)) return fail("min_overlap", "must be in [0, 1]");
  if (!(overlap.inlier_distance_m > 0)) return fail("inlier_distance_m", "must be positive");
  return Status::Ok();
}

}  // namespace affordance::core
