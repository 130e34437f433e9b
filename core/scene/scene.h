#pragma once
// Raw-scene object extraction: from one Kinect frame (organized or not) to the object candidates
// standing on the dominant supporting plane (the table), as in the study's preprocessing of a
// scene into object point clouds. Pure function of its input, thread-safe.
//
// Method: drop non-finite points and points deeper than max_depth (background); voxelise (keeping
// the map back to input indices); RANSAC the dominant plane (the support); keep voxels in a
// height band above it and over its 2-D convex hull; Euclidean clustering with size limits; map
// every cluster voxel back to all input points inside it.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/cloud.h"
#include "core/status.h"

namespace affordance::core {

struct SceneConfig {
  float max_depth = 2.0f;     // points with z (along the optical axis) beyond this are background
  float voxel_size = 0.005f;  // leaf (m) for plane search and clustering; 0 = no voxelisation
  // Support plane (RANSAC on voxel centroids).
  float plane_distance = 0.012f;  // inlier distance (m)
  int plane_iterations = 300;
  float min_plane_fraction = 0.10f;  // of the valid voxels; below it there is no support plane
  // If non-zero: the support's normal must lie within max_support_tilt_deg of this direction
  // (sensor frame, e.g. (0,-1,0) = image up); planes failing it (walls) are skipped.
  Eigen::Vector3f up_hint = Eigen::Vector3f::Zero();
  float max_support_tilt_deg = 60.0f;
  int max_plane_candidates = 3;
  // Height band above the support (m); points below min_height belong to the table.
  float min_height = 0.015f;
  float max_height = 0.50f;
  bool restrict_to_support_hull = true;  // keep only what stands over the support's convex hull
  float hull_margin = 0.02f;             // (m) the hull is grown by this
  // Euclidean clustering of the kept voxels.
  float cluster_tolerance = 0.012f;  // (m) neighbour distance between voxel centroids
  // If > 0 and the cloud has colour: neighbours are linked only when their mean voxel colours
  // differ by at most this (Euclidean distance in 0..255 RGB) -- separates touching objects.
  float max_colour_distance = 0.0f;
  int min_object_points = 300;  // full-resolution input points per object
  int max_object_points = 200000;
  std::uint32_t seed = 42;  // RANSAC: the result is deterministic for a given seed
};

struct OrientedBox {
  Eigen::Vector3f centre = Eigen::Vector3f::Zero();
  Eigen::Matrix3f axes = Eigen::Matrix3f::Identity();  // columns: principal axes, major first
  Eigen::Vector3f extents = Eigen::Vector3f::Zero();   // full side lengths along those axes (m)
};

struct SceneObject {
  std::vector<std::uint32_t> indices;  // into the input cloud, ascending
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  OrientedBox box;
  std::size_t point_count() const { return indices.size(); }
};

struct SupportPlane {
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();  // unit, pointing to the sensor's side
  float offset = 0;                                   // normal . p + offset = signed height
  std::size_t inlier_points = 0;                      // input points within plane_distance
  float SignedHeight(const Eigen::Vector3f& p) const { return normal.dot(p) + offset; }
};

struct SceneSegmentation {
  std::vector<SceneObject> objects;  // largest first
  bool has_support = false;          // false: no plane found, everything valid was clustered
  SupportPlane support;
};

// InvalidArgument for a bad config, an organized cloud whose size is not width*height, or a cloud
// without any valid point; ResourceExhausted when the valid extent is too large for voxel_size.
StatusOr<SceneSegmentation> SegmentScene(const Cloud& cloud, const SceneConfig& config = {});
StatusOr<std::vector<SceneObject>> ExtractObjects(const Cloud& cloud,
                                                  const SceneConfig& config = {});

// Centroid and PCA box of the given points (exposed for tests and reuse).
OrientedBox FitOrientedBox(const Points& points, const std::vector<std::uint32_t>& indices,
                           Eigen::Vector3f* centroid);

}  // namespace affordance::core
