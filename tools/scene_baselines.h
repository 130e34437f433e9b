#pragma once
// Stock-PCL raw-scene segmenters, the peers our core/scene is measured against (tools only,
// never linked into the daemon). Both take the same range and height cuts as SegmentScene
// (SceneConfig::max_depth_m, min_height_m, max_height_m, min/max_object_points) and return segments
// as indices into the input cloud, so core's EvaluateSegmentation scores all methods alike.
//
// Shared cut (PCL's textbook tabletop front end): points with z <= max_depth; VoxelGrid with
// voxel_size (leaf layout kept, to map every point to its voxel); SACSegmentation plane
// (RANSAC, distance plane_distance, optimised coefficients) on the voxels; its inliers' ConvexHull;
// ExtractPolygonalPrismData with height limits (min_height, max_height]. A point is kept when its
// voxel is in the prism.
//   PclTabletop: EuclideanClusterExtraction (tolerance tabletop_tolerance) of the prism voxels.
//   PclLccp:     SupervoxelClustering + LCCPSegmentation on the kept full-resolution points, the
//                textbook parameters of PCL's lccp_segmentation example (Stein et al. 2014).
#include <cstdint>
#include <vector>

#include "core/cloud.h"
#include "core/scene/scene.h"

namespace affordance::tools {

using Segments = std::vector<std::vector<std::uint32_t>>;

struct TabletopOptions {
  float tolerance = 0.02f;  // PCL tutorial's cluster tolerance (m) on 1 cm voxels
  float voxel_size = 0.01f;
};

struct LccpOptions {  // pcl/apps lccp_segmentation defaults
  float voxel_resolution = 0.0075f;
  float seed_resolution = 0.03f;
  float colour_importance = 0.0f;
  float spatial_importance = 1.0f;
  float normal_importance = 4.0f;
  float concavity_tolerance_deg = 10.0f;
  float smoothness_threshold = 0.1f;
  unsigned min_segment_size = 0;
  bool extended_convexity = false;
  bool sanity_criterion = false;
  float cut_voxel_size = 0.005f;  // leaf of the shared plane/prism cut
};

Segments PclTabletop(const core::Cloud& cloud, const core::SceneConfig& cuts,
                     const TabletopOptions& options = {});
Segments PclLccp(const core::Cloud& cloud, const core::SceneConfig& cuts,
                 const LccpOptions& options = {});

}  // namespace affordance::tools
