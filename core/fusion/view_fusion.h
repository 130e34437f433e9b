#pragma once
// Several views of one object fused into one cloud by registration: the study's third data set
// ("Extracted + Aligned", Section 5.1) aligned each cloud with a second view of the same scene
// from a slightly different viewpoint, to get denser clouds with less of the sensor noise of
// Section 3.3. Here any number of views is fused, each aligned by trimmed ICP onto the views
// before it. The views must come in one frame up to a few centimetres and degrees (the sensor's
// pose from the robot's odometry, or a still sensor): the refinement is local, because partial
// views of boxes and cans overlap in flat or symmetric patches where a wrong pose fits as well.
//
// The fused cloud is expressed in the frame of the first view (the frame the robot acts in).
// A view that cannot be aligned (too little of it overlaps the others after the best
// alignment found) is refused with InvalidArgument rather than fused wrongly.
#include <Eigen/Core>
#include <vector>

#include "core/cloud.h"
#include "core/registration/overlap_icp.h"
#include "core/status.h"

namespace affordance::core {

struct ViewFusionConfig {
  // Views are aligned on copies downsampled to this leaf (the study's 1 cm).
  float registration_leaf_m = 0.01f;
  // The fused points are merged to one centroid per voxel of this edge, so that overlapping views
  // average their noise instead of doubling the density; 0 keeps every point.
  float merge_leaf_m = 0.003f;
  // Minimum share of an aligned view's points within overlap.inlier_distance_m of the views
  // before it.
  float min_overlap = 0.3f;
  std::size_t max_views = 8;
  std::size_t min_points_per_view = 10;  // valid (finite) points
  OverlapIcpConfig overlap;              // the refinement (trimmed ICP, partial overlap)
  // InvalidArgument naming the field by its configuration key ("fusion.max_views: ...").
  Status Validate() const;
};

struct ViewAlignment {
  Eigen::Matrix4f T_reference_view = Eigen::Matrix4f::Identity();  // view -> first view
  float rms_m = 0;    // root mean square distance of the overlapping points after alignment
  float overlap = 1;  // share of the view's points within overlap.inlier_distance_m of the others
};

struct FusedViews {
  Points points;                          // finite points only, in the first view's frame
  std::vector<ViewAlignment> alignments;  // one per view; the first is the identity
};

// Non-finite points are dropped. InvalidArgument for no views, more than max_views, a view with
// fewer than min_points_per_view valid points, or a view whose overlap stays below min_overlap.
StatusOr<FusedViews> FuseViews(const std::vector<Points>& views, const ViewFusionConfig& config);

// Angle (degrees) of the rotation between two poses: the registration error against a known
// transform.
double RotationErrorDeg(const Eigen::Matrix4f& a, const Eigen::Matrix4f& b);

}  // namespace affordance::core
