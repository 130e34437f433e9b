#pragma once
// ICP similarity of Section 4.2.1: the query (source) is aligned onto the instance (target) and
// the mean squared distance is the error. Unlike the study's plain ICP, the start is chosen among
// centroid + principal-axes candidates (with their symmetric flips) to avoid local minima.
#include <Eigen/Geometry>

#include "core/cloud.h"
#include "core/search/kdtree.h"

namespace affordance::core {

struct IcpConfig {
  int max_iterations = 50;
  float max_correspondence_distance_m = 0.05f;  // pairs farther apart are ignored in the fit
  float transformation_epsilon = 1e-6f;         // stop when the update is this small
  float inlier_distance_m = 0.01f;              // for IcpResult::inlier_fraction
  bool principal_axes_start = true;             // try PCA-aligned starts, keep the best
  int max_source_points = 2000;                 // subsample the source for speed; 0 = all
};

struct IcpResult {
  Eigen::Matrix4f T_target_source = Eigen::Matrix4f::Identity();
  float mean_squared_error_m2 = 0;  // mean over source points of squared NN distance (like PCL's
                                    // getFitnessScore with unlimited range)
  float inlier_fraction = 0;        // source points within inlier_distance_m after alignment
  int iterations = 0;
  bool converged = false;
};

// Aligns source onto target from `initial`. Both non-empty.
IcpResult AlignIcp(const KdTree& target, const Points& source, const IcpConfig& config,
                   const Eigen::Matrix4f& initial = Eigen::Matrix4f::Identity());
// Best of the candidate starts (identity after centroid alignment, and principal-axes
// alignments with their flips when enabled), by mean squared error.
IcpResult AlignIcpRobust(const KdTree& target, const Points& source, const IcpConfig& config);

}  // namespace affordance::core
