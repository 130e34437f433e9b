#pragma once
// Object isolation: a detector's box crop holds the object plus what surrounds it (the support
// surface, a wall, bits of neighbours). Before the object is described, the points that are not
// the object are removed:
//   1. Dominant planes (RANSAC, up to max_planes candidates) that the crop's object stands on or
//      in front of are removed, with everything on their far side. A plane counts as such a
//      background only if it reaches beyond the footprint of the object it would leave (the
//      cluster off the plane that step 2 would keep) on several sides: a table around what
//      stands on it, a wall around what is in front of it. A face of the object lies within the
//      object's own footprint, so a clean cut-out keeps its faces. Fewer sides are enough when
//      the object lies between the plane and the sensor (sensor_side_surround_sides).
//   2. If a plane was removed, the rest is split into Euclidean clusters and one is kept: the
//      largest, or the one nearest the crop's centre (a detector centres its box on the object).
//      Without a removed plane the rest stays whole (an occluder may cut an object in two).
//      With keep_interior, every piece that the crop's border does not cut is kept instead
//      (core/pipeline/crop_border.h), when there is one.
// If fewer than min_object_points would remain, the input is kept unchanged. Pure function of its
// input, deterministic for a given seed.
#include <cstddef>
#include <cstdint>

#include "core/cloud.h"
#include "core/pipeline/surface_split.h"
#include "core/status.h"

namespace affordance::core {

enum class IsolationPick { kCentred, kLargest };

struct IsolationConfig {
  bool enabled = true;
  // Planes.
  int max_planes = 3;                // candidates examined, each fitted on what the others left
  int max_background_planes = 1;     // removed at most (2: a table and a wall behind)
  float plane_distance_m = 0.012f;   // inlier distance
  int plane_iterations = 200;        // RANSAC hypotheses per candidate
  float min_plane_fraction = 0.05f;  // a candidate needs this share of the crop's points
  // A background plane reaches beyond the footprint of the object it would leave (that object's
  // box along its principal axes in the plane, between these quantiles) by surround_margin_m,
  // with at least min_side_share of its inliers, on min_surround_sides of the 4 sides; and that
  // object has at least min_object_to_plane times the plane's points (a face of a box seen from
  // above is large next to the strip of side face it leaves).
  float footprint_quantile = 0.02f;
  float surround_margin_m = 0.015f;
  float min_side_share = 0.05f;
  int min_surround_sides = 3;
  // Sides enough when the object the plane would leave has pieces inside the crop's border as
  // the plane cuts it (crop_border.h; a table seen from one side); 0 (the default): never fewer.
  // 2 answers more crops but takes faces off clean objects (docs/EVALUATION.md, crops).
  int interior_surround_sides = 0;
  // Sides enough when the object the plane would leave lies on the sensor's side of it (the
  // sensor at the origin of the points' frame, as in a crop of a camera frame): a support or a
  // wall is seen from the side the object stands on, a face of a convex object from outside,
  // with the object behind it. 0 (the default): never fewer than min_surround_sides. 2 answers
  // more crops but takes faces off foreign objects (docs/EVALUATION.md, crops).
  int sensor_side_surround_sides = 0;
  float min_object_to_plane = 0.35f;
  bool drop_beyond_plane = true;  // also drop points on a removed plane's far side
  // Clusters.
  float cluster_tolerance_m = 0.02f;
  IsolationPick pick = IsolationPick::kLargest;
  float min_cluster_fraction = 0.10f;  // kCentred: of the points left after plane removal
  // After a plane was removed, keep every piece the crop's border does not cut (crop_border.h:
  // reaching none of the faces of the crop's bounding box, within border_margin_m, that the
  // removed background reaches; min_cluster_fraction of the rest at least) rather than one
  // cluster; one cluster (pick) when there is no such piece.
  bool keep_interior = true;
  float border_margin_m = 0.01f;
  std::size_t min_object_points = 30;
  std::uint32_t seed = 42;
  // Before the steps above, an organized crop (its image patch) is split into surfaces and the
  // ones that leave the box are dropped (surface_split.h; off by default).
  SurfaceSplitConfig surfaces;

  // InvalidArgument "isolation.<key>: <why>" for the first key out of range.
  Status Validate() const;
};

struct IsolatedObject {
  Points points;  // the object, in the order of the input points
  std::size_t input_points = 0;
  int planes_removed = 0;
  bool fell_back = false;  // too little was left: `points` is the input
};

// InvalidArgument for an invalid config or an empty input.
StatusOr<IsolatedObject> IsolateObject(const Points& points, const IsolationConfig& config);

}  // namespace affordance::core
