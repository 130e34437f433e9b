#pragma once
#include <vector>

#include "core/cloud.h"
#include "core/primgeom/primitive.h"
#include "core/status.h"

namespace affordance::core {

struct PrimGeomConfig {
  // Euclidean cluster extraction [Rus10]. The study used 2 cm and 300 points.
  float cluster_tolerance_m = 0.02f;
  int min_cluster_points = 300;
  int max_cluster_points = 1'000'000;
  // Within each cluster, primitives are extracted one after another until fewer than
  // min_primitive_points remain (1 = the study's one-primitive-per-cluster).
  int max_primitives_per_cluster = 1;
  int min_primitive_points = 50;
  // RANSAC
  int ransac_iterations = 200;
  float distance_threshold_m = 0.01f;
  float normal_distance_weight = 0.1f;  // cylinder/cone, as pcl::SACSegmentationFromNormals
  int normal_neighbours = 10;
  unsigned random_seed = 42;
  // Sanity limits of the study: models beyond them are unrealistic, take the next best.
  float max_plane_area_m2 = 5.5f;
  float max_radius_m = 4.0f;
  float max_cone_volume_m3 = 19.0f;
};

// InvalidArgument for an empty cloud. A cloud with no cluster above the minimum size yields
// an empty list (not an error).
StatusOr<std::vector<Primitive>> ComputePrimGeom(const Points& points,
                                                 const PrimGeomConfig& config);

}  // namespace affordance::core
