#pragma once
// ICP for two views that overlap only in part (multi-view fusion, core/fusion). AlignIcp scores
// a pose by the mean squared distance over every source point, the study's similarity error:
// between two partial views that error rewards dragging the parts seen by one view only onto the
// other's border. Here the pairs farther apart than a shrinking bound are left out of the fit
// and of the score (trimmed ICP), and only mutual nearest neighbours pair up, so only the shared
// surface decides the pose. Point-to-point: point-to-plane lets a view slide along the shared
// faces, pulled by the pairs at its border.
#include <Eigen/Core>
#include <vector>

#include "core/cloud.h"
#include "core/search/kdtree.h"

namespace affordance::core {

struct OverlapIcpConfig {
  // Correspondence bound of each stage, run to convergence before the next: coarse to fine.
  std::vector<float> stage_distances_m = {0.03f, 0.015f, 0.01f};
  int max_iterations_per_stage = 20;
  float transformation_epsilon = 1e-6f;
  float inlier_distance_m = 0.01f;  // for OverlapIcpResult::overlap
};

struct OverlapIcpResult {
  Eigen::Matrix4f T_target_source = Eigen::Matrix4f::Identity();
  float overlap = 0;       // share of source points within inlier_distance_m of the target
  float inlier_rms_m = 0;  // root mean square distance of those points
};

// Refines `initial`. Target and source non-empty.
OverlapIcpResult AlignOverlap(const KdTree& target, const Points& source,
                              const OverlapIcpConfig& config,
                              const Eigen::Matrix4f& initial = Eigen::Matrix4f::Identity());
// Share and rms of source points within inlier_distance_m of the target under T.
OverlapIcpResult MeasureOverlap(const KdTree& target, const Points& source,
                                const Eigen::Matrix4f& T, float inlier_distance_m);

}  // namespace affordance::core
