#pragma once
#include <vector>

#include "core/cloud.h"
#include "core/primgeom/primitive.h"
#include "core/status.h"

namespace affordance::core {

// Defaults are the settings that measured most informative on the labelled mOSD objects at 1 cm
// voxels (see tools/primgeom_stats.cc); StudyPrimGeomConfig() gives the study's own settings.
struct PrimGeomConfig {
  // Euclidean cluster extraction [Rus10]. The study used 2 cm and 300 points (at full Kinect
  // resolution); at 1 cm voxels 300 drops 24 of the 96 labelled mOSD objects (~490 points
  // each), 100 drops none.
  float cluster_tolerance_m = 0.02f;
  int min_cluster_points = 100;
  int max_cluster_points = 1'000'000;
  // Within each cluster, primitives are extracted one after another (the winner's inliers are
  // removed, the rest is fitted again) while a winner explains >= min_primitive_points
  // (1 = the study's one-primitive-per-cluster). The first primitive of a cluster is always kept.
  int max_primitives_per_cluster = 3;
  int min_primitive_points = 50;
  // RANSAC
  int ransac_iterations = 200;
  float distance_threshold_m = 0.01f;
  float normal_distance_weight = 0.1f;  // cylinder/cone, as pcl::SACSegmentationFromNormals
  // Plane and sphere inliers weigh normals too (pcl::SampleConsensusModelNormalPlane/Sphere), so
  // that every type is judged alike; the study used the Euclidean plane and sphere (false).
  bool plane_uses_normals = true;
  bool sphere_uses_normals = true;
  int normal_neighbours = 10;
  unsigned random_seed = 42;
  // Hypotheses are scored on this many random points first, the best few on all (0 = all).
  int ransac_preview_points = 256;
  // Sanity limits of the study: models beyond them are unrealistic, take the next best.
  float max_plane_area_m2 = 5.5f;
  float max_radius_m = 4.0f;
  float max_cone_volume_m3 = 19.0f;  // volume of the cone up to its farthest inlier
  // Type selection beyond the study (which lets the most inliers win, margin 0, no checks):
  // a more complex type (plane < sphere < cylinder < cone) must explain this fraction more
  // points than the simpler winner, and implausible shapes are rejected: a radius larger than
  // max_radius_to_extent times the fitted points' largest extent, cones with a half-angle
  // outside [min, max] or an apex farther than max_apex_to_extent extents from the centroid.
  float simpler_model_margin = 0.15f;
  bool reject_implausible_shapes = true;
  float max_radius_to_extent = 1.0f;
  float min_cone_half_angle_rad = 0.0873f;  // 5 degrees
  float max_cone_half_angle_rad = 1.3963f;  // 80 degrees
  float max_apex_to_extent = 2.0f;
  // InvalidArgument naming the field by its configuration key ("primgeom.ransac_iterations: ...").
  Status Validate() const;
};

// The study's settings (Section 4.2.2): 2 cm / 300 points, one primitive per cluster, the type
// with most inliers wins subject to the sanity limits only, Euclidean plane/sphere distances.
PrimGeomConfig StudyPrimGeomConfig();

// Non-finite points are ignored. InvalidArgument for an empty cloud (or one without finite
// points) and for nonsensical settings. A cloud with no cluster above the minimum size yields an
// empty list (not an error). Deterministic for a given config (random_seed).
StatusOr<std::vector<Primitive>> ComputePrimGeom(const Points& points,
                                                 const PrimGeomConfig& config);

}  // namespace affordance::core
